"""Checks of the study configuration that a JSON schema cannot express.

The Snakefile validates the config against ``workflow/schemas/config.schema.yaml``
first, then calls :func:`check_config`, so an invalid config stops before any
job runs with a ValueError naming the key. Its length: every check beyond the
schema, one function per config block, in one place.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

__all__ = [
    "RESERVED_RUN_NAMES",
    "apply_defaults",
    "check_config",
    "check_run",
    "check_schema",
    "check_yaml",
    "coerce_config",
    "config_differences",
    "geometry_label",
    "geometry_path",
    "prepare_config",
]

# Folders of results/ that a `run` name (results/{run}/) must not shadow.
RESERVED_RUN_NAMES = frozenset(
    {"truth", "datapoints", "fits", "figures", "rerun", "benchmarks", "design", "tables", "report",
     "maps", "dynamics"}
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


def _load_yaml(path):
    import yaml

    with open(path, encoding="utf-8") as fh:
        return yaml.safe_load(fh)


def _coerce(value, schema: dict, where: str):
    """``value`` with strings turned into the numbers and booleans that ``schema`` asks for."""
    kind = schema.get("type")
    if isinstance(value, str) and kind == "boolean":
        spelled = value.strip().lower()
        if spelled not in ("true", "false"):
            raise ValueError(
                f"config key '{where}': {value!r} is not a boolean (the schema wants true or false)"
            )
        return spelled == "true"
    if isinstance(value, str) and kind in ("integer", "number"):
        try:
            number = float(value)
        except ValueError:
            raise ValueError(
                f"config key '{where}': {value!r} is not a number (the schema wants {kind})"
            ) from None
        if kind == "integer":
            if not number.is_integer():
                raise ValueError(f"config key '{where}': {value!r} is not an integer")
            return int(number)
        return int(number) if number.is_integer() and "." not in value else number
    if isinstance(value, list) and isinstance(schema.get("items"), dict):
        return [_coerce(v, schema["items"], f"{where}[{i}]") for i, v in enumerate(value)]
    if isinstance(value, dict) and isinstance(schema.get("properties"), dict):
        props = schema["properties"]
        return {
            k: _coerce(v, props[k], f"{where}.{k}" if where else k) if k in props else v
            for k, v in value.items()
        }
    return value


def coerce_config(config: dict, schema_path) -> None:
    """Turn numeric and boolean strings into what the schema wants, in place.

    ``snakemake --config n_points=[33]`` passes the list items as strings
    (``['33']``) and ``compiled_solves=true`` the string ``'true'``; this makes
    such overrides behave like the same value in a config file (``true`` and
    ``false`` in any case; other strings for a boolean key are an error).
    """
    schema = _load_yaml(schema_path)
    config.update(_coerce(dict(config), schema, ""))


def _where(path) -> str:
    out = ""
    for part in path:
        out += f"[{part}]" if isinstance(part, int) else (f".{part}" if out else str(part))
    return out


def _allowed(error) -> str:
    schema = error.schema
    if error.validator == "additionalProperties":
        return f"; allowed keys: {', '.join(sorted(schema.get('properties', {})))}"
    if error.validator == "enum":  # jsonschema's message lists them already
        return ""
    if "description" in schema:
        return f" ({' '.join(schema['description'].split())})"
    return ""


def check_schema(config: dict, schema_path) -> None:
    """Raise one short ValueError per problem: the key, what is wrong, what is allowed.

    Snakemake's ``validate`` prints the whole schema on failure; this names the
    offending key (``n_points[0]``, ``paper_method.boundary``) and, for a
    closed set, its allowed values.
    """
    from jsonschema import Draft202012Validator

    schema = _load_yaml(schema_path)
    errors = sorted(
        Draft202012Validator(schema).iter_errors(config), key=lambda e: list(map(str, e.path))
    )
    if not errors:
        return
    lines = []
    for e in errors:
        if e.validator == "additionalProperties":
            unknown = sorted(set(e.instance) - set(e.schema.get("properties", {})))
            prefix = _where(e.path)
            for key in unknown:
                name = f"{prefix}.{key}" if prefix else key
                lines.append(f"config key '{name}' is unknown{_allowed(e)}")
        else:
            lines.append(
                f"config key '{_where(e.path) or '(top level)'}': {e.message}{_allowed(e)}"
            )
    raise ValueError("\n".join(lines))


def apply_defaults(config: dict) -> None:
    """Fill in the keys that follow from others, in place.

    ``paper_geometry`` defaults to the first of ``geometries`` and ``convergence.geometry``
    to ``paper_geometry``, so ``--config geometries=[sedan]`` alone runs the study on one
    geometry; ``compiled_solves`` to false; ``maps.geometries`` to ``geometries`` (names
    not in ``geometries`` are skipped); ``dynamics.geometries`` to those of ``geometries``
    with a parameter file in ``dynamics.parameter_dir``.
    """
    config.setdefault("paper_geometry", config["geometries"][0])
    if config.get("maps"):
        config["maps"].setdefault("geometries", list(config["geometries"]))
    dyn = config.get("dynamics")
    if dyn and "geometries" not in dyn:
        folder = Path(dyn["parameter_dir"])
        dyn["geometries"] = [g for g in config["geometries"] if (folder / f"{g}.yaml").is_file()]
    config["convergence"].setdefault("geometry", config["paper_geometry"])
    config.setdefault("compiled_solves", False)


def config_differences(config: dict, default: dict) -> dict:
    """Keys (dotted for nested ones) whose value in ``config`` differs from ``default``."""
    out = {}
    for key in sorted(set(config) | set(default)):
        a, b = config.get(key), default.get(key)
        if isinstance(a, dict) and isinstance(b, dict):
            out.update({f"{key}.{k}": v for k, v in config_differences(a, b).items()})
        elif a != b:
            out[key] = a
    return out


def check_run(config: dict, default: dict) -> dict:
    """The overrides of ``config`` against the default config; a ``run`` name is needed.

    A config that differs from ``configs/config.yaml`` (``--config``,
    ``--configfile``) without ``run`` would overwrite the full grid's
    ``results/`` with a partial or variant grid: that is an error naming the
    differing keys. Returns the differences (``run`` excluded).
    """
    diff = config_differences(config, default)
    diff.pop("run", None)
    if diff and not config.get("run"):
        raise ValueError(
            f"config keys {', '.join(diff)} differ from configs/config.yaml: name the run "
            "(--config run=NAME) so that its outputs go to results/NAME/ and do not "
            "overwrite the full grid in results/"
        )
    return diff


def prepare_config(config: dict, schema_path, default_configfile, check: bool = True) -> dict:
    """Coerce, check against the schema, fill defaults, check; returns the overrides.

    Everything the Snakefile does to the config before any rule is defined:
    :func:`coerce_config`, :func:`check_schema`, :func:`apply_defaults`,
    :func:`check_config` and :func:`check_run` (against ``default_configfile``
    with the same defaults applied); ``check=False`` skips :func:`check_config` (~2 s)
    in a cluster job's own process, whose main process checked the same config.
    """
    coerce_config(config, schema_path)
    check_schema(config, schema_path)
    apply_defaults(config)
    if check:
        check_config(config)
    default = _load_yaml(default_configfile)
    apply_defaults(default)
    return check_run(config, default)


def geometry_path(config: dict, name: str) -> Path:
    """Path of the YAML file of geometry ``name``."""
    return Path(config["geometry_dir"]) / f"{name}.yaml"


def geometry_label(config: dict, name: str) -> str:
    """Display name of geometry ``name``: the file's optional ``label:``, else ``name``."""
    path = geometry_path(config, name)
    data = _load_yaml(path) if path.is_file() else None
    label = data.get("label") if isinstance(data, dict) else None
    return str(label).strip() if label else name


