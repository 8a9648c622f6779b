"""Figures of a user's table: its estimated error per data interval, and the measured one.

Drawn with the study's style and saved with
:func:`~quatspline.study.plotting.save_figure` (PNG, PDF, the plotted data as
CSV). Errors in rad on a log axis, travel in mm.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from quatspline.accuracy import estimate_error, measure_error
from quatspline.pose import PoseSpline
from quatspline.study.plotting import save_figure, style

__all__ = ["check_figure"]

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
