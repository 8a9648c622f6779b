"""Figures of the dynamics study ("What the table buys").

Inputs are the study's CSV files (:mod:`quatspline.study.studies.dynamics`): a
case's time series ``results/dynamics/{geometry}/{road}.csv`` and the summary.
Each function draws inside :func:`~quatspline.study.plotting.style` and saves
PNG, PDF and the plotted data (CSV) with
:func:`~quatspline.study.plotting.save_figure`, returning the written paths.

* :func:`figure_response`: travel and spring force against time, every
  kinematics overlaid (they agree to far below a line's width: the panels
  show what was simulated, the error figure how far apart the runs are);
* :func:`figure_errors`: the travel, angle and spring-force error of each
  table and of Exudyn against exact, against time, on log axes;
* :func:`figure_cost`: wall time per simulated second per kinematics and
  case, with the largest travel error written next to each bar. Its bars are
  timings: the PNG and the ``seconds_per_simulated_second`` column of its data
  differ between runs (the other columns do not).
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from matplotlib.ticker import NullLocator

from quatspline.study.plotting import save_figure, style
from quatspline.study.studies.dynamics import trajectory_errors

__all__ = ["figure_cost", "figure_errors", "figure_response"]

#: Errors below (exact zeros: the start at rest) are drawn at these floors.
FLOORS = {"travel_err_mm": 1e-12, "angle_err_rad": 1e-15, "spring_force_err_N": 1e-9}
_STYLE = {"exact": dict(color="black", lw=2.4, alpha=0.35, zorder=1),
          "exudyn": dict(color="tab:orange", lw=1.0, ls=":", zorder=3)}  # fmt: skip
_TABLE_COLOURS = ["tab:blue", "tab:red", "tab:green", "tab:purple", "tab:brown"]


def _styles(names) -> dict:
    out, k = {}, 0
    for name in names:
        if name in _STYLE:
            out[name] = _STYLE[name]
        else:
            out[name] = dict(color=_TABLE_COLOURS[k % len(_TABLE_COLOURS)], lw=1.0, ls="--",
                             zorder=2)  # fmt: skip
            k += 1
    return out


def _read(table) -> pd.DataFrame:
    return table.copy() if isinstance(table, pd.DataFrame) else pd.read_csv(table)


def figure_response(series_csv, stem, title: str):
    """Travel and spring force against time for every kinematics of one case.

    The data CSV: ``kinematics, time_s, road_mm, travel_mm, spring_force_N``.
    """
    df = _read(series_csv)
    names = list(dict.fromkeys(df.kinematics))
    styles = _styles(names)
    with style():
        # A fixed layout (constrained layout's tight boxes cost seconds on long series).
        fig, (top, bottom) = plt.subplots(2, 1, figsize=(7.0, 5.6), sharex=True)
        fig.subplots_adjust(left=0.12, right=0.97, bottom=0.09, top=0.84, hspace=0.08)
        exact = df[df.kinematics == "exact"]
        top.plot(exact.time_s, exact.road_mm, color="0.55", lw=0.8, label="road")
        for name in names:
            run = df[df.kinematics == name]
            top.plot(run.time_s, run.travel_mm, label=name, **styles[name])
            bottom.plot(run.time_s, run.spring_force_N, label=name, **styles[name])
        top.set_ylabel("travel, road (mm)")
        bottom.set_ylabel("spring force (N)")
        bottom.set_xlabel("time (s)")
        fig.legend(
            *top.get_legend_handles_labels(),
            loc="upper center",
            ncol=3,
            bbox_to_anchor=(0.54, 0.945),
        )  # above the panels, off the curves
        fig.suptitle(title, y=0.99)
        data = df[["kinematics", "time_s", "road_mm", "travel_mm", "spring_force_N"]]
        return save_figure(fig, stem, data.reset_index(drop=True))


def figure_errors(series_csv, stem, title: str):
    """The errors against exact over time, log axes: travel, angle, spring force.

    The data CSV: :func:`~quatspline.study.studies.dynamics.trajectory_errors`.
    """
    err = trajectory_errors(_read(series_csv))
    names = list(dict.fromkeys(err.kinematics))
    styles = _styles(names)
    labels = {"travel_err_mm": "travel error (mm)", "angle_err_rad": "angle error (rad)",
              "spring_force_err_N": "spring-force error (N)"}  # fmt: skip
    with style():
        fig, axes = plt.subplots(3, 1, figsize=(7.0, 6.6), sharex=True)
        fig.subplots_adjust(left=0.12, right=0.97, bottom=0.08, top=0.93, hspace=0.08)
        for ax, (col, label) in zip(axes, labels.items(), strict=True):
            for name in names:
                run = err[err.kinematics == name]
                s = dict(styles[name], ls="-", alpha=1.0, lw=1.0)
                ax.semilogy(run.time_s, np.maximum(run[col], FLOORS[col]), label=name, **s)
            ax.set_ylabel(label)
            # No minor ticks over ten decades: their layout is most of the figure's cost.
            ax.yaxis.set_minor_locator(NullLocator())
        axes[-1].set_xlabel("time (s)")
        axes[0].legend(loc="lower right", ncol=len(names))
        fig.suptitle(title + ": error against exact kinematics")
        return save_figure(fig, stem, err)


def figure_cost(summary_csv, stem, title: str = "Cost per simulated second"):
    """Horizontal bars of wall time per simulated second, one panel per (geometry, road).

    Next to each bar its largest travel and angle error against exact. The data
    CSV: ``geometry, road, kinematics, seconds_per_simulated_second,
    max_travel_err_mm, max_angle_err_rad``.
    """
    df = _read(summary_csv)
    cases = list(dict.fromkeys(zip(df.geometry, df.road, strict=True)))
    ncol = 2 if len(cases) > 1 else 1
    nrow = -(-len(cases) // ncol)
    kinds = list(dict.fromkeys(df.kinematics))
    styles = _styles(kinds)
    with style():
        height = 0.5 * len(kinds) * nrow + 1.4
        fig, axes = plt.subplots(nrow, ncol, figsize=(5.2 * ncol, height), squeeze=False)
        # A fixed layout (constrained layout's tight boxes are a third of the cost): room for
        # the kinematics' names left of each column, the two-line title on top.
        fig.subplots_adjust(left=1.4 / (5.2 * ncol), right=0.98, bottom=0.55 / height,
                            top=1.0 - 0.85 / height, wspace=0.5 if ncol > 1 else 0.2,
                            hspace=1.1 / (0.5 * len(kinds)))  # fmt: skip
        for ax, (g, r) in zip(axes.ravel(), cases, strict=False):
            rows = df[(df.geometry == g) & (df.road == r)].set_index("kinematics").reindex(kinds)
            y = np.arange(len(kinds))
            cost = rows.seconds_per_simulated_second.to_numpy(float)
            xmax = 2.2 * float(np.nanmax(cost))  # room for the text right of the bars
            base = float(rows.seconds_per_simulated_second.get("exact", np.nan))
            ax.barh(y, cost, color=[styles[k]["color"] for k in kinds], alpha=0.8)
            for yk, k, c in zip(y, kinds, cost, strict=True):
                if not np.isfinite(c):
                    continue
                row = rows.loc[k]
                text = (
                    "reference"
                    if k == "exact"
                    else f"{row.max_travel_err_mm:.1e} mm, {row.max_angle_err_rad:.1e} rad"
                    + (f"; {base / c:.1f}x" if np.isfinite(base) else "")
                )
                ax.text(c + 0.02 * xmax, yk, text, va="center", fontsize=7.5)  # fmt: skip
            ax.set_yticks(y, kinds)
            ax.invert_yaxis()
            ax.set_xlim(0.0, xmax)
            ax.set_title(f"{g}, {r}")
            ax.set_xlabel("wall time per simulated second (s)")
            ax.grid(axis="y", visible=False)
        for ax in axes.ravel()[len(cases) :]:
            ax.set_visible(False)
        fig.suptitle(
            f"{title}\n(bars: wall time; text: max travel and angle error against exact; "
            "speed-up over exact)",
            fontsize="medium",
        )
        cols = ["geometry", "road", "kinematics", "seconds_per_simulated_second",
                "max_travel_err_mm", "max_angle_err_rad"]  # fmt: skip
        return save_figure(fig, stem, df[cols].reset_index(drop=True))
