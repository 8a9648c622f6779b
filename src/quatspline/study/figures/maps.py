"""Figures of the 2-D maps study: steered corners, wheel travel x steering rack.

Inputs are the CSV files of the maps study (:mod:`quatspline.study.studies.maps`):
a grid's ``errors.csv``, ``nodes.csv`` and ``toe.csv``, and the study's
``summary.csv``. Each function draws inside :func:`~quatspline.study.plotting.style`
and saves PNG, PDF and the plotted data (CSV) with
:func:`~quatspline.study.plotting.save_figure`, returning the written paths; equal
inputs give byte-identical files. Timings (``us_per_query``) are never plotted nor
written to the data. Travel and rack in mm, angle errors in rad, toe in degrees.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from quatspline.study.plotting import save_figure, style
from quatspline.study.studies.maps import SURFACE

__all__ = [
    "DEFAULT_TOE_METHODS",
    "figure_bump_steer",
    "figure_map_convergence",
    "figure_map_design",
    "figure_map_error",
    "short_label",
]

DEFAULT_TOE_METHODS = (f"{SURFACE} not-a-knot/not-a-knot", "bilinear-slerp", "bicubic-quat")
ERROR_FLOOR_RAD = 1e-16  # errors below (exact zeros at the nodes) are drawn at this floor
NODE_ERROR_RAD = 1e-13  # errors below: a sample on a grid node (rounding level), not in the scale
TOE_ERROR_FLOOR_DEG = 1e-12
_COORDS = ("travel_mm", "rack_mm")
_ORDER_TITLE = "method: order p = -d log(max err) / d log(sqrt(nodes))"
_CONVERGENCE_COLUMNS = ("geometry", "grid", "method", "boundary", "max_err_rad")


def short_label(label: str) -> str:
    """A method's display name: ``"quaternion-surface X/Y"`` becomes ``"surface X/Y"``."""
    prefix = f"{SURFACE} "
    return "surface " + label[len(prefix) :] if label.startswith(prefix) else label


def _read(table, name: str, required) -> pd.DataFrame:
    """``table`` as a DataFrame (a path is read as CSV); ``ValueError`` for missing columns."""
    df = table.copy() if isinstance(table, pd.DataFrame) else pd.read_csv(table)
    missing = [c for c in required if c not in df.columns]
    if missing:
        raise ValueError(f"{name}: missing column(s) {missing}; has {list(df.columns)}")
    return df


def _grid(df: pd.DataFrame, name: str):
    """The sorted travel and rack lines of a complete tensor grid, and ``df`` sorted on them."""
    t, r = np.unique(df.travel_mm.to_numpy()), np.unique(df.rack_mm.to_numpy())
    if len(df) != t.size * r.size or df.duplicated(list(_COORDS)).any():
        raise ValueError(
            f"{name}: rows do not form a complete travel x rack grid "
            f"({len(df)} rows for {t.size} x {r.size} lines)"
        )
    return t, r, df.sort_values(list(_COORDS), kind="stable").reset_index(drop=True)


