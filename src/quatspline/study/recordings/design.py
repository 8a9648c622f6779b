"""Rerun recording of a look-up-table design: the chosen points and their errors.

Reads the two frames of the design rule (``results/design/{geometry}_tables.csv``
and ``..._errors.csv``):

* ``tables``: columns ``geometry, strategy, boundary, tol_rad, n, travel_mm``,
  one row per chosen table point;
* ``errors``: columns ``geometry, strategy, boundary, tol_rad, travel_mm,
  err_rad``, the angle (rad) between exact and interpolated orientation along
  the travel of each chosen table.

One design = one ``(strategy, boundary, tol_rad)``. On the integer timeline
``travel_um`` (travel in micrometres) the recording holds

* ``error/{design}``: log10 of ``err_rad`` as a line per design, and
  ``error/tolerance {tol}``: each tolerance as a flat line;
* ``points/{design}``: the chosen points as markers on a lane per design
  (lane ``k`` = the ``k``-th design in the text panel's table), so the
  spacing of each strategy's points along the travel is seen at once;
* ``description``: a markdown panel: what is shown, one row per design
  (strategy, boundary, tolerance, n, largest error);

with a default blueprint showing both plots over the whole travel (absolute
visible range) beside the text, the time cursor held at travel 0 (see
:mod:`quatspline.study.recordings.time_panel`).
"""

from __future__ import annotations

import os
import uuid
from pathlib import Path

import numpy as np
import pandas as pd

from quatspline.study.recordings.time_panel import start_um, time_panel

__all__ = ["TIMELINE", "write_design_recording"]

TIMELINE = "travel_um"
_TABLE_COLUMNS = ("geometry", "strategy", "boundary", "tol_rad", "n", "travel_mm")
_ERROR_COLUMNS = ("geometry", "strategy", "boundary", "tol_rad", "travel_mm", "err_rad")
_KEY = ["strategy", "boundary", "tol_rad"]
_LOG_FLOOR = -16.0
_PALETTE = [
    [31, 119, 180],
    [214, 39, 40],
    [44, 160, 44],
    [255, 127, 14],
    [148, 103, 189],
    [140, 86, 75],
    [227, 119, 194],
    [23, 190, 207],
]


def _check(tables: pd.DataFrame, errors: pd.DataFrame):
    for name, frame, cols in (
        ("tables", tables, _TABLE_COLUMNS),
        ("errors", errors, _ERROR_COLUMNS),
    ):
        missing = [c for c in cols if c not in frame.columns]
        if missing:
            raise ValueError(f"{name} lacks columns {missing}")
        if frame.empty:
            raise ValueError(f"{name} is empty")
    curves = _groups(errors)
    lacking = [k for k in _groups(tables) if k not in curves]
    if lacking:
        raise ValueError(f"errors has no curve for designs {lacking}")
    for key, g in _groups(tables).items():
        if g.n.nunique() != 1 or int(g.n.iloc[0]) != len(g):
            raise ValueError(f"design {key}: column n does not match its {len(g)} table points")
    if np.any(errors.err_rad.to_numpy() < 0) or not np.all(np.isfinite(errors.err_rad)):
        raise ValueError("errors.err_rad must be finite and >= 0")


def _tol(tol):
    return "no tol" if tol is None else f"tol {tol:.0e} rad"


def _name(strategy, boundary, tol):
    return f"{strategy} ({boundary}, {_tol(tol)})"


def _path(strategy, boundary, tol):
    tol = "no_tol" if tol is None else f"tol_{tol:.0e}"
    return f"{strategy}_{boundary}_{tol}".replace(" ", "_").replace("+", "")


def _groups(frame):
    """Design key (strategy, boundary, tol_rad or None) -> rows sorted by travel."""
    out = {}
    for (strategy, boundary, tol), g in frame.groupby(_KEY, sort=False, dropna=False):
        key = (strategy, boundary, None if pd.isna(tol) else float(tol))
        out[key] = g.sort_values("travel_mm", kind="stable")
    return out


def _blueprint(lo_um, hi_um, n_designs, y_max):
    import rerun.blueprint as rrb

    full = rrb.TimeRange(
        start=rrb.TimeRangeBoundary.absolute(seq=int(lo_um)),
        end=rrb.TimeRangeBoundary.absolute(seq=int(hi_um)),
    )

    def plot(name, origin, y_range):
        # Head room above the data for the legend.
        return rrb.TimeSeriesView(
            name=name,
            origin=origin,
            time_ranges=rrb.VisibleTimeRange(TIMELINE, range=full),
            axis_x=rrb.TimeAxis(view_range=full),
            axis_y=rrb.ScalarAxis(range=y_range),
            plot_legend=rrb.PlotLegend(corner="LeftTop"),
        )

    return rrb.Blueprint(
        rrb.Horizontal(
            rrb.Vertical(
                plot(
                    "log10 error (rad) along the travel (um), per design",
                    "/error",
                    (_LOG_FLOOR - 0.5, y_max + 0.6 * (y_max - _LOG_FLOOR)),
                ),
                plot(
                    "chosen table points along the travel (um), one lane per design",
                    "/points",
                    (0.5, 2.2 * n_designs + 0.5),
                ),
                row_shares=[3, 2],
            ),
            rrb.TextDocumentView(name="about this design", origin="/description"),
            column_shares=[3, 1],
        ),
        time_panel(TIMELINE, lo_um, hi_um),
        collapse_panels=True,
    )


