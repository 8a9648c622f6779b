"""Figures of a user's table: estimated and measured error per interval, and case figures.

The case figures (errors, end conditions, knots, peers) are those of a
geometry, for a table with a truth. Drawn with the study's style and saved with
:func:`~quatspline.study.plotting.save_figure` (PNG, PDF, the plotted data as
CSV). Errors in rad on a log axis, travel in mm.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from quatspline.accuracy import estimate_error, measure_error
from quatspline.pose import PoseSpline
from quatspline.study.figures import case_figures
from quatspline.study.plotting import save_figure, style
from quatspline.study.studies.user_tables import load_entry, table_boundaries

__all__ = ["check_figure", "user_table_error_figures", "user_table_figures"]

_FLOOR = 1e-16


def check_figure(name: str, table, boundaries, stem, truth=None):
    """Max error per data interval vs interval midpoint: estimated (lines), measured (dots).

    One colour per boundary (Newton fits); the measured error needs ``truth``.
    """
    mid = 0.5 * (table.travel[1:] + table.travel[:-1])
    rows = []
    for b in boundaries:
        est = estimate_error(table, b, "newton")
        meas = np.full(mid.size, np.nan)
        if truth is not None:
            meas = measure_error(PoseSpline.from_table(table, b, "newton"), truth).interval_errors
        rows.append(
            pd.DataFrame(
                {
                    "boundary": b,
                    "travel_mid_mm": mid,
                    "estimated_rad": est.interval_errors,
                    "measured_rad": meas,
                }
            )
        )
    data = pd.concat(rows, ignore_index=True)
    with style():
        fig, ax = plt.subplots(figsize=(7.0, 4.2))
        for b, g in data.groupby("boundary", sort=False):
            (line,) = ax.semilogy(
                g.travel_mid_mm, np.maximum(g.estimated_rad, _FLOOR), label=f"{b}, estimated"
            )
            if truth is not None:
                ax.semilogy(
                    g.travel_mid_mm,
                    np.maximum(g.measured_rad, _FLOOR),
                    "o",
                    color=line.get_color(),
                    markersize=3,
                    label=f"{b}, measured",
                )
        # lower limit a decade below the smallest value (rounded to a decade: stable)
        values = data[["estimated_rad", "measured_rad"]].to_numpy()
        low = np.nanmin(np.where(values > _FLOOR, values, np.nan))
        bottom = 10.0 ** (np.floor(np.log10(low)) - 1.0)
        ax.plot(table.travel, np.full(table.travel.size, bottom), "|", color="k", markersize=6)
        ax.set_ylim(bottom=bottom / 2)
        ax.set_xlabel("wheel travel (mm)")
        ax.set_ylabel("max angle error per data interval (rad)")
        how = "estimated from the table (refits on every 2nd/4th point)"
        ax.set_title(f"Interpolation error of table {name}, n = {len(table)}\n{how}")
        ax.legend(fontsize=7, ncol=2)
        fig.tight_layout()
        return save_figure(fig, stem, data)


def user_table_figures(entry: dict, boundaries, diagnostics_csv, out_dir) -> None:
    """``check`` and ``solver_convergence`` figures of one table in ``out_dir``."""
    table, truth = load_entry(entry)
    out = Path(out_dir)
    check_figure(entry["name"], table, table_boundaries(table, boundaries), out / "check", truth)
    diags = pd.read_csv(diagnostics_csv)
    case_figures.solver_convergence({len(table): diags}, out / "solver_convergence", entry["name"])


def user_table_error_figures(entry, errors_csv, out_dir, paper_method, peers) -> None:
    """The error figures of a table with a truth (as a geometry's), in ``out_dir``."""
    table, _ = load_entry(entry)
    name, n, out = entry["name"], len(table), Path(out_dir)
    errors = {n: pd.read_csv(errors_csv)}
    pm = {k: paper_method[k] for k in ("variant", "boundary", "solver")}
    case_figures.fig3_error(errors, {n: table.travel}, out / "fig3_error", name, pm)
    case_figures.boundary_conditions(errors, out / "boundary_conditions", name)
    case_figures.knots(errors, out / "knots", name)
    if peers:
        case_figures.peers(errors[n], out / "peers", name, n, pm, peers)
