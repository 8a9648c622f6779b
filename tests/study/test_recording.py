"""The rerun recording: generic linkage drawing, blueprint and text panel, read back."""

from dataclasses import dataclass

import numpy as np
import pandas as pd
import pytest
from rrd_readback import blueprint_fields as _blueprint
from rrd_readback import column as _column
from rrd_readback import entity_batches as _recording_chunks
from rrd_readback import timed as _timed
from scipy.spatial.transform import Rotation
from test_time_panel import assert_time_panel_holds_cursor

from quatspline.study.recordings.fit_case import (
    TIMELINE,
    magnification,
    read_orientations,
    write_recording,
)
from quatspline.suspension import DoubleWishbone
from quatspline.suspension.geometry import HARDPOINTS


@dataclass
class _Pose:
    rotation: Rotation
    points: dict


class FakeStrut:
    """A made-up mechanism with names unlike the double wishbone's (only wheel_center shared)."""

    LINKAGE = (
        ("arm", ("pivot_a", "knuckle", "pivot_b")),
        ("strut", ("tower", "knuckle")),
        ("hub", ("knuckle", "wheel_center")),
    )
    CHASSIS_POINTS = ("pivot_a", "pivot_b", "tower")

    def pose(self, travel):
        t = np.asarray(travel, dtype=float)
        n = t.size
        fixed = {
            "pivot_a": [0.0, 300.0, 0.0],
            "pivot_b": [-200.0, 300.0, 0.0],
            "tower": [0.0, 550.0, 600.0],
        }
        pts = {k: np.tile(v, (n, 1)) for k, v in fixed.items()}
        pts["knuckle"] = np.column_stack([np.zeros(n), np.full(n, 700.0), t])
        pts["wheel_center"] = pts["knuckle"] + [0.0, 50.0, 100.0]
        rot = Rotation.from_rotvec(np.outer(t, [1e-3, 2e-4, 0.0]))
        return _Pose(rot, pts)


def _errors(travel, boundaries=("paper", "natural")):
    rows = []
    for k, b in enumerate(boundaries):
        e = (k + 1) * 1e-3 * np.abs(np.sin(np.pi * travel / 20.0))
        rows.append(pd.DataFrame({"boundary": b, "travel_mm": travel, "theta_e": e}))
    return pd.concat(rows, ignore_index=True)


@pytest.fixture(scope="module")
def fake_case(tmp_path_factory):
    travel = np.linspace(-40.0, 40.0, 81)
    model = FakeStrut()
    exact = model.pose(travel).rotation
    # A known small error: 1e-6 rad about z grows linearly along the travel.
    err = Rotation.from_rotvec(np.outer(1e-6 * (travel + 40.0) / 80.0, [0.0, 0.0, 1.0]))
    interp = (exact * err).as_quat()
    path = tmp_path_factory.mktemp("rrd") / "fake.rrd"
    data_travel = np.linspace(-40.0, 40.0, 9)
    write_recording(
        path,
        model,
        travel,
        interp,
        _errors(travel),
        "fake strut n=9",
        geometry="fake",
        n=9,
        data_travel=data_travel,
    )
    return path, travel, exact, interp, data_travel


def test_double_wishbone_declares_its_drawing():
    names = {n for _, pts in DoubleWishbone.LINKAGE for n in pts}
    assert names <= set(HARDPOINTS) and "wheel_center" in names
    assert set(DoubleWishbone.CHASSIS_POINTS) <= set(HARDPOINTS)
    assert [label for label, _ in DoubleWishbone.LINKAGE] == [
        "upper wishbone",
        "lower wishbone",
        "tie rod",
        "upright",
    ]


def test_linkage_is_drawn_from_the_model_attributes(fake_case):
    path, travel, *_ = fake_case
    chunks = _recording_chunks(path)
    strips = _column(chunks["/world/linkage"], "LineStrips3D:strips")
    assert len(strips) == travel.size
    pose = FakeStrut().pose(travel)
    i = int(np.argmin(np.abs(travel - 10.0)))
    # Every logged frame: the three polylines with the model's points, in LINKAGE order.
    times, rows = _timed(chunks["/world/linkage"], "LineStrips3D:strips")
    row = rows[int(np.flatnonzero(times == round(travel[i] * 1000))[0])]
    want = [[pose.points[n][i] for n in names] for _, names in FakeStrut.LINKAGE]
    assert len(row) == len(want)
    for got, w in zip(row, want, strict=True):
        np.testing.assert_allclose(np.array(got), np.array(w), atol=1e-4)
    labels = _column(chunks["/world/linkage/labels"], "Points3D:labels")
    assert labels[0] == ["arm", "strut", "hub"]
    pivots = _column(chunks["/world/linkage/chassis_pivots"], "Points3D:labels")
    assert pivots == [["pivot_a", "pivot_b", "tower"]]