def figure_map_error(errors_csv, nodes_csv, stem, title: str):
    """Heat maps of the angle error over the (travel, rack) rectangle, one per method.

    Parameters
    ----------
    errors_csv : path or DataFrame
        ``errors.csv`` of one grid: ``travel_mm, rack_mm`` of every truth sample
        (a complete tensor grid) and one angle-error column (rad) per method.
    nodes_csv : path or DataFrame
        ``nodes.csv`` of that grid (``travel_mm, rack_mm``, ...), marked as dots.
    stem : path
        Output path without suffix.
    title : str
        The figure's title.

    Returns
    -------
    list of Path
        PNG, PDF and CSV written.

    Notes
    -----
    Each panel shows ``log10`` of the error (an image of the uniform truth grid,
    ``pcolormesh`` for another,
    errors below :data:`ERROR_FLOOR_RAD` drawn at it), all with one colour
    scale: from the floor of the 1st percentile of the errors above
    :data:`NODE_ERROR_RAD` (samples on grid nodes are exact to rounding) to the
    ceiling of their max (lower values saturate). The data CSV is the errors table, sorted
    travel-major, in rad.
    """
    errors = _read(errors_csv, "errors", _COORDS)
    nodes = _read(nodes_csv, "nodes", _COORDS)
    methods = [c for c in errors.columns if c not in _COORDS]
    if not methods:
        raise ValueError("errors: no method column besides travel_mm, rack_mm")
    t, r, errors = _grid(errors, "errors")
    logs = {m: np.log10(np.maximum(errors[m].to_numpy(float), ERROR_FLOOR_RAD)) for m in methods}
    stacked = np.concatenate(list(logs.values()))
    if not np.isfinite(stacked).all():
        raise ValueError("errors: non-finite angle errors")
    vmax = float(np.ceil(stacked.max()))
    # Samples on grid nodes are exact (rounding level): left out of the scale, they saturate.
    above = stacked[stacked > np.log10(NODE_ERROR_RAD)]
    low = float(np.quantile(above, 0.01)) if above.size else vmax - 1.0
    vmin = min(float(np.floor(low)), vmax - 1.0)
    ncol = min(4, len(methods))
    nrow = -(-len(methods) // ncol)
    with style():
        height = 2.3 * nrow + 1.0
        fig, axes = plt.subplots(nrow, ncol, figsize=(10.0, height), sharex=True, sharey=True,
                                 squeeze=False)  # fmt: skip
        # A fixed layout (constrained layout's tight boxes cost seconds here).
        bottom, top = 0.55 / height, 1.0 - 0.45 / height
        fig.subplots_adjust(left=0.07, right=0.89, bottom=bottom, top=top, wspace=0.08,
                            hspace=0.45 / 2.3)  # fmt: skip
        flat = axes.ravel()
        for ax, m in zip(flat, methods, strict=False):
            mesh = _heat_map(ax, t, r, logs[m].reshape(t.size, r.size).T, vmin, vmax)
            ax.plot(
                nodes.travel_mm,
                nodes.rack_mm,
                ls="none",
                marker=".",
                ms=1.5,
                color="white",
                markeredgewidth=0,
                alpha=0.8,
            )
            ax.set_title(short_label(m), fontsize="medium")
            ax.grid(False)
        for ax in flat[len(methods) :]:
            ax.set_visible(False)
        for k, ax in enumerate(flat[: len(methods)]):
            if k + ncol >= len(methods):  # no panel below: label the travel axis here
                ax.xaxis.set_tick_params(labelbottom=True)
                ax.set_xlabel("travel (mm)")
        for ax in axes[:, 0]:
            ax.set_ylabel("rack (mm)")
        cax = fig.add_axes((0.91, bottom, 0.015, top - bottom))
        cbar = fig.colorbar(mesh, cax=cax, extend="min")
        cbar.set_label("log10 angle error (rad)")
        fig.suptitle(f"{title} (dots: grid nodes)")
        return save_figure(fig, stem, errors)


def _heat_map(ax, t, r, values, vmin, vmax):
    """``values`` (nr, nt) on the grid ``t x r``, each sample a cell around its point.

    A uniform grid (the study's truth) is drawn as an image, much cheaper to
    lay out and render than a mesh of quads; another grid as ``pcolormesh``.
    """
    kw = {"cmap": "viridis", "vmin": vmin, "vmax": vmax}
    uniform = all(x.size > 1 and np.allclose(np.diff(x), (x[-1] - x[0]) / (x.size - 1),
                                             rtol=1e-9, atol=0.0) for x in (t, r))  # fmt: skip
    if not uniform:
        return ax.pcolormesh(t, r, values, shading="nearest", rasterized=True, **kw)
    ht, hr = 0.5 * (t[1] - t[0]), 0.5 * (r[1] - r[0])
    return ax.imshow(values, origin="lower", aspect="auto", interpolation="nearest",
                     extent=(t[0] - ht, t[-1] + ht, r[0] - hr, r[-1] + hr), **kw)  # fmt: skip


def _order(nodes, max_err):
    """Least-squares slope of ``-log(max_err)`` against ``log(sqrt(nodes))`` (NaN for < 2)."""
    x, y = np.log(np.sqrt(np.asarray(nodes, float))), np.log(np.asarray(max_err, float))
    if np.unique(x).size < 2 or not np.isfinite(y).all():
        return np.nan
    return float(-np.polyfit(x, y, 1)[0])


def _grid_nodes(label: str) -> int:
    try:
        nt, nr = (int(v) for v in str(label).lower().split("x"))
    except ValueError:
        raise ValueError(f"summary: grid label {label!r} is not like '33x17'") from None
    return nt * nr


def figure_map_convergence(summary_csv, stem):
    """Max angle error against the number of grid nodes, one line per method, per geometry.

    Parameters
    ----------
    summary_csv : path or DataFrame
        The maps study's ``summary.csv`` (``geometry, grid, method, boundary,
        max_err_rad``; other columns, e.g. the timing ``us_per_query``, ignored).
    stem : path
        Output path without suffix.

    Returns
    -------
    list of Path
        PNG, PDF and CSV written.

    Notes
    -----
    The nodes of a grid ``"NTxNR"`` are ``NT * NR``. The fitted order ``p`` of a
    method is the least-squares slope of ``-log(max_err)`` against
    ``log(sqrt(nodes))``: the error falls like ``h^p`` when both axes' spacing
    ``h`` is refined together (``sqrt(nodes)`` is the points per axis, up to
    the aspect), so ``p`` is per refinement of one axis. NaN with fewer than two
    grids. The data CSV: ``geometry, grid, nodes, method, boundary, max_err_rad,
    order``.
    """
    summary = _read(summary_csv, "summary", _CONVERGENCE_COLUMNS)
    data = summary[list(_CONVERGENCE_COLUMNS)].copy()
    data.insert(2, "nodes", [_grid_nodes(g) for g in data.grid])
    data["label"] = [
        short_label(m if b == "-" else f"{m} {b}")
        for m, b in zip(data.method, data.boundary, strict=True)
    ]
    data = data.sort_values(["geometry", "label", "nodes"], kind="stable")
    data["order"] = np.nan
    for _, idx in data.groupby(["geometry", "label"], sort=False).groups.items():
        d = data.loc[idx]
        data.loc[idx, "order"] = _order(d.nodes, d.max_err_rad)
    geometries = list(dict.fromkeys(summary.geometry))
    labels = list(dict.fromkeys(data.sort_index().label))  # the summary's order
    markers = "osD^v<>ph*"
    with style():
        colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
        fig, axes = plt.subplots(
            1,
            len(geometries),
            figsize=(10.0, 5.6),
            sharey=True,
            squeeze=False,
            layout="constrained",
        )
        handles = {}
        for ax, geometry in zip(axes[0], geometries, strict=True):
            g = data[data.geometry == geometry]
            for k, lb in enumerate(labels):
                d = g[g.label == lb]
                if d.empty:
                    continue
                surface = lb.startswith("surface")
                (line,) = ax.plot(
                    d.nodes,
                    d.max_err_rad,
                    color=colors[k % len(colors)],
                    marker=markers[k % len(markers)],
                    ms=5 if surface else 4,
                    lw=2.4 if surface else 1.2,
                    ls="--" if surface else "-",
                    zorder=2 if surface else 3,
                )
                handles.setdefault(lb, line)
            ax.set_xscale("log")
            ax.set_yscale("log")
            ticks = g.drop_duplicates("nodes").sort_values("nodes")
            ax.set_xticks(
                ticks.nodes.to_numpy(),
                [f"{a}\n({n})" for a, n in zip(ticks.grid, ticks.nodes, strict=True)],
            )
            ax.xaxis.set_minor_formatter(plt.NullFormatter())
            ax.set_title(geometry)
            ax.set_xlabel("grid nt x nr (nodes)")
        # One legend for all panels: each method's fitted order over the geometries.
        texts = []
        for lb in handles:
            p = data[data.label == lb].order.to_numpy()
            p = p[np.isfinite(p)]
            if not p.size:
                texts.append(f"{lb}: p = n/a")
            elif np.isclose(p.min(), p.max(), atol=0.005):
                texts.append(f"{lb}: p = {p.min():.2f}")
            else:
                texts.append(f"{lb}: p = {p.min():.2f} to {p.max():.2f}")
        title = _ORDER_TITLE + " (range over the geometries)"
        fig.legend(list(handles.values()), texts, loc="outside lower center", ncol=3,
                   fontsize="small", title=title)  # fmt: skip
        axes[0][0].set_ylabel("max angle error (rad)")
        fig.suptitle(
            "Maps: max angle error vs grid nodes; order p = -slope of log(max error) "
            "vs log(sqrt(nodes)), i.e. per axis"
        )
        out = data.drop(columns="label").reset_index(drop=True)
        return save_figure(fig, stem, out)


def figure_bump_steer(toe_csv, stem, title: str, methods=None):
    """Bump steer: toe against travel on the rack lines, and each method's toe error.

    Parameters
    ----------
    toe_csv : path or DataFrame
        ``toe.csv`` of one grid: ``travel_mm, rack_mm, exact`` and one toe column
        (deg) per method, along the travel on a few rack lines.
    stem : path
        Output path without suffix.
    title : str
        The figure's title.
    methods : sequence of str, optional
        Method columns to show the error of; default those of
        :data:`DEFAULT_TOE_METHODS` present (the surface not-a-knot,
        bilinear-slerp, bicubic-quat).

    Returns
    -------
    list of Path
        PNG, PDF and CSV written.

    Notes
    -----
    Left: the exact toe (deg) against travel, one colour per rack line. Right,
    one panel per method: ``|method - exact|`` (deg, log scale, values below
    :data:`TOE_ERROR_FLOOR_DEG` drawn at it) in the same colours. The data CSV,
    long form: ``rack_mm, travel_mm, exact_toe_deg, method, toe_deg, toe_err_deg``
    (signed error).
    """
    toe = _read(toe_csv, "toe", (*_COORDS, "exact"))
    if methods is None:
        methods = [m for m in DEFAULT_TOE_METHODS if m in toe.columns]
        if not methods:
            raise ValueError(
                f"toe: none of the default methods {list(DEFAULT_TOE_METHODS)} present; "
                "pass methods="
            )
    methods = list(methods)
    toe = _read(toe, "toe", methods)
    if not methods:
        raise ValueError("toe: methods is empty")
    toe = toe.sort_values(["rack_mm", "travel_mm"], kind="stable").reset_index(drop=True)
    racks = np.unique(toe.rack_mm.to_numpy())
    data = pd.concat(
        [
            pd.DataFrame(
                {
                    "rack_mm": toe.rack_mm,
                    "travel_mm": toe.travel_mm,
                    "exact_toe_deg": toe.exact,
                    "method": m,
                    "toe_deg": toe[m],
                    "toe_err_deg": toe[m] - toe.exact,
                }
            )
            for m in methods
        ],
        ignore_index=True,
    )
    colors = plt.get_cmap("viridis")(np.linspace(0.0, 0.85, racks.size))
    err = np.abs(data.toe_err_deg.to_numpy(float))
    top = max(float(err.max()), TOE_ERROR_FLOOR_DEG * 10)
    typical = min(float(np.median(np.abs(d.toe_err_deg))) for _, d in data.groupby("method"))
    bottom = min(max(TOE_ERROR_FLOOR_DEG, typical / 100.0), top / 10.0)
    with style():
        # A fixed grid (no constrained layout: its tight boxes of log axes cost seconds).
        fig = plt.figure(figsize=(10.0, 4.8))
        ratios = [1.9, 0.35] + [1.0] * len(methods)
        grid = fig.add_gridspec(1, len(methods) + 2, width_ratios=ratios, left=0.07, right=0.99,
                                bottom=0.27, top=0.82, wspace=0.08)  # fmt: skip
        ax = fig.add_subplot(grid[0, 0])
        for c, rack in zip(colors, racks, strict=True):
            d = toe[toe.rack_mm == rack]
            ax.plot(d.travel_mm, d.exact, color=c, lw=1.6, label=f"rack {rack:g} mm")
        ax.set_xlabel("travel (mm)")
        ax.set_ylabel("toe (deg)")
        ax.set_title("exact toe on the rack lines")
        ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.16), ncol=3, fontsize="small")
        eaxes = [fig.add_subplot(grid[0, 2])]
        eaxes += [fig.add_subplot(grid[0, 3 + k], sharey=eaxes[0]) for k in range(len(methods) - 1)]
        for eax, m in zip(eaxes, methods, strict=True):
            dm = data[data.method == m]
            for c, rack in zip(colors, racks, strict=True):
                d = dm[dm.rack_mm == rack]
                eax.plot(
                    d.travel_mm,
                    np.maximum(np.abs(d.toe_err_deg), TOE_ERROR_FLOOR_DEG),
                    color=c,
                    lw=0.9,
                )
            eax.set_yscale("log")
            eax.set_title(short_label(m), fontsize="medium")
            eax.set_xlabel("travel (mm)")
            if eax is not eaxes[0]:
                eax.tick_params(labelleft=False)
        eaxes[0].set_ylim(bottom, top * 3.0)
        eaxes[0].set_ylabel("|toe error| (deg)")
        box0, box1 = eaxes[0].get_position(), eaxes[-1].get_position()
        fig.text(0.5 * (box0.x0 + box1.x1), 0.9,
                 "toe error of the interpolants, |method - exact| (colours: rack lines)",
                 ha="center", va="bottom", fontsize="medium")  # fmt: skip
        fig.suptitle(title)
        return save_figure(fig, stem, data)


