"""Checks of the study configuration that a JSON schema cannot express.

The Snakefile validates the config against ``workflow/schemas/config.schema.yaml``
first, then calls :func:`check_config`, so an invalid config stops before any
job runs with a ValueError naming the key.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

__all__ = ["RESERVED_RUN_NAMES", "check_config", "check_yaml", "geometry_path"]

# Folders of results/ that a `run` name (results/{run}/) must not shadow.
RESERVED_RUN_NAMES = frozenset(
    {"truth", "datapoints", "fits", "figures", "rerun", "benchmarks", "design", "tables"}
)


def check_yaml(path) -> None:
    """Raise ValueError naming the file and line if ``path`` is not valid YAML."""
    import yaml

    try:
        with open(path, encoding="utf-8") as fh:
            yaml.safe_load(fh)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        raise ValueError(f"{path}: malformed YAML{where}: {getattr(exc, 'problem', exc)}") from None


def geometry_path(config: dict, name: str) -> Path:
    """Path of the YAML file of geometry ``name``."""
    return Path(config["geometry_dir"]) / f"{name}.yaml"


def check_config(config: dict, base: str | Path = ".") -> None:
    """Raise ValueError (naming the key) for a config the study cannot run.

    Checks: geometry files exist and load; ``paper_geometry`` and
    ``convergence.geometry`` are listed geometries; the travel range is
    ordered and reachable by every geometry; ``not-a-knot`` has n >= 4;
    the interior definition leaves data points for every n. The paper method
    need not be in the grid (a run of one variant through a ``results/fits/``
    target); the figure and report steps say so if they need it.
    """
    from quatspline.suspension import DoubleWishbone, load_geometry

    base = Path(base)
    run = config.get("run")
    if run in RESERVED_RUN_NAMES:
        raise ValueError(
            f"config key 'run': {run!r} is a folder of the full grid's results/; choose another "
            f"name (not one of {sorted(RESERVED_RUN_NAMES)})"
        )
    lo, hi = config["travel_range"]
    if not lo < hi:
        raise ValueError(f"config key 'travel_range': need min < max, got [{lo}, {hi}]")
    for key in ("paper_geometry",):
        if config[key] not in config["geometries"]:
            raise ValueError(
                f"config key '{key}': {config[key]!r} is not one of 'geometries' "
                f"{config['geometries']}"
            )
    if config["convergence"]["geometry"] not in config["geometries"]:
        raise ValueError(
            f"config key 'convergence.geometry': {config['convergence']['geometry']!r} is not "
            f"one of 'geometries' {config['geometries']}"
        )
    for name in config["geometries"]:
        path = base / geometry_path(config, name)
        if not path.is_file():
            raise ValueError(f"config key 'geometries': unknown geometry {name!r} (no file {path})")
        try:
            model = DoubleWishbone(load_geometry(path))
        except ValueError as exc:
            raise ValueError(f"config key 'geometries': geometry {name!r}: {exc}") from exc
        tmin, tmax = model.travel_limits()
        if lo < tmin or hi > tmax:
            raise ValueError(
                f"config key 'travel_range': [{lo}, {hi}] mm is outside the reachable travel "
                f"[{tmin:.2f}, {tmax:.2f}] mm of geometry {name!r}"
            )
    ns = list(config["n_points"]) + list(config["convergence"]["n_points"])
    if "not-a-knot" in config["boundaries"] and min(ns) < 4:
        raise ValueError(
            f"config key 'n_points': boundary 'not-a-knot' needs n >= 4, got n = {min(ns)}"
        )
    first, last = config["interior"]["first"], config["interior"]["last_from_end"]
    if min(config["n_points"]) - last <= first:
        raise ValueError(
            f"config key 'interior': first={first}, last_from_end={last} leaves no interior for "
            f"n = {min(config['n_points'])}"
        )
    check_tables(config, base)


def check_tables(config: dict, base: str | Path = ".") -> None:
    """Raise ValueError naming the key if a user table (``tables``) cannot be read.

    Names must be unique; each CSV (and truth) must load with its ``options``
    and the table must have the rows the error estimate needs.
    """
    from quatspline.study.user_tables import load_entry

    names = [t["name"] for t in config.get("tables") or []]
    dup = sorted({n for n in names if names.count(n) > 1})
    if dup:
        raise ValueError(f"config key 'tables': name {dup[0]!r} appears more than once")
    for k, entry in enumerate(config.get("tables") or []):
        key = f"config key 'tables[{k}]' ({entry['name']})"
        try:
            table, truth = load_entry(entry, base)
        except (ValueError, TypeError) as exc:
            raise ValueError(f"{key}: {exc}") from None
        if len(table) < 13:
            raise ValueError(f"{key}: {len(table)} rows; the error estimate needs at least 13")
        if truth is not None and not np.any(
            (truth.travel >= table.travel[0]) & (truth.travel <= table.travel[-1])
        ):
            raise ValueError(
                f"{key}: the truth {entry['truth']} does not overlap the table's travel"
            )
