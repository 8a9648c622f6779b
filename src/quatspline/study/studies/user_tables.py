"""Users' look-up tables in the pipeline (config key ``tables``).

Each entry names a CSV table (any format :func:`quatspline.tables.read_table`
reads; ``options`` are its keyword arguments) and optionally a dense truth CSV
(travel column, ``qx, qy, qz, qw`` or ``r11..r33``, optionally
``wc_x, wc_y, wc_z``). A table runs through the study's variants that apply
to one given set of points: ``nonuniform`` (knots = travel) and
``uniform-index`` (knots = point index) -- ``uniform-travel`` needs uniformly
spaced points the user did not give --, every configured boundary (``clamped``
only when the table has the end rates ``wx_body, wy_body, wz_body``), every
solver and peer. With a truth the per-case tables are those of a geometry
(:func:`quatspline.study.studies.case.run_case`, sampling ``table``); without one the
summary has the fits' diagnostics and no measured error, and
:func:`check_table` gives the error estimated from the table alone
(:mod:`quatspline.accuracy`), next to the measured one when there is a truth.
Travel in mm, angles in rad, wheel centre in mm.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from quatspline.accuracy import estimate_error, measure_error
from quatspline.metrics import successive_angles
from quatspline.pose import PoseSpline
from quatspline.rotations.quaternion import continuous_signs
from quatspline.study.studies.case import SUMMARY_COLUMNS, CaseTables, run_case
from quatspline.study.studies.variants import fit_variant, variant_grid
from quatspline.tables import read_table

__all__ = [
    "CHECK_COLUMNS",
    "TABLE_VARIANTS",
    "check_table",
    "collect_checks",
    "datapoints_frame",
    "load_entry",
    "table_case",
    "table_boundaries",
    "table_grid",
    "user_table",
]

#: The study's variants that apply to a user's table (its own points).
TABLE_VARIANTS = ("nonuniform", "uniform-index")
SAMPLING = "table"
#: Columns of :func:`check_table`.
CHECK_COLUMNS = [
    "table",
    "n",
    "boundary",
    "estimated_max_error_rad",
    "observed_order",
    "worst_lo_mm",
    "worst_hi_mm",
    "max_error_rad",
    "estimate_ratio",
    "estimated_wc_max_err_mm",
    "wc_max_err_mm",
]


def load_entry(entry: dict, base=".") -> tuple:
    """``(table, truth or None)`` of a config entry, paths relative to ``base``."""
    base = Path(base)
    table = read_table(base / entry["csv"], **entry.get("options", {}))
    truth = None
    if entry.get("truth"):
        truth = read_table(base / entry["truth"], time_column=table.time_column)
    return table, truth


def datapoints_frame(table) -> pd.DataFrame:
    """The table in the suite's datapoints columns (travel_mm, qx..qw, angle_to_next_rad, ...)."""
    q = continuous_signs(table.rotation.as_quat())
    cols = {"travel_mm": table.travel}
    cols.update(zip(("qx", "qy", "qz", "qw"), q.T, strict=True))
    cols["angle_to_next_rad"] = np.append(successive_angles(table.rotation), np.nan)
    for names, arr in (
        (("wx_body", "wy_body", "wz_body"), table.body_rate),
        (("wc_x", "wc_y", "wc_z"), table.wheel_centre),
        (("wc_vx", "wc_vy", "wc_vz"), table.wheel_centre_rate),
    ):
        if arr is not None:
            cols.update(zip(names, arr.T, strict=True))
    return pd.DataFrame(cols)


def _truth_frame(table, truth) -> pd.DataFrame:
    inside = (truth.travel >= table.travel[0]) & (truth.travel <= table.travel[-1])
    if not np.any(inside):
        raise ValueError(f"{truth.path}: no truth sample inside the table's travel range")
    q = continuous_signs(truth.rotation[inside].as_quat())
    cols = {"travel_mm": truth.travel[inside]}
    cols.update(zip(("qx", "qy", "qz", "qw"), q.T, strict=True))
    if truth.wheel_centre is not None:
        cols.update(zip(("wc_x", "wc_y", "wc_z"), truth.wheel_centre[inside].T, strict=True))
    return pd.DataFrame(cols)


def table_boundaries(table, boundaries) -> list[str]:
    """The configured boundaries that apply (clamped needs the table's end rates)."""
    return [b for b in boundaries if b != "clamped" or table.body_rate is not None]


def table_grid(table, grid: dict):
    """The variants of ``grid`` (keys variants, boundaries, solvers, peers) for ``table``."""
    variants = [v for v in grid["variants"] if v in TABLE_VARIANTS]
    return variant_grid(
        variants, table_boundaries(table, grid["boundaries"]), grid["solvers"], grid["peers"]
    )


