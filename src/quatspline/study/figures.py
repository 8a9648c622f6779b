"""The study's figures (the paper's Figs. 2-4 and the extensions), one function each.

Inputs are the pipeline's tables as DataFrames; each function draws inside
:func:`~quatspline.study.plotting.style` and saves PNG, PDF and the plotted
arrays (CSV) under ``stem`` with :func:`~quatspline.study.plotting.save_figure`.
Travel in mm; angles in degrees on axes; theta_e dimensionless.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from quatspline.study.plotting import save_figure, style

__all__ = [
    "fig2_spacing",
    "fig3_error",
    "boundary_conditions",
    "knots",
    "solver_convergence",
    "peers",
    "geometries",
]

_FLOOR = 1e-16  # log axes: exact zeros are drawn at this level, the axes start there


def _log_bottom(ax):
    # A fixed lower limit: autoscaling to round-off-level values (zeros at data
    # points) would move the axis with the last bits of the arithmetic.
    ax.set_ylim(bottom=_FLOOR / 2)


_BOUNDARIES = ("paper", "natural", "clamped", "not-a-knot")


def _select(df, **where):
    mask = np.ones(len(df), bool)
    for k, v in where.items():
        mask &= (df[k] == v).to_numpy()
    return df[mask]


def _stack(frames: dict, key: str) -> pd.DataFrame:
    return pd.concat([f.assign(**{key: k}) for k, f in frames.items()], ignore_index=True)


def fig2_spacing(datapoints: dict, stem, geometry: str):
    """Angle between successive data points vs travel (paper Fig. 2), both samplings.

    ``datapoints`` maps ``(sampling, n)`` to a ``datapoints_table``.
    """
    rows = []
    for (sampling, n), df in sorted(datapoints.items()):
        x = df["travel_mm"].to_numpy()
        ang = df["angle_to_next_rad"].to_numpy()[:-1]
        rows.append(
            pd.DataFrame(
                {
                    "sampling": sampling,
                    "n": n,
                    "travel_mid_mm": 0.5 * (x[1:] + x[:-1]),
                    "angle_deg": np.degrees(ang),
                }
            )
        )
    data = pd.concat(rows, ignore_index=True)
    with style():
        fig, axes = plt.subplots(1, 2, figsize=(8.0, 3.4), sharey=True)
        for ax, sampling in zip(axes, ("constant-angle", "uniform"), strict=True):
            for n, g in data[data.sampling == sampling].groupby("n"):
                ax.plot(g.travel_mid_mm, g.angle_deg, ".-", label=f"n = {n}")
            ax.set_title(f"{sampling} data points")
            ax.set_xlabel("wheel travel (mm)")
        axes[0].set_ylabel("angle between successive points (deg)")
        axes[0].set_ylim(bottom=0)
        axes[1].legend()
        fig.suptitle(f"Data-point spacing, {geometry}")
        fig.tight_layout()
        return save_figure(fig, stem, data)


def fig3_error(
    errors: dict,
    datapoint_travel: dict,
    stem,
    geometry: str,
    method: dict,
    zoom: float | None = None,
):
    """theta_e vs travel for each n, the paper's method (Fig. 3; Fig. 4 with ``zoom``).

    ``errors`` maps n to the case's error table, ``datapoint_travel`` n to the
    data travels (marked at the bottom). With ``zoom`` (the largest interior
    error) the y axis is limited to 1.5 x that value, like the paper's Fig. 4.
    """
    data = _stack(
        {n: _select(e, **method)[["travel_mm", "theta_e"]] for n, e in errors.items()}, "n"
    )[["n", "travel_mm", "theta_e"]]
    with style():
        fig, ax = plt.subplots()
        for n, g in data.groupby("n"):
            (line,) = ax.plot(g.travel_mm, g.theta_e, label=f"n = {n}")
            ax.plot(
                datapoint_travel[n],
                np.zeros_like(datapoint_travel[n]),
                "|",
                color=line.get_color(),
                markersize=6,
            )
        ax.set_xlabel("wheel travel (mm)")
        ax.set_ylabel(r"relative error $\theta_e$")
        label = f"{method['variant']}, boundary {method['boundary']}, {method['solver']}"
        if zoom is not None:
            ax.set_ylim(-0.05 * zoom, 1.5 * zoom)
            ax.set_title(f"Interpolation error, zoomed: {geometry}\n{label}")
        else:
            ax.set_title(f"Interpolation error: {geometry}\n{label}")
        ax.legend()
        fig.tight_layout()
        return save_figure(fig, stem, data)


def _panels_per_n(errors: dict, where: dict, by: str, values, stem, legend: str, title: str):
    """theta_e vs travel (log), one panel per n, one line per value of column ``by``."""
    ns = sorted(errors)
    data = _stack({n: _select(errors[n], **where)[[by, "travel_mm", "theta_e"]] for n in ns}, "n")
    data = data[data[by].isin(list(values))][["n", by, "travel_mm", "theta_e"]]
    with style():
        fig, axes = plt.subplots(
            1, len(ns), figsize=(3.2 * len(ns), 3.6), sharey=True, squeeze=False
        )
        for ax, n in zip(axes[0], ns, strict=True):
            for v in values:
                g = data[(data.n == n) & (data[by] == v)]
                if len(g):
                    ax.semilogy(g.travel_mm, np.maximum(g.theta_e, _FLOOR), label=v)
            ax.set_title(f"n = {n}")
            ax.set_xlabel("wheel travel (mm)")
        _log_bottom(axes[0, 0])  # y is shared
        axes[0, 0].set_ylabel(r"relative error $\theta_e$")
        axes[0, -1].legend(title=legend)
        fig.suptitle(title)
        fig.tight_layout()
        return save_figure(fig, stem, data)


def boundary_conditions(errors: dict, stem, geometry: str, variant="nonuniform", solver="newton"):
    """theta_e vs travel per boundary condition (log scale), one panel per n."""
    return _panels_per_n(
        errors,
        {"variant": variant, "solver": solver},
        "boundary",
        _BOUNDARIES,
        stem,
        "boundary",
        f"End conditions ({geometry}; {variant}, {solver})",
    )


def knots(errors: dict, stem, geometry: str, boundary="paper", solver="newton"):
    """Non-uniform vs uniform knots: theta_e vs travel (log), one panel per n."""
    return _panels_per_n(
        errors,
        {"boundary": boundary, "solver": solver},
        "variant",
        ("nonuniform", "uniform-travel", "uniform-index"),
        stem,
        "knots",
        f"Knot vectors ({geometry}; boundary {boundary}, {solver})",
    )


def solver_convergence(
    diagnostics: dict, stem, geometry: str, variant="nonuniform", boundary="paper"
):
    """Max residual (rad) vs iteration: fixed-point (eq. 14) vs Newton, per n."""
    data = _stack(
        {
            n: _select(d, variant=variant, boundary=boundary)[
                ["solver", "iteration", "residual_rad"]
            ]
            for n, d in diagnostics.items()
        },
        "n",
    )
    data = data[["n", "solver", "iteration", "residual_rad"]]
    with style():
        fig, ax = plt.subplots()
        styles = {"fixed-point": "o-", "newton": "s--"}
        for (solver, n), g in data.groupby(["solver", "n"]):
            ax.semilogy(
                g.iteration,
                np.maximum(g.residual_rad, _FLOOR),
                styles[solver],
                label=f"{solver}, n = {n}",
                markersize=3,
            )
        _log_bottom(ax)
        ax.set_xlabel("iteration (fixed-point sweep / Newton step)")
        ax.set_ylabel("max residual (rad)")
        ax.set_title(f"Solver convergence ({geometry}; {variant}, boundary {boundary})")
        ax.legend(ncol=2)
        fig.tight_layout()
        return save_figure(fig, stem, data)


def peers(errors, stem, geometry: str, n: int, method: dict, peer_names):
    """theta_e vs travel (log) of the paper's method beside the peer methods."""
    ours = _select(errors, **method)[["travel_mm", "theta_e"]].assign(
        method=f"quatspline ({method['boundary']}, {method['solver']})"
    )
    others = errors[errors.variant.isin(list(peer_names))][["variant", "travel_mm", "theta_e"]]
    data = pd.concat([ours, others.rename(columns={"variant": "method"})], ignore_index=True)
    data = data[["method", "travel_mm", "theta_e"]]
    with style():
        fig, ax = plt.subplots(figsize=(7.0, 4.2))
        for m in data.method.unique():
            g = data[data.method == m]
            ax.semilogy(
                g.travel_mm,
                np.maximum(g.theta_e, _FLOOR),
                label=m,
                linewidth=2.0 if m.startswith("quatspline") else 1.0,
            )
        _log_bottom(ax)
        ax.set_xlabel("wheel travel (mm)")
        ax.set_ylabel(r"relative error $\theta_e$")
        ax.set_title(f"Peer methods, same data points ({geometry}, n = {n})")
        ax.legend(fontsize=7, ncol=2)
        fig.tight_layout()
        return save_figure(fig, stem, data)


