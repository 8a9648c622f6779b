"""The maps recording: the corner along a path over the rectangle, read back from the .rrd."""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from quatspline.study.config import geometry_path
from quatspline.study.recordings.maps import PATH_TIMELINE, map_path, write_map_recording
from quatspline.surface import QuaternionSurface
from quatspline.suspension import load_model

CONFIG = {"geometry_dir": "configs/suspension"}


def _read(path, entity):
    from rerun.chunk import RrdReader

    times, rows = [], []
    for chunk in RrdReader(path).stream().to_chunks():
        if str(chunk.entity_path) != entity or chunk.is_static:
            continue
        batch = chunk.to_record_batch()
        names = batch.schema.names
        times.append(batch.column(names.index(PATH_TIMELINE)).to_numpy())
        col = next(n for n in names if n.endswith(("Transform3D:quaternion", "Scalars:scalars")))
        rows.append(np.array([r[0] for r in batch.column(names.index(col)).to_pylist()]))
    order = np.argsort(np.concatenate(times), kind="stable")
    return np.concatenate(times)[order], np.concatenate(rows)[order]


def test_the_path_covers_the_rectangle_without_jumps():
    t, r = map_path((-80, 80), (-60, 60), racks=5, step_mm=1.0)
    assert (t.min(), t.max(), r.min(), r.max()) == (-80, 80, -60, 60)
    assert np.hypot(np.diff(t), np.diff(r)).max() <= 1.0 + 1e-12
    assert set(np.round(r[np.abs(np.diff(t, append=t[-1])) > 0], 9)) == {-60, -30, 0, 30, 60}
    with pytest.raises(ValueError, match="increasing ranges"):
        map_path((80, -80), (-60, 60))


def test_the_recording_holds_the_exact_frames_and_the_errors(tmp_path):
    from pathlib import Path

    from rerun.chunk import RrdReader

    from quatspline import angle_between

    repo = Path(__file__).resolve().parents[2]
    model = load_model(repo / geometry_path(CONFIG, "sedan"))
    t, r = np.linspace(-80, 80, 9), np.linspace(-60, 60, 5)
    tt, rr = np.meshgrid(t, r, indexing="ij")
    surface = QuaternionSurface(t, r, model.pose(tt.ravel(), rr.ravel()).rotation)
    pt, pr = map_path((-80, 80), (-60, 60), racks=3, step_mm=4.0)
    got = surface(pt, pr)
    out = tmp_path / "m.rrd"
    write_map_recording(out, model, pt, pr, {"surface not-a-knot": got}, "test map",
                        geometry="sedan", grid="9x5", racks=3)  # fmt: skip
    assert RrdReader(out).blueprints()
    idx, q = _read(out, "/world/upright/exact")
    assert np.array_equal(idx, np.arange(pt.size))
    exact = model.pose(pt, pr).rotation
    np.testing.assert_allclose(np.abs(np.sum(q * exact.as_quat(), axis=1)), 1.0, atol=1e-6)
    idx, q = _read(out, "/world/upright/interpolated")
    assert angle_between(Rotation.from_quat(q), got).max() < 1e-6  # stored as float32
    _, e = _read(out, "/log10_error/surface_not-a-knot")
    want = np.log10(np.maximum(angle_between(exact, got), 1e-16))
    np.testing.assert_allclose(e, want, atol=1e-9)