def figure_map_design(design_csv, stem):
    """Grid nodes needed per tolerance: the designed map against uniform points with paper ends.

    Parameters
    ----------
    design_csv : path or DataFrame
        Rows of :func:`quatspline.study.studies.map_design.map_design_study`
        (``geometry, tol_rad, method, nodes``, ...), any geometries.
    stem : path
        Output path without suffix.

    Returns
    -------
    list of Path
        PNG, PDF and CSV written.

    Notes
    -----
    One panel: nodes ``nt * nr`` against the tolerance (rad), log-log, a colour
    per geometry, solid for ``design_map`` (its placements and not-a-knot
    ends), dashed for the uniform grid with the paper's ends. The data CSV:
    ``geometry, tol_rad, method, nt, nr, nodes, max_err_rad``.
    """
    cols = ("geometry", "tol_rad", "method", "nt", "nr", "nodes", "max_err_rad")
    data = _read(design_csv, "design", cols)[list(cols)]
    data = data.sort_values(["geometry", "method", "tol_rad"], kind="stable").reset_index(drop=True)
    with style():
        colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
        fig, ax = plt.subplots(figsize=(7.5, 4.8), layout="constrained")
        for k, geometry in enumerate(dict.fromkeys(data.geometry)):
            for method, ls in (("design_map", "-"), ("uniform, paper ends", "--")):
                d = data[(data.geometry == geometry) & (data.method == method)]
                if d.empty:
                    continue
                ax.plot(d.tol_rad, d.nodes, ls=ls, marker="o", color=colors[k % len(colors)],
                        label=f"{geometry}: {method}")  # fmt: skip
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.invert_xaxis()
        ax.set_xlabel("tolerance (rad, max angle error, certified)")
        ax.set_ylabel("grid nodes nt x nr")
        ax.set_title("Map design: nodes needed (solid: design_map, dashed: uniform, paper ends)")
        ax.legend(fontsize="small", loc="upper left")
        return save_figure(fig, stem, data)