def geometries(errors: dict, summary: pd.DataFrame, stem, n: int, method: dict):
    """Compare geometries: theta_e vs travel at ``n``, and interior max theta_e vs n."""
    data = _stack(
        {g: _select(e, **method)[["travel_mm", "theta_e"]] for g, e in errors.items()}, "geometry"
    )[["geometry", "travel_mm", "theta_e"]]
    summ = _select(summary, **method)[["geometry", "n", "interior_max_err", "max_err"]]
    with style():
        fig, (a1, a2) = plt.subplots(1, 2, figsize=(8.4, 3.6))
        for g, d in data.groupby("geometry", sort=False):
            a1.semilogy(d.travel_mm, np.maximum(d.theta_e, _FLOOR), label=g)
        _log_bottom(a1)
        a1.set_xlabel("wheel travel (mm)")
        a1.set_ylabel(r"relative error $\theta_e$")
        a1.set_title(f"n = {n}")
        a1.legend()
        for g, d in summ.groupby("geometry", sort=False):
            (line,) = a2.loglog(d.n, d.interior_max_err, "o-", label=f"{g}, interior")
            a2.loglog(d.n, d.max_err, "x:", color=line.get_color(), label=f"{g}, whole range")
        ns = sorted(summ.n.unique())
        a2.set_xticks(ns, [str(n) for n in ns])
        a2.minorticks_off()
        a2.set_xlabel("number of data points n")
        a2.set_ylabel(r"max $\theta_e$")
        a2.set_title("Max error vs n")
        a2.legend(fontsize=7)
        fig.suptitle(
            f"Geometries ({method['variant']}, boundary {method['boundary']}, {method['solver']})"
        )
        fig.tight_layout()
        return save_figure(fig, stem, pd.concat([data, summ], ignore_index=True))
