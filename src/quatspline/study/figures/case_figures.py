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
    "method_label",
    "fig2_spacing",
    "fig3_error",
    "boundary_conditions",
    "knots",
    "solver_convergence",
    "peers",
    "geometries",
]

_FLOOR = 1e-16  # log axes: exact zeros are drawn at this level, the axes start there


def _log_bottom(ax, note: bool | str = True):
    # A fixed lower limit: autoscaling to round-off-level values (zeros at data
    # points) would move the axis with the last bits of the arithmetic. The floor
    # is drawn and said, so values clipped to it are not read as measured 1e-16.
    ax.set_ylim(bottom=_FLOOR / 2)
    ax.axhline(_FLOOR, color="0.55", linewidth=0.6, linestyle=(0, (1, 2)), zorder=0.5)
    if note:
        ax.text(
            0.5,
            _FLOOR,
            note if isinstance(note, str) else "values < 1e-16 (zeros at data points) drawn here",
            transform=ax.get_yaxis_transform(),
            ha="center",
            va="bottom",
            fontsize=6.5,
            color="0.35",
        )


_BOUNDARIES = ("paper", "natural", "clamped", "not-a-knot")

# Display names of the grid's internal names (figures only; tables keep the names).
BOUNDARY_LABELS = {
    "paper": "paper's ends (eq. 17/19)",
    "natural": "natural ends",
    "clamped": "clamped ends (exact rates)",
    "not-a-knot": "not-a-knot ends",
}
VARIANT_LABELS = {
    "nonuniform": "non-uniform knots (knots = travel)",
    "uniform-travel": "uniform travel spacing",
    "uniform-index": "uniform knots on non-uniform points",
}
SOLVER_LABELS = {"fixed-point": "fixed point (eq. 14)", "newton": "Newton"}
# Overlapping curves stay visible: each later line is thinner and dashed more finely.
_DASHES = [
    "-",
    (0, (6, 2)),
    (0, (2, 1.5)),
    (0, (6, 2, 1.5, 2)),
    (0, (1, 1)),
    (0, (10, 3)),
    (0, (3, 1, 1, 1, 1, 1)),
]
_MARKERS = "osD^v<>p"


def method_label(method: dict) -> str:
    """``non-uniform knots (knots = travel), paper's ends (eq. 17/19), fixed point (eq. 14)``."""
    return ", ".join(
        (
            VARIANT_LABELS.get(method["variant"], method["variant"]),
            BOUNDARY_LABELS.get(method["boundary"], method["boundary"]),
            SOLVER_LABELS.get(method["solver"], method["solver"]),
        )
    )


def _line_style(i: int) -> dict:
    return {"linestyle": _DASHES[i % len(_DASHES)], "linewidth": max(2.2 - 0.3 * i, 0.9)}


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
    ns = sorted(data.n.unique())
    with style():
        # The data points get a strip of their own below the curves, one row per n:
        # ticks of three colours on the zero line would merge into one band.
        fig, (ax, rug) = plt.subplots(
            2,
            1,
            sharex=True,
            figsize=(6.4, 4.4 + 0.12 * len(ns)),
            gridspec_kw={"height_ratios": [6.0, 0.45 * len(ns)], "hspace": 0.06},
        )
        for k, (n, g) in enumerate(data.groupby("n")):
            (line,) = ax.plot(g.travel_mm, g.theta_e, label=f"n = {n}")
            rug.plot(
                datapoint_travel[n],
                np.full(len(datapoint_travel[n]), k),
                "|",
                color=line.get_color(),
                markersize=5,
            )
        rug.set_yticks(range(len(ns)), [f"n = {n}" for n in ns], fontsize=7)
        rug.set_ylim(-0.7, len(ns) - 0.3)
        rug.invert_yaxis()
        rug.grid(False)
        rug.tick_params(axis="y", length=0)
        rug.set_xlabel("wheel travel (mm); ticks below: the data points")
        ax.set_ylabel(r"relative error $\theta_e$")
        label = method_label(method)
        if zoom is not None:
            ax.set_ylim(-0.05 * zoom, 1.5 * zoom)
            ax.set_title(f"Interpolation error, zoomed to the interior: {geometry}\n{label}")
        else:
            ax.set_ylim(bottom=0)
            ax.set_title(f"Interpolation error: {geometry}\n{label}")
        ax.title.set_fontsize(9)
        ax.legend()
        fig.subplots_adjust(left=0.13, right=0.97, top=0.88, bottom=0.11)
        return save_figure(fig, stem, data)


