"""Comparison of the study's outputs with committed baselines.

Tables are compared row by row on key columns, with explicit tolerances:
exact for counts and labels, ``rtol``/``atol`` for measured errors; columns
that are measurements of wall time are skipped. Each difference is reported
as a readable line naming the row (its key values) and the column. Figures
are compared as images with matplotlib's RMS image comparison, which writes
a diff image on failure.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

__all__ = [
    "TABLES",
    "TIMING_COLUMNS",
    "baseline_files",
    "compare_png",
    "compare_tables",
    "config_mismatch",
    "csv_without_timings",
]

#: Wall-clock measurements: the only values allowed to differ between two runs.
# Measured costs, not results: a fit's time, and each job's (benchmarks/rules.csv).
# The dynamics study's wall time per simulated second and its ratio to exact's.
TIMING_COLUMNS = frozenset({"fit_seconds", "us_per_query", "wall_s", "cpu_s", "max_rss_mb",
                            "seconds_per_simulated_second", "speed_up_over_exact"})  # fmt: skip


def csv_without_timings(path) -> str:
    """The CSV at ``path`` as text without its :data:`TIMING_COLUMNS` (for byte comparison)."""
    df = pd.read_csv(path)
    return df.drop(columns=[c for c in df.columns if c in TIMING_COLUMNS]).to_csv(index=False)

#: Per table (glob relative to results/): key columns, exactly compared columns,
#: skipped columns. Everything else is compared with rtol/atol.
TABLES = {
    "summary.csv": {
        "keys": ["geometry", "n", "variant", "boundary", "solver"],
        "exact": ["sampling", "iterations", "converged"],
        "skip": ["fit_seconds"],
        # Rounding-level quantities: equal when both stay below the floor.
        "floor": {
            "residual_rad": 1e-13,
            "datapoint_max_err": 1e-9,
            "velocity_jump": 1e-10,
            "acceleration_jump": 1e-10,
        },
    },
    # A claim measured below 1e-9 is a round-off-level quantity (theta_e at the data
    # points, the C2 jumps): its verdict is compared exactly, its value by the floor.
    "claims.csv": {
        "keys": ["id"],
        "exact": ["check", "verdict"],
        "skip": ["detail", "quote"],
        "floor": {"measured": 1e-9},
    },
    # Orders are log-log slopes over n = 33..513 through errors down to 4e-14 rad (the
    # core's absolute error at n = 513). The exact truth is float64-rounded: a change of
    # its working-precision solve (the same root to a few 1e-19 rad) moved those errors by
    # up to 2.2e-18 rad, 5e-5 of the smallest, and the orders by up to 1.7e-6 relative;
    # a slope through it moves by at most 5e-5 / ln(513/33) / 3 ~ 7e-6 relative.
    "convergence_orders.csv": {
        "keys": ["method", "boundary"],
        "exact": [],
        "skip": [],
        "rtols": {
            c: 1e-5
            for c in ("order_max", "order_interior", "order_abs", "order_interior_abs",
                      "order_core_abs")
        },
    },
    "solver_study.csv": {
        "keys": ["geometry", "n", "variant"],
        "exact": ["fixed_point_iterations", "newton_iterations"],
        "skip": [],
    },
    # A refused fit's residual and step count are chaotic (they depend on the last
    # bits of every BLAS kernel): such rows are compared by their status only. A
    # fitted curve's residual below CURVE_TOL (1e-12 rad) is round-off; its
    # contraction factor, the 50th root of a ratio of residuals near 1e-14 with
    # relative round-off up to ~5e-2, is good to ~1e-3. A fitted curve's step count
    # sums Newton's stages; where free links continue, their accepted steps are
    # decided at thresholds (jump, Armijo) on round-off: 21 vs 23 steps measured
    # between OpenBLAS's Prescott and Haswell kernels (150 deg, ratio 100), hence 25 %.
    "robustness.csv": {
        "keys": ["step_deg", "spacing_ratio", "seed", "solver"],
        "exact": ["status"],
        "skip": [],
        "status": ("status", "converged"),
        "floor": {"residual_rad": 1e-12},
        "rtols": {"contraction": 1e-3, "iterations": 0.25},
    },
    # Steered maps: every interpolation error lies far above round-off (>= 1e-8 rad);
    # the query timings are not results.
    "maps/summary.csv": {
        "keys": ["geometry", "grid", "method", "boundary"],
        "exact": [],
        "skip": ["us_per_query"],
    },
    # What the table buys: trajectory errors against the exact run (0 for exact itself).
    # A table's error is the difference of two runs that agree to 1e-6..1e-4 mm, 1e-9..1e-7
    # rad and 1e-4..1e-2 N; both carry the same float64 rounding (~1e-15 relative of 50 mm
    # and 1e4 N over <= 2500 damped RK4 steps), and the table's fit (BLAS) moves its data by
    # round-off: a difference moves by ~1e-8 relative of itself. Exudyn's (1e-3..1e-2 mm) is
    # Newton-converged to 1e-10 per step. Measured with OpenBLAS's Prescott kernels against
    # the default: <= 7e-9 relative (a designed table's travel error), Exudyn <= 4e-10; the
    # default rtol 1e-6 holds with margin. `note` is text of 1-2 digit values (the halving
    # change, Exudyn's differences and massless limit, the travel span) whose last digit
    # could flip: skipped, as the timing.
    "dynamics/summary.csv": {
        "keys": ["geometry", "road", "kinematics"],
        "exact": [],
        "skip": ["seconds_per_simulated_second", "note"],
    },
    # Truth vs Exudyn: round-off-level differences match while both are within the targets.
    "truth_check.csv": {
        "keys": ["geometry"],
        "exact": ["mechanism", "status", "travels_checked"],
        "skip": ["engine"],
        "floor": {"max_angle_diff_rad": 1e-12, "max_wheel_center_diff_mm": 1e-9},
    },
}
# Figure data: compared on all columns (row order is deterministic), with these
# exceptions per figure (compare_tables keyword arguments).
FIGURE_DATA = {
    "robustness.csv": {k: v for k, v in TABLES["robustness.csv"].items() if k != "skip"},
    # theta_e at the data points is round-off (1e-16..1e-14 rad) and moves with
    # the BLAS kernels; every error the figure is about lies above 1e-13 rad.
    "boundary_conditions.csv": {"floor": {"theta_e": 1e-13}},
    # The exact truth is float64-rounded (an angle moves by up to ~2e-16 rad, the
    # table's data with it); a max error moves by a few 1e-16 rad (atol 1e-15 rad),
    # theta_e by that over the mean spacing angle (>= 2.3e-4 rad at n = 513): 1e-11.
    "convergence.csv": {"atols": {"max_theta_e": 1e-11, "interior_max_theta_e": 1e-11}},
    "knots.csv": {"floor": {"theta_e": 1e-13}},
    "fig3_error.csv": {"floor": {"theta_e": 1e-13}},
    "fig4_error_zoom.csv": {"floor": {"theta_e": 1e-13}},
}
# Figures compared through their data only: their log axes draw round-off-level
# errors whose dips move with the CPU's kernels, or (the design figure) a count
# decided at a threshold (compare_designs).
DATA_ONLY_FIGURES = (
    "boundary_conditions.png",
    "knots.png",
    "design_points_vs_tolerance.png",
    "robustness.png",  # its cells print the median step counts of the fitted seeds
)
# The maps' per-geometry figure data (figures/maps/): a heat map holds an error at
# every truth sample (~5000 rows a geometry), so its baseline keeps every
# SAMPLED_EVERY-th travel and rack (and the bump steer every SAMPLED_EVERY-th travel);
# the results are compared on the baseline's rows. Errors are absolute (rad, deg):
# the truth's float64 rounding moves an angle error by a few 1e-16 rad (atol 1e-15)
# and a toe error by a few ulps of a toe of ~25 deg (atol 1e-12 deg).
SAMPLED_FIGURE_DATA = {
    "map_error_*.csv": {"grid": ["travel_mm", "rack_mm"], "keys": ["travel_mm", "rack_mm"]},
    "bump_steer_*.csv": {
        "grid": ["travel_mm"],
        "keys": ["rack_mm", "travel_mm", "method"],
        "atols": {"toe_err_deg": 1e-12},
    },
}
SAMPLED_FIGURE_DIR = "figures/maps"
SAMPLED_EVERY = 4
#: The design figure's data: see compare_designs.
DESIGN_FIGURE = "design_points_vs_tolerance.csv"
#: Relative spread of a design's certified max error between CPUs (measured: 3.7 %
#: between Intel and AMD EPYC kernels for bmw_e90_front, equidistributed, paper ends,
#: 1e-8 rad; the placement is iterated from measured errors), with margin.
DESIGN_RTOL = 0.05
FIGURE_DATA_GLOB = "figures/*.csv"
FIGURE_PNG_GLOB = "figures/*.png"
# Opt-in outputs made of timings (snakemake benchmarks), and the diff images a
# failed comparison leaves beside the results: never baselines.
UNREPRODUCIBLE = ("benchmarks",)
# The config the results come from (rule config_record), compared before anything else.
CONFIG_RECORD = "config.yaml"


def _label(row, keys):
    return ", ".join(f"{k}={row[k]}" for k in keys)


def compare_tables(
    actual: pd.DataFrame,
    baseline: pd.DataFrame,
    keys=(),
    exact=(),
    skip=(),
    floor=None,
    rtol=1e-6,
    atol=1e-15,
    name="table",
    limit=20,
    status=None,
    rtols=None,
    atols=None,
) -> list[str]:
    """Differences between two tables, one readable line each (empty: equal).

    Rows are matched on ``keys`` (or by position when there are none).
    Numeric columns not in ``exact`` may differ by ``atol + rtol * |baseline|``
    (``rtols``, ``atols``: column -> its own rtol, atol); NaN equals NaN; a column in ``floor``
    (name -> value) also matches when both values are at most that floor
    (round-off level quantities). ``status``: ``(column, value)``; a row where
    either table's ``column`` is not ``value`` is compared on that column only
    (the other numbers of a failed case are chaotic).
    """
    floor, rtols, atols = floor or {}, rtols or {}, atols or {}
    out = []
    keys = list(keys)
    if set(actual.columns) != set(baseline.columns):
        out.append(
            f"{name}: columns differ: missing {sorted(set(baseline) - set(actual))}, "
            f"new {sorted(set(actual) - set(baseline))}"
        )
    if keys:
        a = actual.set_index(keys)
        b = baseline.set_index(keys)
        missing, new = b.index.difference(a.index), a.index.difference(b.index)
        out += [
            f"{name}: row missing: {dict(zip(keys, np.atleast_1d(k), strict=True))}"
            for k in missing[:limit]
        ]
        out += [
            f"{name}: new row: {dict(zip(keys, np.atleast_1d(k), strict=True))}"
            for k in new[:limit]
        ]
        common = b.index.intersection(a.index, sort=False)
        a, b = a.loc[common].reset_index(), b.loc[common].reset_index()
    else:
        if len(actual) != len(baseline):
            return out + [f"{name}: {len(actual)} rows, baseline has {len(baseline)}"]
        a, b = actual.reset_index(drop=True), baseline.reset_index(drop=True)
    compared = np.ones(len(b), dtype=bool)
    if status is not None:
        col, value = status
        compared = ((a[col] == value) & (b[col] == value)).to_numpy()
    for col in b.columns:
        if col in keys or col in skip or col not in a.columns:
            continue
        va, vb = a[col], b[col]
        numeric = pd.api.types.is_numeric_dtype(vb) and pd.api.types.is_numeric_dtype(va)
        if numeric and col not in exact:
            x, y = va.to_numpy(float), vb.to_numpy(float)
            tol = atols.get(col, atol) + rtols.get(col, rtol) * np.abs(y)
            ok = (np.abs(x - y) <= tol) | (np.isnan(x) & np.isnan(y))
            if col in floor:
                ok |= (np.abs(x) <= floor[col]) & (np.abs(y) <= floor[col])
            bad = ~ok
        else:
            bad = ~((va.astype(str) == vb.astype(str)).to_numpy())
        if status is not None and col != status[0]:
            bad &= compared
        for i in np.flatnonzero(bad)[:limit]:
            where = _label(b.iloc[i], keys) if keys else f"row {i}"
            out.append(
                f"{name}: [{where}] column {col!r}: {va.iloc[i]!r} != baseline {vb.iloc[i]!r}"
            )
    return out


def compare_designs(actual: pd.DataFrame, baseline: pd.DataFrame, name="designs") -> list[str]:
    """Differences between two design tables, allowing what a threshold decides.

    Columns ``geometry, strategy, boundary, tol_rad, n, max_err_rad``. The same
    ``n``: both certified errors within the tolerance and within
    :data:`DESIGN_RTOL` of each other. ``n`` one apart: allowed when the smaller
    design's certified error lies within :data:`DESIGN_RTOL` of the tolerance
    (it just passed here and just failed there). Anything else is a difference.
    """
    keys = ["geometry", "strategy", "boundary", "tol_rad"]
    out = compare_tables(actual, baseline, keys, skip=["n", "max_err_rad"], name=name)
    m = actual.merge(baseline, on=keys, suffixes=("", "_base"))
    for _, r in m.iterrows():
        where = _label(r, keys)
        if r.n == r.n_base:
            close = abs(r.max_err_rad - r.max_err_rad_base) <= DESIGN_RTOL * r.max_err_rad_base
            if not (close and max(r.max_err_rad, r.max_err_rad_base) <= r.tol_rad):
                out.append(
                    f"{name}: [{where}] max_err_rad {r.max_err_rad!r} != baseline "
                    f"{r.max_err_rad_base!r}"
                )
        else:
            smaller = r.max_err_rad if r.n < r.n_base else r.max_err_rad_base
            near = (1.0 - DESIGN_RTOL) * r.tol_rad <= smaller <= r.tol_rad
            if not (abs(r.n - r.n_base) == 1 and near):
                out.append(f"{name}: [{where}] n {r.n} != baseline {r.n_base}")
    return out


def compare_png(actual, baseline, tol: float, diff_dir) -> str | None:
    """RMS comparison of two PNGs (``None`` when within ``tol``).

    ``actual`` is copied into ``diff_dir`` first, so the ``*-failed-diff.png``
    that matplotlib writes beside it on failure lands there, never in
    ``results/``.
    """
    import shutil

    from matplotlib.testing.compare import compare_images

    diff_dir = Path(diff_dir)
    diff_dir.mkdir(parents=True, exist_ok=True)
    copy = diff_dir / Path(actual).name
    shutil.copyfile(actual, copy)
    return compare_images(str(baseline), str(copy), tol=tol, in_decorator=False)


def config_mismatch(results, baseline_dir) -> str | None:
    """Why ``results`` do not come from the baselines' config (``None`` when they do).

    Both directories hold the ``config.yaml`` written by the pipeline's
    ``config_record`` rule; the message names the keys that differ.
    """
    import yaml

    from quatspline.study.config import config_differences

    got, want = Path(results) / CONFIG_RECORD, Path(baseline_dir) / CONFIG_RECORD
    if not got.is_file():
        return f"{got} is missing (results of an older pipeline): rerun `snakemake --cores 2`"
    a = yaml.safe_load(got.read_text(encoding="utf-8"))["config"]
    b = yaml.safe_load(want.read_text(encoding="utf-8"))["config"]
    diff = config_differences(a, b)
    diff.pop("run", None)  # names the output directory only (--config run=NAME)
    # The solve path: the same curves to rounding, so the same baselines (tested on both).
    diff.pop("compiled_solves", None)
    if not diff:
        return None
    keys = "; ".join(f"{k} = {v!r} (baseline {_dotted(b, k)!r})" for k, v in diff.items())
    return f"results/ come from another config than the baselines: {keys}"


def _dotted(d, key):
    for part in key.split("."):
        d = d.get(part) if isinstance(d, dict) else None
    return d


def sampled_spec(name: str) -> dict | None:
    """The :data:`SAMPLED_FIGURE_DATA` entry of a file name (``None``: not sampled)."""
    from fnmatch import fnmatch

    return next((v for k, v in SAMPLED_FIGURE_DATA.items() if fnmatch(name, k)), None)


def sample_rows(table: pd.DataFrame, grid, every: int = SAMPLED_EVERY) -> pd.DataFrame:
    """The rows at every ``every``-th distinct value (first included) of each ``grid`` column."""
    keep = np.ones(len(table), dtype=bool)
    for col in grid:
        values = np.unique(table[col].to_numpy())
        keep &= table[col].isin(values[::every]).to_numpy()
    return table[keep].reset_index(drop=True)


def compare_sampled(actual: pd.DataFrame, baseline: pd.DataFrame, spec: dict, name: str):
    """:func:`compare_tables` of a sampled baseline against the same rows of ``actual``."""
    keys = spec["keys"]
    rows = actual.set_index(keys).index.isin(baseline.set_index(keys).index)
    missing_grid = len(baseline) - int(rows.sum())
    out = [f"{name}: {missing_grid} baseline rows missing"] if missing_grid else []
    return out + compare_tables(
        actual[rows], baseline, keys, name=name, atols=spec.get("atols"), rtol=1e-6, atol=1e-15
    )


def baseline_files(results: Path) -> list[Path]:
    """The result files that have baselines, relative to ``results``."""
    results = Path(results)
    files = [Path(t) for t in (CONFIG_RECORD, *TABLES) if (results / t).exists()]
    for pattern in (FIGURE_DATA_GLOB, FIGURE_PNG_GLOB):
        files += sorted(
            p.relative_to(results)
            for p in results.glob(pattern)
            if not p.name.startswith(UNREPRODUCIBLE) and not p.stem.endswith("-failed-diff")
        )
    files += sorted(
        p.relative_to(results)
        for p in (results / SAMPLED_FIGURE_DIR).glob("*.csv")
        if sampled_spec(p.name) is not None
    )
    return files


def update_baselines(results, baseline_dir) -> list[Path]:
    """Copy the current results that have baselines into ``baseline_dir``."""
    import shutil

    from quatspline.study.csv_output import write_csv

    results, baseline_dir = Path(results), Path(baseline_dir)
    copied = []
    for rel in baseline_files(results):
        (baseline_dir / rel).parent.mkdir(parents=True, exist_ok=True)
        spec = sampled_spec(rel.name) if rel.parent == Path(SAMPLED_FIGURE_DIR) else None
        if spec is None:
            shutil.copyfile(results / rel, baseline_dir / rel)
        else:
            table = sample_rows(pd.read_csv(results / rel), spec["grid"])
            write_csv(table, baseline_dir / rel)
        copied.append(baseline_dir / rel)
    return copied


if (
    __name__ == "__main__"
):  # python -m quatspline.study.regression results tests/regression/baseline
    import sys

    for path in update_baselines(*sys.argv[1:3]):
        print(path)
