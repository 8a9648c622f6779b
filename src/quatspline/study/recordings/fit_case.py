"""Rerun recordings of the suspension and the interpolation error along travel.

One ``.rrd`` per (geometry, n): on the integer timeline ``travel_um`` (travel in
micrometres; rerun sequence timelines are integers) it holds

* ``world/linkage``: the linkage as labelled 3D polylines, drawn generically
  from the model's ``LINKAGE`` (label, hardpoint names) and ``CHASSIS_POINTS``
  class attributes and ``model.pose(travel).points`` (vehicle frame x forward,
  y left, z up, mm); ``world/linkage/wheel_center``; ``world/scale``: a
  100 mm scale bar;
* ``world/upright/exact`` and ``world/upright/interpolated``: the exact and the
  paper method's upright orientation as transforms at the wheel centre (the
  interpolated one drawn 150 mm ahead in x, side by side), each with a triad
  of 80 mm axes and a label;
* ``magnified/``: the same two frames at one origin, the interpolated one's
  error rotation magnified by a stated power of ten ``K`` (the orientation
  ``R_exact Exp(K Log(R_exact^T R_interp))``), and ``magnified/error_axis``, the
  space-frame error rotation vector times ``K`` (80 mm per magnified rad);
* ``log10_theta_e/{boundary}``: log10 of theta_e of each end condition
  (nonuniform knots, Newton) as time series; ``log10_theta_e/look_up_points``
  marks the table's points;
* ``description``: a markdown text panel (theta_e, end conditions, geometry, n);

with a default blueprint: the 3D view, the time series over the whole travel
(an absolute visible range, not a window around the cursor), the magnified
view and the text. Quaternions are scalar-last, as rerun's
``Quaternion(xyzw=...)``.

The viewer opens with the time cursor held at the design position (travel 0,
see :mod:`quatspline.study.recordings.time_panel`: rerun 0.41 has no cursor field, so the
time panel plays a 1 um loop selection there); pause (Space) before clicking or
dragging in the time panel or the time series to move along the travel.
"""

from __future__ import annotations

import os
import uuid
from pathlib import Path

import numpy as np
import pandas as pd
from scipy.spatial.transform import Rotation

from quatspline.study.recordings.time_panel import start_um, time_panel

__all__ = ["TIMELINE", "magnification", "read_orientations", "write_recording"]

TIMELINE = "travel_um"
_SIDE_BY_SIDE = np.array([150.0, 0.0, 0.0])  # mm offset of the interpolated frame
_AXIS_MM = 80.0
_SCALE_MM = 100.0
_LOG_FLOOR = -16.0  # log10 of theta_e below double round-off is drawn at the floor
_MAGNIFIED_MAX_RAD = 0.35  # K brings the largest error to at most ~20 degrees
_COLORS = {
    "paper": [31, 119, 180],
    "natural": [214, 39, 40],
    "clamped": [44, 160, 44],
    "not-a-knot": [255, 127, 14],
}
# Dark, saturated colours: rerun draws a label's text in its item's colour on a
# light plate, so these stay legible.
_LINK_COLORS = [[25, 60, 140], [150, 30, 30], [20, 105, 45], [95, 40, 130], [120, 80, 10]]
_PIVOT_COLOR = [60, 60, 60]
_TRIAD_COLORS = [[220, 0, 0], [0, 160, 0], [0, 0, 230]]
_PALE_TRIAD_COLORS = [[250, 170, 170], [160, 225, 160], [170, 170, 250]]
_END_CONDITIONS = {
    "paper": "the paper's end conditions (eq. 17/19)",
    "natural": "zero angular acceleration at both ends",
    "clamped": "the exact body-frame angular velocity prescribed at both ends",
    "not-a-knot": "continuous angular jerk at the second and last-but-one points",
}


def magnification(max_angle_rad: float) -> float:
    """Power of ten ``K`` with ``K * max_angle_rad <= 0.35`` rad (about 20 deg), at least 1."""
    if not np.isfinite(max_angle_rad) or max_angle_rad <= 0.0:
        return 1.0
    return float(10.0 ** max(0, int(np.floor(np.log10(_MAGNIFIED_MAX_RAD / max_angle_rad)))))


