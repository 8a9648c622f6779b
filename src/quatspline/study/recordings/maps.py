"""Rerun recording of a steered corner moving through its travel x rack map.

One ``.rrd`` per geometry (``results/rerun/maps/{geometry}.rrd``): the corner
follows a path that covers the rectangle, travel sweeps at several rack
positions joined by rack moves at the travel ends (a boustrophedon, so the
linkage never jumps). Three integer timelines: ``path`` (the sample index, the
default), ``travel_um`` and ``rack_um`` (travel and rack in micrometres). It
holds

* ``world/linkage``: the linkage as labelled 3D polylines
  (:mod:`quatspline.study.recordings.fit_case`'s drawing, vehicle frame x
  forward, y left, z up, mm), ``world/linkage/wheel_center``;
* ``world/upright/exact`` and ``world/upright/interpolated``: the exact upright
  frame at the wheel centre and the map's interpolant (the not-a-knot
  :class:`~quatspline.QuaternionSurface` of the study's grid), 150 mm ahead;
* ``log10_error/{method}`` (the label with other characters than letters,
  digits, ``_`` and ``-`` as ``_``): log10 of the angle error along the path
  (``2 atan2(|v|, |w|)`` of the relative quaternion, rad) of the surface and of
  the peers given, and ``rack_mm`` / ``travel_mm`` as series;
* ``description``: a markdown text panel.

Quaternions are scalar-last, as rerun's ``Quaternion(xyzw=...)``.
"""

from __future__ import annotations

import os
import re
import uuid
from pathlib import Path

import numpy as np

from quatspline.study.recordings.fit_case import (
    _AXIS_MM,
    _LINK_COLORS,
    _PIVOT_COLOR,
    _SIDE_BY_SIDE,
    _TRIAD_COLORS,
    _eye,
    _label_anchors,
    _polylines,
)

__all__ = ["PATH_TIMELINE", "map_path", "write_map_recording"]

PATH_TIMELINE = "path"
_LOG_FLOOR = -16.0
_SERIES_COLORS = [[31, 119, 180], [214, 39, 40], [44, 160, 44], [255, 127, 14], [148, 103, 189]]


def map_path(travel_range, rack_range, racks: int = 5, step_mm: float = 1.0):
    """A path covering the rectangle: travel sweeps at ``racks`` rack positions, joined.

    Returns ``(travel, rack)`` (mm) of the samples, ``step_mm`` apart along
    the path: up in travel at the first rack position, across in rack at the
    travel end, down at the next, and so on.
    """
    (t0, t1), (r0, r1) = (tuple(map(float, x)) for x in (travel_range, rack_range))
    if not (t0 < t1 and r0 < r1) or racks < 2 or not step_mm > 0:
        raise ValueError("need increasing ranges, racks >= 2 and step_mm > 0")
    levels = np.linspace(r0, r1, racks)
    sweep = np.linspace(t0, t1, max(2, int(round((t1 - t0) / step_mm)) + 1))
    t_parts, r_parts = [], []
    for k, level in enumerate(levels):
        t = sweep if k % 2 == 0 else sweep[::-1]
        t_parts.append(t)
        r_parts.append(np.full(t.size, level))
        if k + 1 < racks:
            m = max(2, int(round((levels[k + 1] - level) / step_mm)) + 1)
            across = np.linspace(level, levels[k + 1], m)[1:-1]
            t_parts.append(np.full(across.size, t[-1]))
            r_parts.append(across)
    return np.concatenate(t_parts), np.concatenate(r_parts)


def _blueprint(n, eye, y_range):
    import rerun.blueprint as rrb

    full = rrb.TimeRange(
        start=rrb.TimeRangeBoundary.absolute(seq=0),
        end=rrb.TimeRangeBoundary.absolute(seq=int(n - 1)),
    )
    camera = rrb.EyeControls3D(position=eye[0], look_target=eye[1], eye_up=[0.0, 0.0, 1.0])
    return rrb.Blueprint(
        rrb.Horizontal(
            rrb.Spatial3DView(name="steered corner, vehicle frame (mm)", origin="/world",
                              eye_controls=camera),  # fmt: skip
            rrb.Vertical(
                rrb.TimeSeriesView(
                    name="log10 angle error along the path (rad)",
                    origin="/log10_error",
                    time_ranges=rrb.VisibleTimeRange(PATH_TIMELINE, range=full),
                    axis_x=rrb.TimeAxis(view_range=full),
                    axis_y=rrb.ScalarAxis(range=y_range),
                    plot_legend=rrb.PlotLegend(corner="RightTop"),
                ),
                rrb.TimeSeriesView(
                    name="travel and rack along the path (mm)",
                    origin="/inputs",
                    time_ranges=rrb.VisibleTimeRange(PATH_TIMELINE, range=full),
                    axis_x=rrb.TimeAxis(view_range=full),
                    plot_legend=rrb.PlotLegend(corner="RightTop"),
                ),
                rrb.TextDocumentView(name="about this recording", origin="/description"),
                row_shares=[2, 1, 1],
            ),
            column_shares=[1, 1],
        ),
        rrb.TimePanel(timeline=PATH_TIMELINE, state="collapsed"),
        collapse_panels=True,
    )