def _description(title, geometries, rows, lo, hi):
    table = "\n".join(
        f"| {k} | {r['strategy']} | {r['boundary']} | {_tol(r['tol_rad'])} | {r['n']} "
        f"| {r['max_err']:.2e} |"
        for k, r in enumerate(rows, start=1)
    )
    return f"""# {title}

**Geometry** {", ".join(f"`{g}`" for g in geometries)}, travel {lo:g} to {hi:g} mm.
Timeline `{TIMELINE}`: travel in micrometres; the cursor opens held at travel
{start_um(round(lo * 1000), round(hi * 1000)) / 1000:g} mm (pause with Space to move it).

Each **design** is a look-up table chosen by a **strategy** for an end
condition (**boundary**) and an error **tolerance** (rad). The upper plot is
log10 of the interpolation error along the travel, the angle 2 atan2(|v|, |w|)
of the relative quaternion between the exact and the interpolated upright
orientation (rad), with each tolerance as a flat line; the lower plot marks
the table's points, design k on lane k.

| lane | strategy | boundary | tolerance | n | max error (rad) |
|---|---|---|---|---|---|
{table}
"""


def _send_series(rec, entity: str, travel_mm: np.ndarray, values: np.ndarray) -> None:
    """Scalars ``values`` at ``travel_mm`` on :data:`TIMELINE` (µm), as one column."""
    import rerun as rr

    um = np.round(travel_mm * 1000.0).astype(np.int64)
    rec.send_columns(
        entity,
        indexes=[rr.TimeColumn(TIMELINE, sequence=um)],
        columns=rr.Scalars.columns(scalars=values),
    )


def write_design_recording(path, tables: pd.DataFrame, errors: pd.DataFrame, title: str):
    """Write the recording of one geometry's table designs.

    Parameters
    ----------
    path : path-like
        Output ``.rrd``.
    tables : DataFrame
        ``geometry, strategy, boundary, tol_rad, n, travel_mm``: one row per
        chosen table point (mm).
    errors : DataFrame
        ``geometry, strategy, boundary, tol_rad, travel_mm, err_rad``: the error
        (rad) along the travel (mm) of each design.
    title : str
        Recording name.

    Raises
    ------
    ValueError
        For missing columns, empty frames, a design without an error curve, a
        column ``n`` that does not count the design's points, or negative or
        non-finite errors.
    RuntimeError
        If ``RERUN=off`` is set (rerun would write an empty recording).
    """
    import rerun as rr

    if os.environ.get("RERUN", "").lower() == "off":
        raise RuntimeError("RERUN=off is set: rerun would silently write an empty recording")
    _check(tables, errors)
    designs, curves = _groups(tables), _groups(errors)
    travel = np.concatenate([tables.travel_mm.to_numpy(), errors.travel_mm.to_numpy()])
    lo, hi = float(travel.min()), float(travel.max())

    rec = rr.RecordingStream(
        "quatspline-design", recording_id=uuid.uuid5(uuid.NAMESPACE_URL, title)
    )
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    tops = [errors.err_rad.max(), tables.tol_rad.max(skipna=True)]
    top = max((float(v) for v in tops if pd.notna(v) and v > 0), default=10.0 ** (_LOG_FLOOR + 1))
    y_max = float(np.log10(top))
    bp = _blueprint(round(lo * 1000), round(hi * 1000), len(designs), y_max)
    rec.save(path, default_blueprint=bp)
    rec.send_recording_name(title)

    rows = []
    for k, ((strategy, boundary, tol), pts) in enumerate(designs.items()):
        e = curves[(strategy, boundary, tol)]
        rows.append(
            {
                "strategy": strategy,
                "boundary": boundary,
                "tol_rad": tol,
                "n": len(pts),
                "max_err": float(e.err_rad.max()),
            }
        )
        color = _PALETTE[k % len(_PALETTE)]
        name, ent = _name(strategy, boundary, tol), _path(strategy, boundary, tol)
        rec.log(f"error/{ent}", rr.SeriesLines(names=name, colors=color), static=True)
        rec.log(
            f"points/{ent}",
            rr.SeriesPoints(
                names=f"{k + 1}: {name}, n = {len(pts)}", colors=color, markers="circle"
            ),
            static=True,
        )
        # One column per series (a log call per sample cost seconds per geometry).
        err = np.log10(np.maximum(e.err_rad.to_numpy(float), 10.0**_LOG_FLOOR))
        _send_series(rec, f"error/{ent}", e.travel_mm.to_numpy(float), err)
        x = pts.travel_mm.to_numpy(float)
        _send_series(rec, f"points/{ent}", x, np.full(x.size, float(k + 1)))
    for tol in sorted({t for _, _, t in designs if t is not None and t > 0}):
        ent = f"error/tolerance_{tol:.0e}".replace("+", "")
        rec.log(
            ent,
            rr.SeriesLines(names=f"tolerance {tol:.0e} rad", colors=[0, 0, 0], widths=1.0),
            static=True,
        )
        for x in (lo, hi):
            rec.set_time(TIMELINE, sequence=int(round(x * 1000.0)))
            rec.log(ent, rr.Scalars(np.log10(tol)))
    geometries = list(dict.fromkeys(tables.geometry))
    rec.log(
        "description",
        rr.TextDocument(
            _description(title, geometries, rows, lo, hi), media_type=rr.MediaType.MARKDOWN
        ),
        static=True,
    )
    rec.flush()
    rec.disconnect()