def check_config(config: dict, base: str | Path = ".") -> None:
    """Raise ValueError (naming the key) for a config the study cannot run.

    Checks: geometry files exist and load, and a ``name:`` in one equals its
    file name; ``paper_geometry`` and
    ``convergence.geometry`` are listed geometries; the travel range is
    ordered and reachable by every geometry; ``not-a-knot`` has n >= 4;
    the interior definition leaves data points for every n. The paper method
    need not be in the grid (a run of one variant through a ``results/fits/``
    target); the figure and report steps say so if they need it.
    """
    from quatspline.suspension import load_model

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
    models = {}  # loaded once: check_maps asks for some of them again
    for name in config["geometries"]:
        path = base / geometry_path(config, name)
        if not path.is_file():
            raise ValueError(f"config key 'geometries': unknown geometry {name!r} (no file {path})")
        declared = (_load_yaml(path) or {}).get("name") if path.suffix == ".yaml" else None
        if declared is not None and declared != name:
            raise ValueError(
                f"config key 'geometries': {path} says name: {declared!r}, but the file name "
                f"makes it {name!r}; the pipeline names a geometry by its file, so make them equal"
            )
        try:
            model = models[name] = load_model(path)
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
    design = config.get("design")
    if design:
        skipped = {tuple(p) for p in design["skip"]}
        if (
            not {"constant-angle"} <= set(design["strategies"])
            or "paper" not in design["boundaries"]
            or ("constant-angle", "paper") in skipped
        ):
            raise ValueError(
                "config key 'design': the paper's method (strategy constant-angle, boundary "
                "paper) must be in the grid and not skipped; the figures and the report "
                "compare every design with it"
            )
    first, last = config["interior"]["first"], config["interior"]["last_from_end"]
    if min(config["n_points"]) - last <= first:
        raise ValueError(
            f"config key 'interior': first={first}, last_from_end={last} leaves no interior for "
            f"n = {min(config['n_points'])}"
        )
    check_tables(config, base)
    check_maps(config, base, models)
    check_dynamics(config, base)


