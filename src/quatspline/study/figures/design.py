"""Figures of the design study: table points needed against tolerance, and errors.

Inputs are the design study's tables (:mod:`quatspline.study.studies.design`); each
function draws inside :func:`~quatspline.study.plotting.style` and saves PNG,
PDF and the plotted data (CSV) with :func:`~quatspline.study.plotting.save_figure`.
Travel in mm, errors in rad.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from quatspline.study.plotting import save_figure, style
from quatspline.study.studies.design import PAPER_DESIGN

__all__ = ["figure_errors", "figure_points_vs_tolerance"]

_STRATEGY_COLORS = {
    "uniform": "tab:gray",
    "constant-angle": "tab:blue",
    "end-refined": "tab:green",
    "equidistributed": "tab:red",
    "adaptive": "tab:purple",
}
_BOUNDARY_STYLES = {"paper": ":", "natural": "-.", "clamped": "-", "not-a-knot": "--"}


def _legend(fig, strategies, boundaries):
    from matplotlib.lines import Line2D

    handles = [Line2D([], [], color="black", lw=3.0, marker="o", label="paper's method")]
    handles += [Line2D([], [], color=_STRATEGY_COLORS[s], label=s) for s in strategies]
    handles += [
        Line2D([], [], color="0.3", ls=_BOUNDARY_STYLES[b], label=f"ends: {b}") for b in boundaries
    ]
    fig.legend(handles=handles, loc="outside right center", fontsize="small")


def figure_points_vs_tolerance(results: pd.DataFrame, stem, labels: dict | None = None):
    """Log-log figure of the table points needed against the tolerance.

    One line per strategy x boundary, one panel per geometry; the paper's
    method drawn thick in black. ``labels`` maps a geometry to its display name.
    """
    geometries = list(dict.fromkeys(results.geometry))
    strategies = list(dict.fromkeys(results.strategy))
    boundaries = list(dict.fromkeys(results.boundary))
    with style():
        fig, axes = plt.subplots(
            1,
            len(geometries),
            figsize=(3.6 * len(geometries) + 1.8, 3.8),
            sharey=True,
            squeeze=False,
            layout="constrained",
        )
        for ax, geometry in zip(axes[0], geometries, strict=True):
            g = results[results.geometry == geometry]
            for (strategy, boundary), d in g.groupby(["strategy", "boundary"], sort=False):
                d = d.sort_values("tol_rad")
                if (strategy, boundary) == PAPER_DESIGN:
                    ax.plot(d.tol_rad, d.n, color="black", lw=3.5, marker="o", zorder=1)
                else:
                    ax.plot(
                        d.tol_rad,
                        d.n,
                        color=_STRATEGY_COLORS[strategy],
                        ls=_BOUNDARY_STYLES[boundary],
                        lw=1.3,
                        marker=".",
                        ms=4,
                    )
            ax.set_xscale("log")
            ax.set_yscale("log")
            ax.invert_xaxis()
            ax.set_title((labels or {}).get(geometry, geometry))
            ax.set_xlabel("tolerance, max angle error (rad)")
            ax.grid(True, which="major", alpha=0.4)
        axes[0][0].set_ylabel("table points needed, n")
        _legend(fig, strategies, boundaries)
        fig.suptitle("Look-up table size for a tolerance (certified max error)")
        return save_figure(fig, stem, results)


def _interval_envelope(travel_mm, err, points):
    """Per table interval ``[t_i, t_{i+1}]`` the max of the dense errors in it."""
    k = np.clip(np.searchsorted(points, travel_mm, side="right") - 1, 0, points.size - 2)
    env = np.zeros(points.size - 1)
    np.maximum.at(env, k, err)
    return env


def figure_errors(
    errors: pd.DataFrame,
    tables: pd.DataFrame,
    results: pd.DataFrame,
    stem,
    tol: float,
    labels: dict | None = None,
):
    """Error along the travel of the chosen tables at ``tol``.

    Per geometry, for each strategy its smallest table (best end conditions),
    and the paper's method. ``labels`` maps a geometry to its display name.

    Drawn as the envelope of the error humps: in each table interval, the max of
    the dense samples there (a step); the plotted data are these envelopes.
    """
    at = errors[np.isclose(errors.tol_rad, tol, rtol=1e-12, atol=0.0)]
    geometries = list(dict.fromkeys(at.geometry))
    sizes = results[np.isclose(results.tol_rad, tol, rtol=1e-12, atol=0.0)]
    rows = []
    for geometry in geometries:
        s = sizes[sizes.geometry == geometry].sort_values(["n", "max_err_rad"], kind="stable")
        picks = [PAPER_DESIGN] + [
            (st, s[s.strategy == st].iloc[0].boundary) for st in dict.fromkeys(s.strategy)
        ]
        for st, b in dict.fromkeys(picks):
            sel = dict(geometry=geometry, strategy=st, boundary=b)
            pts = _select(tables, tol, **sel).travel_mm.to_numpy()
            d = _select(at, tol, **sel)
            env = _interval_envelope(d.travel_mm.to_numpy(), d.err_rad.to_numpy(), pts)
            rows.append(
                pd.DataFrame(
                    {
                        **sel,
                        "n": pts.size,
                        "travel_mm": pts,
                        "interval_max_err_rad": np.append(env, env[-1]),
                    }
                )
            )
    data = pd.concat(rows, ignore_index=True)
    with style():
        fig, axes = plt.subplots(
            1,
            len(geometries),
            figsize=(3.9 * len(geometries), 4.6),
            sharey=True,
            squeeze=False,
            layout="constrained",
        )
        for ax, geometry in zip(axes[0], geometries, strict=True):
            g = data[data.geometry == geometry]
            for (st, b), d in g.groupby(["strategy", "boundary"], sort=False):
                paper = (st, b) == PAPER_DESIGN
                ax.step(
                    d.travel_mm,
                    np.maximum(d.interval_max_err_rad, 1e-16),
                    where="post",
                    color="black" if paper else _STRATEGY_COLORS[st],
                    lw=2.0 if paper else 1.0,
                    zorder=5 if paper else 2,
                    label=f"{'paper: ' if paper else ''}{st}, {b}, n = {int(d.n.iloc[0])}",
                )
            ax.axhline(tol, color="0.4", lw=0.8, ls="--")
            ax.set_yscale("log")
            ax.set_ylim(tol * 1e-5, tol * 2.0)
            ax.set_title((labels or {}).get(geometry, geometry))
            ax.set_xlabel("wheel travel (mm)")
            ax.legend(
                fontsize="x-small",
                loc="upper center",
                bbox_to_anchor=(0.5, -0.16),
                ncol=2,
                frameon=False,
            )
        axes[0][0].set_ylabel("max angle error per table interval (rad)")
        fig.suptitle(
            f"Smallest table per strategy at tol = {tol:.0e} rad (dashed): error along the travel"
        )
        return save_figure(fig, stem, data)


def _select(df, tol, **where):
    mask = np.isclose(df.tol_rad, tol, rtol=1e-12, atol=0.0)
    for k, v in where.items():
        mask &= (df[k] == v).to_numpy()
    return df[mask]