def _description(title, geometry, grid, travel, rack, racks, errors):
    lines = "\n".join(f"* **{m}**: max {float(np.max(e)):.2e} rad along the path"
                      for m, e in errors.items())  # fmt: skip
    return f"""# {title}

**Geometry** `{geometry}`, map grid {grid} (travel x rack). The corner follows a
path over the whole rectangle, travel {travel.min():g} to {travel.max():g} mm
and rack {rack.min():g} to {rack.max():g} mm: travel sweeps at {racks} rack
positions, joined by rack moves at the travel ends ({travel.size} samples).
Timelines: `{PATH_TIMELINE}` (sample index, the default), `travel_um` and
`rack_um` (micrometres).

**3D view**: vehicle frame (x forward, y left, z up, mm); triads (x red,
y green, z blue) of the **exact** upright frame at the wheel centre and of the
**interpolated** one (the not-a-knot quaternion surface), 150 mm ahead.

**Errors** (plot, log10 rad; angle = 2 atan2(|v|, |w|) of the relative quaternion):
{lines}
"""


def write_map_recording(path, model, travel, rack, interpolated, title, *, geometry, grid,
                        racks=5):  # fmt: skip
    """Write the recording of one geometry's map along a path.

    Parameters
    ----------
    path : path-like
        Output ``.rrd``.
    model : object
        Exact steered model with ``pose(travel, rack)`` and ``LINKAGE``,
        ``CHASSIS_POINTS`` (:mod:`quatspline.suspension`).
    travel, rack : ndarray (N,)
        The path's samples in mm (:func:`map_path`).
    interpolated : dict
        Method label -> its rotations (scipy Rotation of length N) along the
        path; the first is drawn as the interpolated frame.
    title, geometry, grid : str
        Recording name, geometry and grid label, for the text panel.
    racks : int
        Rack positions of the path's travel sweeps (for the text panel).

    Raises
    ------
    ValueError
        For mismatched lengths or an empty ``interpolated``.
    RuntimeError
        If ``RERUN=off`` is set (rerun would write an empty recording).
    """
    import rerun as rr

    from quatspline.metrics import angle_between

    if os.environ.get("RERUN", "").lower() == "off":
        raise RuntimeError("RERUN=off is set: rerun would silently write an empty recording")
    travel, rack = np.asarray(travel, dtype=float), np.asarray(rack, dtype=float)
    if travel.ndim != 1 or travel.shape != rack.shape or travel.size < 2:
        raise ValueError("travel and rack must be 1-D arrays of the same length (>= 2)")
    if not interpolated or any(len(r) != travel.size for r in interpolated.values()):
        raise ValueError("interpolated must map method labels to rotations along the path")
    pose = model.pose(travel, rack)
    points = {k: np.asarray(v, dtype=float) for k, v in pose.points.items()}
    polylines = _polylines(model, points)
    chassis = list(model.CHASSIS_POINTS)
    errors = {m: angle_between(pose.rotation, r) for m, r in interpolated.items()}
    first = next(iter(interpolated))
    wc = points["wheel_center"]
    all_pts = np.concatenate([v.reshape(-1, 3) for _, v in polylines] + [wc])
    centroid = np.concatenate([v[travel.size // 2] for _, v in polylines]).mean(axis=0)
    anchors = _label_anchors(polylines, centroid)
    eye = _eye(np.concatenate([all_pts, anchors.reshape(-1, 3), all_pts + _SIDE_BY_SIDE]))
    logs = {m: np.log10(np.maximum(e, 10.0**_LOG_FLOOR)) for m, e in errors.items()}
    lo = max(_LOG_FLOOR, float(np.floor(min(np.quantile(v, 0.01) for v in logs.values()))))
    hi = float(np.ceil(max(v.max() for v in logs.values()))) + 1.0

    rec = rr.RecordingStream("quatspline", recording_id=uuid.uuid5(uuid.NAMESPACE_URL, title))
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    rec.save(path, default_blueprint=_blueprint(travel.size, eye, (lo - 0.5, hi)))
    rec.send_recording_name(title)
    rec.log("description", rr.TextDocument(
        _description(title, geometry, grid, travel, rack, racks, errors),
        media_type=rr.MediaType.MARKDOWN), static=True)  # fmt: skip
    rec.log("world", rr.ViewCoordinates.FLU, static=True)
    rec.log("world/linkage/chassis_pivots",
            rr.Points3D([points[c][0] for c in chassis], labels=chassis, radii=6.0,
                        colors=_PIVOT_COLOR), static=True)  # fmt: skip
    triad = rr.Arrows3D(vectors=np.eye(3) * _AXIS_MM, colors=_TRIAD_COLORS, radii=2.0)
    for entity, label in (("world/upright/exact", "exact"),
                          ("world/upright/interpolated", f"interpolated ({first})")):  # fmt: skip
        rec.log(f"{entity}/axes", triad, static=True)
        tag = rr.Points3D([[0.0, 0.0, -0.35 * _AXIS_MM]], labels=[label], radii=3.0,
                          colors=[[0, 0, 0]])  # fmt: skip
        rec.log(f"{entity}/label", tag, static=True)
    labels = [label for label, _ in polylines]
    colors = [_LINK_COLORS[k % len(_LINK_COLORS)] for k in range(len(polylines))]
    rec.log("world/linkage", rr.LineStrips3D.from_fields(colors=colors, radii=2.5), static=True)
    rec.log("world/linkage/labels", rr.Points3D.from_fields(labels=labels, colors=colors,
                                                            radii=0.5), static=True)  # fmt: skip
    rec.log("world/linkage/wheel_center", rr.Points3D.from_fields(radii=8.0, colors=_PIVOT_COLOR),
            static=True)  # fmt: skip
    series_path = {m: "log10_error/" + re.sub(r"[^A-Za-z0-9_-]+", "_", m) for m in errors}
    for k, m in enumerate(errors):
        rec.log(series_path[m], rr.SeriesLines(
            names=m, colors=_SERIES_COLORS[k % len(_SERIES_COLORS)]), static=True)  # fmt: skip
    rec.log("inputs/travel_mm", rr.SeriesLines(names="travel (mm)", colors=[[60, 60, 60]]),
            static=True)  # fmt: skip
    rec.log("inputs/rack_mm", rr.SeriesLines(names="rack (mm)", colors=[[150, 30, 30]]),
            static=True)  # fmt: skip
    times = [
        rr.TimeColumn(PATH_TIMELINE, sequence=np.arange(travel.size, dtype=np.int64)),
        rr.TimeColumn("travel_um", sequence=np.round(travel * 1000.0).astype(np.int64)),
        rr.TimeColumn("rack_um", sequence=np.round(rack * 1000.0).astype(np.int64)),
    ]
    k = len(polylines)
    strips = [v[i] for i in range(travel.size) for _, v in polylines]
    per_sample = [k] * travel.size
    rec.send_columns("world/linkage", times,
                     rr.LineStrips3D.columns(strips=strips).partition(per_sample))  # fmt: skip
    rec.send_columns("world/linkage/labels", times, rr.Points3D.columns(
        positions=anchors.reshape(-1, 3)).partition(per_sample))  # fmt: skip
    rec.send_columns("world/linkage/wheel_center", times, rr.Points3D.columns(positions=wc))
    for entity, translation, quat in (
        ("world/upright/exact", wc, pose.rotation.as_quat()),
        ("world/upright/interpolated", wc + _SIDE_BY_SIDE, interpolated[first].as_quat()),
    ):
        frames = rr.Transform3D.columns(translation=translation, quaternion=quat)
        rec.send_columns(entity, times, frames)
    for m, v in logs.items():
        rec.send_columns(series_path[m], times, rr.Scalars.columns(scalars=v))
    rec.send_columns("inputs/travel_mm", times, rr.Scalars.columns(scalars=travel))
    rec.send_columns("inputs/rack_mm", times, rr.Scalars.columns(scalars=rack))
    rec.flush()
    rec.disconnect()