def check_dynamics(config: dict, base: str | Path = ".") -> None:
    """Raise ValueError naming the key if the ``dynamics`` block cannot run.

    Checks: every geometry has a parameter file that loads (those not in
    ``geometries`` are skipped by the workflow, not an error); every road has
    a duration and a step of at least one step; Exudyn's step divides every
    road's; table names are unique, a
    constant-angle table has ``n`` and a design table a ``strategy`` of the
    design study's grid (with its boundary, not skipped).
    """
    from quatspline.dynamics import load_parameters

    dyn = config.get("dynamics")
    if not dyn:
        return
    for name in dyn["geometries"]:
        path = Path(base) / dyn["parameter_dir"] / f"{name}.yaml"
        if not path.is_file():
            raise ValueError(
                f"config key 'dynamics.geometries': {name!r} has no parameter file {path}"
            )
        try:
            load_parameters(path)
        except ValueError as exc:
            raise ValueError(f"config key 'dynamics.geometries': {path}: {exc}") from None
    for road in dyn["roads"]:
        for key in ("durations_s", "dt_s"):
            if road not in dyn[key]:
                raise ValueError(f"config key 'dynamics.{key}': no value for road {road!r}")
        dt = dyn["dt_s"][road]
        if dyn["durations_s"][road] < dt:
            raise ValueError(
                f"config key 'dynamics.durations_s': road {road!r} runs "
                f"{dyn['durations_s'][road]} s, less than one step of {dt} s"
            )
        ratio = dt / dyn["exudyn_dt_s"]
        if dyn["exudyn_arm_mass_ratios"] and abs(ratio - round(ratio)) > 1e-9 * ratio:
            raise ValueError(
                f"config key 'dynamics.exudyn_dt_s': {dyn['exudyn_dt_s']} s does not divide "
                f"road {road!r}'s step {dt} s"
            )
    names = [t["name"] for t in dyn["tables"]]
    dup = sorted({n for n in names if names.count(n) > 1})
    if dup:
        raise ValueError(f"config key 'dynamics.tables': name {dup[0]!r} appears more than once")
    design = config.get("design") or {}
    if not dyn["geometries"]:
        return  # no dynamics jobs: their tables need no design (the small grids, the quick run)
    for k, t in enumerate(dyn["tables"]):
        key = f"config key 'dynamics.tables[{k}]' ({t['name']})"
        if t["points"] == "constant-angle" and "n" not in t:
            raise ValueError(f"{key}: points 'constant-angle' needs n")
        if t["points"] != "design":
            continue
        pair = (t.get("strategy"), t["boundary"])
        if pair[0] is None:
            raise ValueError(f"{key}: points 'design' needs a strategy")
        if (not design or pair[0] not in design["strategies"]
                or pair[1] not in design["boundaries"]
                or list(pair) in [list(p) for p in design["skip"]]):  # fmt: skip
            raise ValueError(
                f"{key}: the design study (config key 'design') has no {pair[0]} table with "
                f"boundary {pair[1]!r}"
            )