def _check(model, travel, interpolated_quat, errors):
    for attr in ("LINKAGE", "CHASSIS_POINTS"):
        if not hasattr(model, attr):
            raise ValueError(f"model {type(model).__name__} has no {attr} to draw the linkage from")
    travel = np.asarray(travel, dtype=float)
    if travel.ndim != 1 or travel.size < 2 or np.any(np.diff(travel) <= 0):
        raise ValueError("travel must be a strictly increasing 1-D array of at least 2 values")
    q = np.asarray(interpolated_quat, dtype=float)
    if q.shape != (travel.size, 4):
        raise ValueError(f"interpolated_quat must have shape ({travel.size}, 4), got {q.shape}")
    missing = {"boundary", "travel_mm", "theta_e"} - set(errors.columns)
    if missing:
        raise ValueError(f"errors lacks columns {sorted(missing)}")
    for b, g in errors.groupby("boundary"):
        if len(g) != travel.size or not np.allclose(g.travel_mm.to_numpy(), travel, atol=1e-9):
            raise ValueError(f"errors of boundary {b!r} are not at the travel samples")
    return travel, q


def _polylines(model, points):
    """Per linkage polyline: (label, (N, k, 3) vertices); names from ``model.LINKAGE``."""
    out = []
    for label, names in model.LINKAGE:
        unknown = [n for n in names if n not in points]
        if unknown:
            raise ValueError(f"LINKAGE {label!r} names unknown points {unknown}")
        out.append((label, np.stack([points[n] for n in names], axis=1)))
    return out


def _label_anchors(polylines, centroid):
    """Label positions: each polyline's mean point, pushed out from the linkage centroid."""
    anchors = []
    for _, v in polylines:
        mean = v.mean(axis=1)
        anchors.append(mean + 0.6 * (mean - centroid))
    return np.stack(anchors, axis=1)  # (N, L, 3)


def _eye(points, direction=(1.0, 1.0, 0.55), distance=1.6):
    """Eye position and target looking at ``points`` ((m, 3), mm) from ``direction``."""
    lo, hi = points.min(axis=0), points.max(axis=0)
    target = (lo + hi) / 2.0
    radius = max(float(np.linalg.norm(hi - lo)) / 2.0, 1.0)
    d = np.asarray(direction) / np.linalg.norm(direction)
    return target + distance * radius * d, target


def _blueprint(travel_um, eye, magnified_eye, factor, y_max):
    import rerun.blueprint as rrb

    full = rrb.TimeRange(
        start=rrb.TimeRangeBoundary.absolute(seq=int(travel_um[0])),
        end=rrb.TimeRangeBoundary.absolute(seq=int(travel_um[-1])),
    )

    def camera(e):
        return rrb.EyeControls3D(position=e[0], look_target=e[1], eye_up=[0.0, 0.0, 1.0])

    return rrb.Blueprint(
        rrb.Horizontal(
            rrb.Spatial3DView(
                name="suspension, vehicle frame (mm)", origin="/world", eye_controls=camera(eye)
            ),
            rrb.Vertical(
                rrb.TimeSeriesView(
                    name="log10 theta_e per end condition, whole travel (um)",
                    origin="/log10_theta_e",
                    time_ranges=rrb.VisibleTimeRange(TIMELINE, range=full),
                    axis_x=rrb.TimeAxis(view_range=full),
                    # Four decades of head room: the legend sits above the curves.
                    axis_y=rrb.ScalarAxis(range=(_LOG_FLOOR - 0.5, y_max + 4.0)),
                    plot_legend=rrb.PlotLegend(corner="RightTop"),
                ),
                rrb.Horizontal(
                    rrb.Spatial3DView(
                        name=f"upright frames, error magnified x{factor:.0e}",
                        origin="/magnified",
                        eye_controls=camera(magnified_eye),
                    ),
                    rrb.TextDocumentView(name="about this recording", origin="/description"),
                    column_shares=[1, 1],
                ),
                row_shares=[1, 1],
            ),
            column_shares=[1, 1],
        ),
        time_panel(TIMELINE, travel_um[0], travel_um[-1]),
        collapse_panels=True,
    )


