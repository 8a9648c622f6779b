"""Rerun recordings of the suspension and the interpolation error along travel.

One ``.rrd`` per (geometry, n): on the integer timeline ``travel_um`` (travel in
micrometres; rerun sequence timelines are integers) it holds

* ``world/linkage/*``: the chassis pivots, both wishbones, the tie rod and the
  upright as 3D lines, and the wheel centre (vehicle frame, mm);
* ``world/upright/exact`` and ``world/upright/interpolated``: the exact and the
  paper method's upright orientation as transforms at the wheel centre (the
  interpolated one drawn 150 mm ahead in x, side by side), each with a triad
  of 80 mm axes;
* ``log10_theta_e/{boundary}``: log10 of theta_e of each end condition
  (nonuniform knots, Newton) as time series;

with a default blueprint (3D view beside the time series). Quaternions are
scalar-last, as rerun's ``Quaternion(xyzw=...)``.
"""

from __future__ import annotations

import os
import uuid
from pathlib import Path

import numpy as np
import pandas as pd

__all__ = ["TIMELINE", "write_recording"]

TIMELINE = "travel_um"
_SIDE_BY_SIDE = np.array([150.0, 0.0, 0.0])  # mm offset of the interpolated frame
_AXIS_MM = 80.0
_COLORS = {
    "paper": [31, 119, 180],
    "natural": [214, 39, 40],
    "clamped": [44, 160, 44],
    "not-a-knot": [255, 127, 14],
}


def _blueprint():
    import rerun.blueprint as rrb

    return rrb.Blueprint(
        rrb.Horizontal(
            rrb.Spatial3DView(name="suspension (mm)", origin="/world"),
            rrb.TimeSeriesView(name="log10 theta_e per end condition", origin="/log10_theta_e"),
            column_shares=[3, 2],
        ),
        rrb.TimePanel(timeline=TIMELINE),
        collapse_panels=True,
    )


def write_recording(path, model, travel, interpolated_quat, errors: pd.DataFrame, title: str):
    """Write the recording of one case.

    Parameters
    ----------
    path : path-like
        Output ``.rrd``.
    model : quatspline.suspension.DoubleWishbone
        Exact model (poses at ``travel``).
    travel : ndarray (N,)
        Sample travels in mm.
    interpolated_quat : ndarray (N, 4)
        The paper method's orientation at ``travel``, scalar-last.
    errors : DataFrame
        Columns ``boundary, travel_mm, theta_e`` (one series per boundary).
    title : str
        Recording name.
    """
    import rerun as rr

    if os.environ.get("RERUN", "").lower() == "off":
        raise RuntimeError("RERUN=off is set: rerun would silently write an empty recording")
    pose = model.pose(travel)
    q_exact = pose.rotation.as_quat()
    rec = rr.RecordingStream("quatspline", recording_id=uuid.uuid5(uuid.NAMESPACE_URL, title))
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    rec.save(path, default_blueprint=_blueprint())
    rec.send_recording_name(title)
    p = {k: np.asarray(v) for k, v in pose.points.items()}
    chassis = [
        "upper_arm_front",
        "upper_arm_rear",
        "lower_arm_front",
        "lower_arm_rear",
        "tie_rod_inner",
    ]
    rec.log(
        "world/linkage/chassis_pivots",
        rr.Points3D([p[k][0] for k in chassis], labels=chassis, radii=6.0),
        static=True,
    )
    triad = rr.Arrows3D(
        vectors=np.eye(3) * _AXIS_MM, colors=[[255, 0, 0], [0, 200, 0], [0, 0, 255]], radii=2.0
    )
    rec.log("world/upright/exact/axes", triad, static=True)
    rec.log("world/upright/interpolated/axes", triad, static=True)
    for b in errors.boundary.unique():
        rec.log(f"log10_theta_e/{b}", rr.SeriesLines(names=b, colors=_COLORS.get(b)), static=True)
    series = {b: g.set_index("travel_mm").theta_e for b, g in errors.groupby("boundary")}
    for i, x in enumerate(travel):
        rec.set_time(TIMELINE, sequence=int(round(x * 1000.0)))

        def pt(name, i=i):
            return p[name][i]

        rec.log(
            "world/linkage",
            rr.LineStrips3D(
                [
                    [pt("upper_arm_front"), pt("upper_ball_joint"), pt("upper_arm_rear")],
                    [pt("lower_arm_front"), pt("lower_ball_joint"), pt("lower_arm_rear")],
                    [pt("tie_rod_inner"), pt("tie_rod_outer")],
                    [
                        pt("lower_ball_joint"),
                        pt("upper_ball_joint"),
                        pt("tie_rod_outer"),
                        pt("lower_ball_joint"),
                        pt("wheel_center"),
                        pt("upper_ball_joint"),
                    ],
                ],
                labels=["upper wishbone", "lower wishbone", "tie rod", "upright"],
                radii=2.5,
            ),
        )
        rec.log("world/linkage/wheel_center", rr.Points3D([pt("wheel_center")], radii=8.0))
        rec.log(
            "world/upright/exact",
            rr.Transform3D(
                translation=pt("wheel_center"), quaternion=rr.Quaternion(xyzw=q_exact[i])
            ),
        )
        rec.log(
            "world/upright/interpolated",
            rr.Transform3D(
                translation=pt("wheel_center") + _SIDE_BY_SIDE,
                quaternion=rr.Quaternion(xyzw=interpolated_quat[i]),
            ),
        )
        for b, s in series.items():
            rec.log(f"log10_theta_e/{b}", rr.Scalars(np.log10(max(float(s.iloc[i]), 1e-16))))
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