def check_maps(config: dict, base: str | Path = ".", models=None) -> None:
    """Raise ValueError naming the key if the ``maps`` block cannot run.

    Checks: the ranges are ordered; every map geometry is a geometry file;
    those of ``geometries`` (the others are skipped) reach the whole travel x rack rectangle
    (:meth:`~quatspline.suspension.kinematics.SuspensionCorner.reachable`,
    naming the geometry and the first point it cannot reach); every grid has
    the points each end condition and peer needs on each axis. ``models``: the
    geometries' models by name, where already loaded.
    """
    from quatspline.suspension import load_model

    maps = config.get("maps")
    if not maps:
        return
    for key in ("travel_range", "rack_range"):
        lo, hi = maps[key]
        if not lo < hi:
            raise ValueError(f"config key 'maps.{key}': need min < max, got [{lo}, {hi}]")
    for name in maps["geometries"]:
        if name not in config["geometries"]:  # skipped (`--config geometries=[sedan]` alone)
            if not (Path(base) / geometry_path(config, name)).is_file():
                raise ValueError(
                    f"config key 'maps.geometries': {name!r} is neither one of 'geometries' "
                    f"{config['geometries']} nor a geometry file {geometry_path(config, name)}"
                )
            continue
        model = (models or {}).get(name) or load_model(Path(base) / geometry_path(config, name))
        reach = model.reachable(maps["travel_range"], maps["rack_range"])
        if not reach:
            t, r = reach.where
            raise ValueError(
                f"config key 'maps.rack_range': geometry {name!r} cannot reach travel {t:g} mm, "
                f"rack {r:g} mm of the rectangle {maps['travel_range']} x {maps['rack_range']} "
                f"mm ({reach.reason})"
            )
    need = {"not-a-knot": 4}
    bicubic = {"bicubic-quat", "bicubic-rotvec"} & set(maps["peers"])
    for nt, nr in maps["grids"]:
        for axis, n, k in (("travel", nt, 0), ("rack", nr, 1)):
            for pair in maps["boundaries"]:
                if n < need.get(pair[k], 2):
                    raise ValueError(
                        f"config key 'maps.grids': [{nt}, {nr}] has {n} {axis} points; the "
                        f"{axis} boundary {pair[k]!r} needs at least {need[pair[k]]}"
                    )
            if bicubic and n < 4:
                raise ValueError(
                    f"config key 'maps.grids': [{nt}, {nr}] has {n} {axis} points; the peer "
                    f"{sorted(bicubic)[0]!r} (a cubic spline) needs at least 4"
                )


def check_tables(config: dict, base: str | Path = ".") -> None:
    """Raise ValueError naming the key if a user table (``tables``) cannot be read.

    Names must be unique; each CSV (and truth) must load with its ``options``
    and the table must have the rows the error estimate needs.
    """
    from quatspline.study.studies.user_tables import load_entry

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