def _panels_per_n(
    errors: dict, where: dict, by: str, values, stem, legend: str, title: str, labels=None
):
    """theta_e vs travel (log), one panel per n, one line per value of column ``by``."""
    labels = labels or {}
    ns = sorted(errors)
    data = _stack({n: _select(errors[n], **where)[[by, "travel_mm", "theta_e"]] for n in ns}, "n")
    data = data[data[by].isin(list(values))][["n", by, "travel_mm", "theta_e"]]
    with style():
        fig, axes = plt.subplots(
            1, len(ns), figsize=(max(3.2 * len(ns), 5.5), 3.9), sharey=True, squeeze=False
        )
        for ax, n in zip(axes[0], ns, strict=True):
            for i, v in enumerate(values):
                g = data[(data.n == n) & (data[by] == v)]
                if len(g):
                    ax.semilogy(
                        g.travel_mm,
                        np.maximum(g.theta_e, _FLOOR),
                        label=labels.get(v, v),
                        **_line_style(i),
                    )
            ax.set_title(f"n = {n}")
            ax.set_xlabel("wheel travel (mm)")
            # y is shared: the floor's note once, where the legend is not (unless one panel)
            _log_bottom(ax, note=n == ns[0])
        axes[0, 0].set_ylabel(r"relative error $\theta_e$")
        axes[0, -1].legend(title=legend, fontsize=7)
        fig.suptitle(title, fontsize=9)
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
        "end condition",
        f"End conditions: {geometry}\n{VARIANT_LABELS.get(variant, variant)}, "
        f"{SOLVER_LABELS.get(solver, solver)}",
        BOUNDARY_LABELS,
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
        f"Knot vectors: {geometry}\n{BOUNDARY_LABELS.get(boundary, boundary)}, "
        f"{SOLVER_LABELS.get(solver, solver)}",
        VARIANT_LABELS,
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
                label=f"{SOLVER_LABELS.get(solver, solver)}, n = {n}",
                markersize=3,
            )
        _log_bottom(ax, "residuals < 1e-16 (exact zeros) drawn here")
        ax.set_xlabel("iteration (fixed-point sweep / Newton step)")
        ax.set_ylabel("max residual (rad)")
        ax.set_title(
            f"Solver convergence: {geometry}\n{VARIANT_LABELS.get(variant, variant)}, "
            f"{BOUNDARY_LABELS.get(boundary, boundary)}",
            fontsize=9,
        )
        ax.legend(ncol=2)
        fig.tight_layout()
        return save_figure(fig, stem, data)


def peers(errors, stem, geometry: str, n: int, method: dict, peer_names):
    """theta_e vs travel (log) of the paper's method beside the peer methods."""
    ours = _select(errors, **method)[["travel_mm", "theta_e"]].assign(
        method=f"quatspline (the paper's method: {BOUNDARY_LABELS.get(method['boundary'])}, "
        f"{SOLVER_LABELS.get(method['solver'])})"
    )
    others = errors[errors.variant.isin(list(peer_names))][["variant", "travel_mm", "theta_e"]]
    data = pd.concat([ours, others.rename(columns={"variant": "method"})], ignore_index=True)
    data = data[["method", "travel_mm", "theta_e"]]
    with style():
        fig, ax = plt.subplots(figsize=(7.0, 5.4))
        # The paper's method thickest, in black, at the bottom; each peer above the one
        # before, thinner, with its own dash pattern and markers at offset samples, so
        # curves that coincide (quat-cubic and rotvec-cubic-not-a-knot) both stay visible.
        for i, m in enumerate(data.method.unique()):
            g = data[data.method == m]
            ax.semilogy(
                g.travel_mm,
                np.maximum(g.theta_e, _FLOOR),
                label=m,
                color="black" if i == 0 else None,
                zorder=2 + i,
                marker=None if i == 0 else _MARKERS[i % len(_MARKERS)],
                markevery=(5 * i, 36),
                markersize=3.5,
                markerfacecolor="none",
                **_line_style(i),
            )
        _log_bottom(ax)
        ax.set_xlabel("wheel travel (mm)")
        ax.set_ylabel(r"relative error $\theta_e$")
        ax.set_title(f"Peer methods on the same data points: {geometry}, n = {n}", fontsize=9)
        ax.legend(fontsize=7, ncol=2, loc="upper center", bbox_to_anchor=(0.5, -0.14))
        fig.tight_layout()
        return save_figure(fig, stem, data)


def geometries(
    errors: dict, summary: pd.DataFrame, stem, n: int, method: dict, labels=None, first=None
):
    """Compare geometries: theta_e vs travel at ``n``, and interior max theta_e vs n.

    ``labels`` maps geometry -> display name; ``first`` (the paper geometry) is
    drawn thickest and on top, the others thinner and dashed.
    """
    labels = labels or {}
    order = sorted(errors, key=lambda g: g != first)  # first, then the file's order
    data = _stack(
        {g: _select(e, **method)[["travel_mm", "theta_e"]] for g, e in errors.items()}, "geometry"
    )[["geometry", "travel_mm", "theta_e"]]
    summ = _select(summary, **method)[["geometry", "n", "interior_max_err", "max_err"]]
    with style():
        fig, (a1, a2) = plt.subplots(1, 2, figsize=(9.0, 4.0))
        markers = "osd^v<>"
        for i, g in enumerate(order):
            d = data[data.geometry == g]
            st = _line_style(i)
            z = 3 + len(order) - i  # the first on top
            a1.semilogy(
                d.travel_mm, np.maximum(d.theta_e, _FLOOR), label=labels.get(g, g), zorder=z, **st
            )
            s = summ[summ.geometry == g]
            (line,) = a2.loglog(
                s.n,
                s.interior_max_err,
                marker=markers[i % len(markers)],
                label=f"{labels.get(g, g)}, interior",
                zorder=z,
                markerfacecolor="none",
                **st,
            )
            a2.loglog(
                s.n,
                s.max_err,
                marker="x",
                color=line.get_color(),
                label=f"{labels.get(g, g)}, whole range",
                zorder=z,
                **st,
            )
        _log_bottom(a1)
        a1.set_xlabel("wheel travel (mm)")
        a1.set_ylabel(r"relative error $\theta_e$")
        a1.set_title(f"n = {n}")
        a1.legend(fontsize=7)
        ns = sorted(summ.n.unique())
        a2.set_xticks(ns, [str(n) for n in ns])
        a2.minorticks_off()
        a2.set_xlabel("number of data points n")
        a2.set_ylabel(r"max $\theta_e$")
        a2.set_title("Max error vs n")
        a2.legend(fontsize=7)
        fig.suptitle(f"Geometries, the paper's method:\n{method_label(method)}", fontsize=10)
        fig.tight_layout()
        return save_figure(fig, stem, pd.concat([data, summ], ignore_index=True))