def check_table(name: str, table, boundaries, truth=None) -> pd.DataFrame:
    """The estimated (and, with a truth, measured) max error per boundary (Newton fits)."""
    rows = []
    for b in table_boundaries(table, boundaries):
        est = estimate_error(table, b, "newton")
        row = {
            "table": name,
            "n": len(table),
            "boundary": b,
            "estimated_max_error_rad": est.max_error_rad,
            "observed_order": est.order,
            "worst_lo_mm": est.worst_interval[1],
            "worst_hi_mm": est.worst_interval[2],
            "estimated_wc_max_err_mm": est.max_wheel_centre_error_mm,
        }
        if truth is not None:
            rep = measure_error(PoseSpline.from_table(table, b, "newton"), truth)
            row.update(
                max_error_rad=rep.max_error_rad,
                estimate_ratio=est.max_error_rad / rep.max_error_rad,
                wc_max_err_mm=rep.max_wheel_centre_error_mm,
            )
        rows.append(row)
    return pd.DataFrame(rows).reindex(columns=CHECK_COLUMNS)


def _fits_without_truth(name, table, dp, specs, tol, max_iter) -> CaseTables:
    rows, controls, diags = [], [], []
    for spec in specs:
        fit = fit_variant(spec, dp, tol, max_iter)
        keys = {"variant": spec.variant, "boundary": spec.boundary, "solver": spec.solver}
        rows.append(
            {
                **keys,
                "geometry": name,
                "n": len(table),
                "sampling": SAMPLING,
                "theta_deg": np.degrees(np.mean(successive_angles(table.rotation))),
                "iterations": fit.iterations,
                "residual_rad": fit.residual,
                "converged": fit.converged,
                "fit_seconds": fit.fit_seconds,
            }
        )
        if fit.spline is not None:
            q = fit.spline.control_points.as_quat()
            controls.append(
                pd.DataFrame({**keys, "index": np.arange(-1, q.shape[0] - 1)}).assign(
                    qx=q[:, 0], qy=q[:, 1], qz=q[:, 2], qw=q[:, 3]
                )
            )
        if fit.history:
            diags.append(
                pd.DataFrame(
                    {**keys, "iteration": np.arange(len(fit.history)), "residual_rad": fit.history}
                )
            )
    errors = pd.DataFrame(
        columns=["variant", "boundary", "solver", "travel_mm", "theta_e", "err_rad", "wc_err_mm"]
    )
    return CaseTables(
        pd.DataFrame(rows).reindex(columns=SUMMARY_COLUMNS),
        errors,
        pd.concat(controls, ignore_index=True) if controls else pd.DataFrame(),
        pd.concat(diags, ignore_index=True) if diags else pd.DataFrame(),
        pd.DataFrame(columns=["travel_mm", "qx", "qy", "qz", "qw"]),
    )


def table_case(name: str, table, truth, grid: dict, tol, max_iter, interior) -> CaseTables:
    """Every applicable variant fitted to one user table (errors only with a truth)."""
    dp = datapoints_frame(table)
    specs = table_grid(table, grid)
    if truth is None:
        return _fits_without_truth(name, table, dp, specs, tol, max_iter)
    tables = run_case(
        name,
        len(table),
        _truth_frame(table, truth),
        {"constant-angle": dp, "uniform": dp},
        specs,
        tol,
        max_iter,
        interior,
    )
    tables.summary["sampling"] = SAMPLING
    return tables


# Pipeline steps (workflow/scripts/user_table*.py) --------------------------------------------


def user_table(entry: dict, grid: dict, tol, max_iter, interior, outputs: dict) -> None:
    """Case tables and the check of one config entry.

    ``outputs`` maps ``summary, errors, controls, diagnostics, check`` to paths.
    """
    from quatspline.study.csv_output import write_csv

    table, truth = load_entry(entry)
    name = entry["name"]
    tables = table_case(
        name, table, truth, grid, tol, max_iter, (interior["first"], interior["last_from_end"])
    )
    for key in ("summary", "errors", "controls", "diagnostics"):
        write_csv(getattr(tables, key), outputs[key])
    write_csv(check_table(name, table, grid["boundaries"], truth), outputs["check"])


def collect_checks(check_csvs, out_csv) -> None:
    """All tables' checks in one CSV (``results/tables.csv``)."""
    from quatspline.study.csv_output import write_csv

    frames = [pd.read_csv(p) for p in check_csvs]
    write_csv(pd.concat(frames, ignore_index=True).reindex(columns=CHECK_COLUMNS), out_csv)