def _description(title, geometry, n, method, boundaries, travel, factor, max_angle):
    ends = "\n".join(f"* **{b}**: {_END_CONDITIONS.get(b, b)}" for b in boundaries)
    n_text = f"n = {n} look-up points" if n is not None else "look-up points"
    start = start_um(round(travel[0] * 1000.0), round(travel[-1] * 1000.0))
    return f"""# {title}

**Geometry** `{geometry}`, {n_text}, travel {travel[0]:g} to {travel[-1]:g} mm,
{travel.size} exact samples. Timeline `{TIMELINE}`: wheel travel in micrometres.
The viewer opens held at the design position, travel {start / 1000:g} mm (a 1 um
loop selection plays there). To move along the travel, pause first (Space key or
the pause button), then click or drag in the time panel or the plot.

**theta_e** (plot, log10) = angle(R_exact, R_interp) / mean angle between
successive look-up points; angle = 2 atan2(|v|, |w|) of the relative
quaternion. It is 0 at the look-up points and largest near the ends.

**End conditions** (nonuniform knots = travel, Newton solver):
{ends}

**3D view**: vehicle frame (x forward, y left, z up, mm), 100 mm scale bar;
triads (x red, y green, z blue) of the **exact** upright frame at the wheel
centre and of the **interpolated** one ({method}), 150 mm ahead.

**Magnified view**: both frames at one origin, the interpolated one's error
rotation magnified x{factor:.0e} (largest true error {max_angle:.2e} rad;
the exact triad is the pale, thick one);
the black arrow is the error rotation vector x{factor:.0e}, 80 mm per rad.
"""