def test_frames_are_labelled_and_the_error_is_magnified(fake_case):
    path, travel, exact, interp, _ = fake_case
    chunks = _recording_chunks(path)
    for entity in ("world/upright/exact", "world/upright/interpolated"):
        (label,) = _column(chunks[f"/{entity}/label"], "Points3D:labels")
        assert label == [entity.rsplit("/", 1)[1]]
    factor = magnification(1e-6)
    assert factor == 1e5  # 1e-6 rad * 1e5 = 0.1 rad <= 0.35 rad < 1e-6 rad * 1e6
    (label,) = _column(chunks["/magnified/interpolated/label"], "Points3D:labels")
    assert label == ["interpolated, error x1e+05"]
    t, q = read_orientations(path, "magnified/interpolated")
    np.testing.assert_array_equal(t, np.round(travel * 1000).astype(int))
    rel = (exact.inv() * Rotation.from_quat(q.astype(float))).magnitude()
    true = (exact.inv() * Rotation.from_quat(interp)).magnitude()
    # float32 storage: ~1e-7 rad per component; the magnified angle is 1e5 x the true one.
    np.testing.assert_allclose(rel, factor * true, atol=5e-7)
    t, q = read_orientations(path, "world/upright/interpolated")
    np.testing.assert_allclose(q, interp, atol=1.2e-7)


def test_magnification_is_a_stated_power_of_ten():
    assert magnification(0.0) == 1.0
    assert magnification(1.0) == 1.0
    assert magnification(3e-6) == 1e5
    assert magnification(3.5e-6) == 1e5
    assert magnification(3.6e-6) == 1e4


def test_text_panel_explains_theta_e_end_conditions_geometry_and_n(fake_case):
    path = fake_case[0]
    (text,) = _column(_recording_chunks(path)["/description"], "TextDocument:text")
    text = text[0]
    for words in ("theta_e", "2 atan2", "paper", "natural", "`fake`", "n = 9", "x1e+05"):
        assert words in text, words


def test_blueprint_shows_the_whole_travel_held_at_mid_travel(fake_case):
    path, travel, *_ = fake_case
    bp = _blueprint(path)
    views = {v["class_identifier"][0]: v for k, v in bp.items() if "class_identifier" in v}
    assert set(views) >= {"3D", "TimeSeries", "TextDocument"}
    (series_view,) = [k for k, v in bp.items() if v.get("class_identifier") == ["TimeSeries"]]
    lo, hi = int(round(travel[0] * 1000)), int(round(travel[-1] * 1000))
    ranges = bp[f"{series_view}/VisibleTimeRanges"]["ranges"]
    assert ranges == [{"timeline": TIMELINE, "range": {"start": lo, "end": hi}}]
    assert bp[f"{series_view}/TimeAxis"]["view_range"] == [{"start": lo, "end": hi}]
    assert_time_panel_holds_cursor(bp["/time_panel"], lo, hi, want_start=0)


def test_error_series_and_look_up_points(fake_case):
    path, travel, _, _, data_travel = fake_case
    chunks = _recording_chunks(path)
    for b, g in _errors(travel).groupby("boundary"):
        t, vals = _timed(chunks[f"/log10_theta_e/{b}"], "Scalars:scalars")
        np.testing.assert_array_equal(t, np.round(travel * 1000).astype(int))
        want = np.log10(np.maximum(g.theta_e.to_numpy(), 1e-16))
        np.testing.assert_allclose(np.concatenate(vals), want, rtol=1e-12)
    t, _ = _timed(chunks["/log10_theta_e/look_up_points"], "Scalars:scalars")
    np.testing.assert_array_equal(t, np.round(data_travel * 1000).astype(int))


@pytest.mark.parametrize(
    "change,match",
    [
        (lambda m: setattr(m, "LINKAGE", (("x", ("nowhere",)),)), "unknown points"),
        (lambda m: setattr(m, "CHASSIS_POINTS", ("nowhere",)), "unknown points"),
    ],
)
def test_bad_models_are_refused(tmp_path, change, match):
    model = FakeStrut()
    change(model)
    travel = np.linspace(-1.0, 1.0, 5)
    q = model.pose(travel).rotation.as_quat()
    with pytest.raises(ValueError, match=match):
        write_recording(tmp_path / "x.rrd", model, travel, q, _errors(travel), "x")


def test_model_without_drawing_attributes_is_refused(tmp_path):
    class NoDrawing:
        def pose(self, travel):
            return FakeStrut().pose(travel)

    travel = np.linspace(-1.0, 1.0, 5)
    q = FakeStrut().pose(travel).rotation.as_quat()
    with pytest.raises(ValueError, match="LINKAGE"):
        write_recording(tmp_path / "x.rrd", NoDrawing(), travel, q, _errors(travel), "x")


def test_errors_off_the_samples_are_refused(tmp_path):
    travel = np.linspace(-1.0, 1.0, 5)
    q = FakeStrut().pose(travel).rotation.as_quat()
    with pytest.raises(ValueError, match="not at the travel samples"):
        write_recording(tmp_path / "x.rrd", FakeStrut(), travel, q, _errors(travel + 0.1), "x")