def write_recording(
    path,
    model,
    travel,
    interpolated_quat,
    errors: pd.DataFrame,
    title: str,
    *,
    geometry: str | None = None,
    n: int | None = None,
    data_travel=None,
    method: str = "the paper method",
    pose=None,
):
    """Write the recording of one case.

    Parameters
    ----------
    path : path-like
        Output ``.rrd``.
    model : object
        Exact model with ``pose(travel)`` (``.rotation``, ``.points[name]`` in
        mm) and the class attributes ``LINKAGE`` and ``CHASSIS_POINTS`` (e.g.
        :class:`quatspline.suspension.DoubleWishbone`); only ``wheel_center``
        is assumed among the point names.
    travel : ndarray (N,)
        Sample travels in mm, strictly increasing.
    interpolated_quat : ndarray (N, 4)
        The interpolated orientation at ``travel``, scalar-last.
    errors : DataFrame
        Columns ``boundary, travel_mm, theta_e`` (one series per boundary, at
        ``travel``).
    title : str
        Recording name.
    geometry, n, method : optional
        Geometry name, number of look-up points and the interpolated frame's
        method, for the text panel.
    data_travel : array-like, optional
        Travel of the look-up points (mm), marked on the plot.
    pose : object, optional
        ``model.pose(travel)``, when the caller has it (the recordings of one
        geometry share it: the same linkage frames for every n).

    Raises
    ------
    ValueError
        For a model without ``LINKAGE``/``CHASSIS_POINTS`` or naming unknown
        points, mismatched shapes, or errors not at ``travel``.
    RuntimeError
        If ``RERUN=off`` is set (rerun would write an empty recording).
    """
    import rerun as rr

    if os.environ.get("RERUN", "").lower() == "off":
        raise RuntimeError("RERUN=off is set: rerun would silently write an empty recording")
    travel, q_interp = _check(model, travel, interpolated_quat, errors)
    pose = model.pose(travel) if pose is None else pose
    points = {k: np.asarray(v, dtype=float) for k, v in pose.points.items()}
    if "wheel_center" not in points:
        raise ValueError("model pose has no 'wheel_center' point")
    chassis = list(model.CHASSIS_POINTS)
    unknown = [c for c in chassis if c not in points]
    if unknown:
        raise ValueError(f"CHASSIS_POINTS names unknown points {unknown}")
    polylines = _polylines(model, points)
    travel_um = np.round(travel * 1000.0).astype(np.int64)
    q_exact = pose.rotation.as_quat()
    r_exact = Rotation.from_quat(q_exact)
    rel = (r_exact.inv() * Rotation.from_quat(q_interp)).as_rotvec()  # body frame, rad
    max_angle = float(np.max(np.linalg.norm(rel, axis=1)))
    factor = magnification(max_angle)
    q_magnified = (r_exact * Rotation.from_rotvec(factor * rel)).as_quat()
    error_axis = r_exact.apply(rel) * factor * _AXIS_MM  # space frame, mm

    all_pts = np.concatenate([v.reshape(-1, 3) for _, v in polylines] + [points["wheel_center"]])
    mid = travel.size // 2
    centroid = np.concatenate([v[mid] for _, v in polylines]).mean(axis=0)
    anchors = _label_anchors(polylines, centroid)
    view_pts = np.concatenate([all_pts, anchors.reshape(-1, 3), all_pts + _SIDE_BY_SIDE])
    eye = _eye(view_pts)
    magnified_eye = _eye(np.array([[-1, -1, -1], [1, 1, 1]]) * _AXIS_MM, distance=2.2)

    rec = rr.RecordingStream("quatspline", recording_id=uuid.uuid5(uuid.NAMESPACE_URL, title))
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    y_max = float(np.log10(max(float(errors.theta_e.max()), 10.0**_LOG_FLOOR)))
    rec.save(path, default_blueprint=_blueprint(travel_um, eye, magnified_eye, factor, y_max))
    rec.send_recording_name(title)
    boundaries = list(dict.fromkeys(errors.boundary))
    geometry = geometry or getattr(getattr(model, "geometry", None), "name", type(model).__name__)
    rec.log(
        "description",
        rr.TextDocument(
            _description(title, geometry, n, method, boundaries, travel, factor, max_angle),
            media_type=rr.MediaType.MARKDOWN,
        ),
        static=True,
    )
    rec.log("world", rr.ViewCoordinates.FLU, static=True)
    rec.log("magnified", rr.ViewCoordinates.FLU, static=True)
    rec.log(
        "world/linkage/chassis_pivots",
        rr.Points3D(
            [points[c][0] for c in chassis], labels=chassis, radii=6.0, colors=_PIVOT_COLOR
        ),
        static=True,
    )
    bottom = all_pts.min(axis=0)
    start = np.array([all_pts[:, 0].min(), all_pts[:, 1].min(), bottom[2] - 40.0])
    rec.log(
        "world/scale",
        rr.LineStrips3D(
            [[start, start + [_SCALE_MM, 0.0, 0.0]]],
            labels=[f"{_SCALE_MM:g} mm"],
            colors=[[0, 0, 0]],
            radii=2.0,
        ),
        static=True,
    )
    triad = rr.Arrows3D(vectors=np.eye(3) * _AXIS_MM, colors=_TRIAD_COLORS, radii=2.0)
    # In the magnified view the exact triad is a pale, thick sleeve around the other.
    pale = rr.Arrows3D(vectors=np.eye(3) * _AXIS_MM, colors=_PALE_TRIAD_COLORS, radii=4.5)
    frames = {
        "world/upright/exact": "exact",
        "world/upright/interpolated": "interpolated",
        "magnified/exact": "exact",
        "magnified/interpolated": f"interpolated, error x{factor:.0e}",
    }
    for entity, label in frames.items():
        rec.log(f"{entity}/axes", pale if entity == "magnified/exact" else triad, static=True)
        rec.log(
            f"{entity}/label",
            rr.Points3D(
                [
                    [
                        0.0,
                        0.0,
                        1.2 * _AXIS_MM if entity == "magnified/interpolated" else -0.35 * _AXIS_MM,
                    ]
                ],
                labels=[label],
                radii=3.0,
                colors=[[0, 0, 0]],
            ),
            static=True,
        )
    for b in boundaries:
        rec.log(f"log10_theta_e/{b}", rr.SeriesLines(names=b, colors=_COLORS.get(b)), static=True)
    if data_travel is not None:
        dt = np.asarray(data_travel, dtype=float)
        name = f"look-up points (n = {dt.size})"
        rec.log(
            "log10_theta_e/look_up_points",
            rr.SeriesPoints(names=name, colors=[[0, 0, 0]], markers="up", marker_sizes=4.0),
            static=True,
        )
        rec.send_columns(
            "log10_theta_e/look_up_points",
            [rr.TimeColumn(TIMELINE, sequence=np.round(dt * 1000.0).astype(np.int64))],
            rr.Scalars.columns(scalars=np.full(dt.size, _LOG_FLOOR)),
        )
    series = {b: g.theta_e.to_numpy() for b, g in errors.groupby("boundary")}
    labels = [label for label, _ in polylines]
    colors = [_LINK_COLORS[k % len(_LINK_COLORS)] for k in range(len(polylines))]
    # Static looks, then one columnar send per entity: a chunk per entity, not per sample
    # (the viewer loads it in seconds instead of minutes).
    rec.log("world/linkage", rr.LineStrips3D.from_fields(colors=colors, radii=2.5), static=True)
    rec.log(
        "world/linkage/labels",
        rr.Points3D.from_fields(labels=labels, colors=colors, radii=0.5),
        static=True,
    )
    rec.log(
        "world/linkage/wheel_center",
        rr.Points3D.from_fields(radii=8.0, colors=_PIVOT_COLOR),
        static=True,
    )
    rec.log(
        "magnified/error_axis",
        rr.Arrows3D.from_fields(colors=[[0, 0, 0]], radii=2.5),
        static=True,
    )
    times = [rr.TimeColumn(TIMELINE, sequence=travel_um)]
    k = len(polylines)
    strips = [v[i] for i in range(travel.size) for _, v in polylines]
    rec.send_columns(
        "world/linkage", times, rr.LineStrips3D.columns(strips=strips).partition([k] * travel.size)
    )
    rec.send_columns(
        "world/linkage/labels",
        times,
        rr.Points3D.columns(positions=anchors.reshape(-1, 3)).partition([k] * travel.size),
    )
    wc = points["wheel_center"]
    rec.send_columns("world/linkage/wheel_center", times, rr.Points3D.columns(positions=wc))
    for entity, translation, quat in (
        ("world/upright/exact", wc, q_exact),
        ("world/upright/interpolated", wc + _SIDE_BY_SIDE, q_interp),
        ("magnified/exact", np.zeros_like(wc), q_exact),
        ("magnified/interpolated", np.zeros_like(wc), q_magnified),
    ):
        rec.send_columns(
            entity, times, rr.Transform3D.columns(translation=translation, quaternion=quat)
        )
    rec.send_columns("magnified/error_axis", times, rr.Arrows3D.columns(vectors=error_axis))
    for b, s in series.items():
        value = np.log10(np.maximum(s.astype(float), 10.0**_LOG_FLOOR))
        rec.send_columns(f"log10_theta_e/{b}", times, rr.Scalars.columns(scalars=value))
    rec.flush()
    rec.disconnect()


def read_orientations(path, entity="world/upright/exact"):
    """Read back the logged orientations of ``entity`` from an ``.rrd``.

    Returns
    -------
    travel_um : ndarray (N,) of int64
        The ``travel_um`` timeline, sorted.
    quat : ndarray (N, 4) of float32
        Scalar-last quaternions as stored (rerun keeps them in float32).
    """
    from rerun.chunk import RrdReader

    want = "/" + entity.strip("/")
    times, quats = [], []
    for chunk in RrdReader(path).stream().to_chunks():
        if str(chunk.entity_path) != want or chunk.is_static:
            continue
        batch = chunk.to_record_batch()
        names = batch.schema.names
        col = next(n for n in names if n.endswith("Transform3D:quaternion"))
        times.append(batch.column(names.index(TIMELINE)).to_numpy())
        q = batch.column(names.index(col)).to_pylist()
        quats.append(np.array([row[0] for row in q], dtype=np.float32))
    if not times:
        raise ValueError(f"{path}: no orientations logged at {want!r}")
    t = np.concatenate(times)
    order = np.argsort(t, kind="stable")
    return t[order], np.concatenate(quats)[order]
