"""QuaternionSurface: interpolation, C2 in both variables, exact derivatives, bad input."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from quatspline import QuaternionBSpline, angle_between
from quatspline.surface import QuaternionSurface

ORDERS = [(1, 0), (0, 1), (2, 0), (1, 1), (0, 2)]


def _grid(n, rng, span):
    steps = rng.uniform(0.4, 1.6, n - 1)
    return np.concatenate([[0.0], np.cumsum(steps)]) * span / steps.sum() - span / 2


def _field(t, r, seed):
    """A smooth rotation field (rotation vector quadratic in t and r, up to ~0.6 rad)."""
    rng = np.random.default_rng(seed)
    a, b, c, d, e, f = (rng.normal(size=3) * s for s in (0.2, 0.004, 0.005, 4e-5, 2e-5, 3e-5))
    tt, rr = np.broadcast_arrays(np.asarray(t, float)[..., None], np.asarray(r, float)[..., None])
    v = a + b * tt + c * rr + d * tt * rr + e * tt**2 + f * rr**2
    return Rotation.from_rotvec(v.reshape(-1, 3))


def _surface(nt, nr, seed, boundary=("not-a-knot", "not-a-knot")):
    rng = np.random.default_rng(seed)
    t, r = _grid(nt, rng, 160.0), _grid(nr, rng, 120.0)
    tt, rr = np.meshgrid(t, r, indexing="ij")
    return QuaternionSurface(t, r, _field(tt.ravel(), rr.ravel(), seed), boundary=boundary)


@settings(max_examples=20, deadline=None)
@given(
    nt=st.integers(4, 12),
    nr=st.integers(4, 9),
    seed=st.integers(0, 10**6),
    boundary=st.sampled_from(
        [("not-a-knot", "not-a-knot"), ("natural", "natural"), ("paper", "paper"),
         ("natural", "not-a-knot")]
    ),  # fmt: skip
)
def test_interpolates_every_node(nt, nr, seed, boundary):
    s = _surface(nt, nr, seed, boundary)
    tt, rr = np.meshgrid(s.travel, s.rack, indexing="ij")
    exact = _field(tt.ravel(), rr.ravel(), seed)
    assert angle_between(s(tt.ravel(), rr.ravel()), exact).max() <= 1e-12
    assert s.residual <= 1e-12


@pytest.mark.parametrize("frame", ["body", "space"])
@pytest.mark.parametrize("order", ORDERS)
def test_derivatives_match_central_differences(order, frame):
    s = _surface(9, 7, seed=3)
    rng = np.random.default_rng(1)
    t = rng.uniform(s.travel[0] + 1, s.travel[-1] - 1, 25)
    r = rng.uniform(s.rack[0] + 1, s.rack[-1] - 1, 25)
    h = 1e-3
    got = s(t, r, order, frame)
    if order in ((1, 0), (0, 1)):
        dt, dr = (h, 0.0) if order == (1, 0) else (0.0, h)
        a, b = s(t + dt, r + dr), s(t - dt, r - dr)
        # body: R^-1 dR; space: dR R^-1
        rel = (b.inv() * a) if frame == "body" else (a * b.inv())
        want = rel.as_rotvec() / (2 * h)
        tol = 1e-11  # rounding eps/h of relative rotations plus h^2 truncation
    else:
        rate = {(2, 0): (1, 0), (1, 1): (1, 0), (0, 2): (0, 1)}[order]
        dt, dr = (h, 0.0) if order == (2, 0) else (0.0, h)
        want = (s(t + dt, r + dr, rate, frame) - s(t - dt, r - dr, rate, frame)) / (2 * h)
        tol = 1e-11
    np.testing.assert_allclose(got, want, rtol=0, atol=tol)
    assert np.abs(got).max() > 1e3 * tol  # not 0 = 0


@pytest.mark.parametrize("frame", ["body", "space"])
def test_mixed_derivatives_do_not_commute(frame):
    s = _surface(9, 7, seed=5)
    t, r = np.array([-30.0, 12.0, 55.0]), np.array([20.0, -41.0, 3.0])
    h = 1e-3
    d_r_dt = (s(t + h, r, (0, 1), frame) - s(t - h, r, (0, 1), frame)) / (2 * h)
    w_t, w_r = s(t, r, (1, 0), frame), s(t, r, (0, 1), frame)
    sign = 1.0 if frame == "body" else -1.0
    lhs = s(t, r, (1, 1), frame) - d_r_dt
    np.testing.assert_allclose(lhs, sign * np.cross(w_t, w_r), rtol=0, atol=1e-11)
    assert np.abs(np.cross(w_t, w_r)).max() > 1e-8


@pytest.mark.parametrize("order", [(1, 0), (2, 0), (0, 1), (0, 2), (1, 1)])
def test_c2_across_knot_lines(order):
    s = _surface(8, 6, seed=7)
    eps = 1e-9
    # across an interior travel knot line, and across an interior rack knot line
    for k in range(1, len(s.travel) - 1):
        t, r = s.travel[k], 0.3 * s.rack[1] + 0.7 * s.rack[2]
        a, b = s(t - eps, r, order), s(t + eps, r, order)
        assert np.abs(a - b).max() <= 1e-6 * max(1e-6, np.abs(a).max())
    for k in range(1, len(s.rack) - 1):
        t, r = 0.5 * (s.travel[2] + s.travel[3]), s.rack[k]
        a, b = s(t, r - eps, order), s(t, r + eps, order)
        assert np.abs(a - b).max() <= 1e-6 * max(1e-6, np.abs(a).max())


def test_reduces_to_the_curve_when_every_rack_line_is_the_same():
    t = np.array([-80.0, -50.0, -10.0, 0.0, 25.0, 70.0, 80.0])
    r = np.array([-60.0, -20.0, 15.0, 60.0])
    line = _field(t, np.zeros_like(t), 11)
    q = np.repeat(line.as_quat()[:, None, :], r.size, axis=1)
    s = QuaternionSurface(t, r, q)
    curve = QuaternionBSpline(t, line, boundary="not-a-knot")
    x = np.linspace(-80.0, 80.0, 41)
    for rq in (-60.0, -7.5, 33.0):
        assert angle_between(s(x, rq), curve(x)).max() <= 1e-13
        np.testing.assert_allclose(s(x, rq, (1, 0)), curve(x, 1), rtol=0, atol=1e-14)
        np.testing.assert_allclose(s(x, rq, (0, 1)), 0.0, atol=1e-14)


def test_scalar_queries_and_broadcasting():
    s = _surface(6, 5, seed=2)
    one = s(1.5, -2.0)
    assert isinstance(one, Rotation) and one.single
    assert s(1.5, -2.0, (1, 0)).shape == (3,)
    many = s(np.array([1.5, 2.0]), -2.0, (0, 1))
    assert many.shape == (2, 3)
    np.testing.assert_array_equal(many[0], s(1.5, -2.0, (0, 1)))


def test_clamped_travel_ends_take_the_rates():
    t = np.linspace(-80.0, 80.0, 9)
    r = np.linspace(-60.0, 60.0, 5)
    tt, rr = np.meshgrid(t, r, indexing="ij")
    rot = _field(tt.ravel(), rr.ravel(), 13)
    start = np.tile([1e-3, 0.0, 0.0], (r.size, 1))
    end = np.tile([0.0, -1e-3, 2e-4], (r.size, 1))
    s = QuaternionSurface(t, r, rot, boundary=("clamped", "natural"), start_rates=start,
                          end_rates=end)  # fmt: skip
    for b, rb in enumerate(r):
        np.testing.assert_allclose(s(t[0], rb, (1, 0)), start[b], atol=1e-12)
        np.testing.assert_allclose(s(t[-1], rb, (1, 0)), end[b], atol=1e-12)


@pytest.mark.parametrize(
    "change, match",
    [
        ({"travel": [0.0, 2.0, 1.0, 3.0, 4.0]}, "travel grid must be strictly increasing: index 2"),
        ({"rack": [0.0, 1.0, np.nan, 3.0]}, "rack grid has a non-finite value at index 2"),
        ({"rotations": np.zeros((5, 3, 4))}, r"shape \(nt, nr, 4\) = \(5, 4, 4\)"),
        ({"rack": [0.0, 1.0, 2.0]}, "rack grid needs at least 4 points"),
        ({"boundary": ("not-a-knot", "clamped")}, "rack boundary"),
        ({"boundary": "natural"}, "must be a pair"),
        ({"start_rates": np.zeros((4, 3))}, "apply only to a clamped travel boundary"),
    ],
)
def test_bad_input(change, match):
    t, r = np.arange(5.0), np.arange(4.0)
    q = np.tile([0.0, 0.0, 0.0, 1.0], (5, 4, 1))
    kw = {"travel": t, "rack": r, "rotations": q} | change
    with pytest.raises(ValueError, match=match):
        QuaternionSurface(**kw)


def test_nan_rotation_and_queries_outside():
    t, r = np.arange(5.0), np.arange(4.0)
    q = np.tile([0.0, 0.0, 0.0, 1.0], (5, 4, 1))
    q[3, 1, 0] = np.nan
    with pytest.raises(ValueError, match="travel index 3, rack index 1 is not finite"):
        QuaternionSurface(t, r, q)
    s = _surface(5, 4, seed=1)
    with pytest.raises(ValueError, match="rack query .* at index 1 is outside the grid"):
        s([0.0, 0.0], [0.0, 1e3])
    with pytest.raises(ValueError, match="order must be one of"):
        s(0.0, 0.0, (2, 1))


def test_data_needing_free_links_are_refused():
    t, r = np.arange(6.0), np.arange(4.0)
    q = Rotation.random(24, random_state=3)
    with pytest.raises(ValueError, match="line .*beyond the shortest arc"):
        QuaternionSurface(t, r, q, boundary=("natural", "natural"))


def test_the_float_path_of_one_query_equals_the_array_path():
    s = _surface(9, 6, seed=4)
    rng = np.random.default_rng(2)
    for t, r in zip(rng.uniform(s.travel[0], s.travel[-1], 30),
                    rng.uniform(s.rack[0], s.rack[-1], 30), strict=True):  # fmt: skip
        one = s(float(t), float(r))
        arr = s(np.array([t]), np.array([r]))
        assert one.single and abs((one.inv() * arr[0]).magnitude()) <= 1e-15
    assert angle_between(s(float(s.travel[-1]), float(s.rack[0])),
                         s(s.travel[-1:], s.rack[:1])[0]) <= 1e-15  # fmt: skip
    with pytest.raises(ValueError, match="travel query .* outside the grid"):
        s(float(s.travel[-1]) + 1.0, 0.0)


def test_save_and_load_evaluate_bit_identically(tmp_path):
    s = _surface(8, 5, seed=9, boundary=("natural", "paper"))
    path = tmp_path / "map.json"
    s.save(path, metadata={"geometry": "test"})
    back = QuaternionSurface.load(path)
    assert back.boundary == ("natural", "paper") and back.metadata == {"geometry": "test"}
    rng = np.random.default_rng(0)
    t = rng.uniform(s.travel[0], s.travel[-1], 50)
    r = rng.uniform(s.rack[0], s.rack[-1], 50)
    assert np.array_equal(back(t, r).as_quat(), s(t, r).as_quat())
    for order in ORDERS:
        assert np.array_equal(back(t, r, order), s(t, r, order))
    assert back(1.0, 2.0).as_quat().tolist() == s(1.0, 2.0).as_quat().tolist()
    assert back.residual == s.residual


def test_load_refuses_corrupt_or_newer_files(tmp_path):
    import json

    s = _surface(5, 4, seed=1)
    path = tmp_path / "map.json"
    s.save(path)
    doc = json.loads(path.read_text())
    for change, match in [
        ({"version": 2}, "version 2: this quatspline reads up to 1"),
        ({"format": "other"}, "format is not"),
        ({"state": {"controls": [[0.0]], "links": doc["state"]["links"]}}, "state.controls"),
    ]:
        bad = tmp_path / "bad.json"
        bad.write_text(json.dumps(doc | change))
        with pytest.raises(ValueError, match=match):
            QuaternionSurface.load(bad)
    bad.write_text(json.dumps({k: v for k, v in doc.items() if k != "rack"}))
    with pytest.raises(ValueError, match="misses or mistypes 'rack'"):
        QuaternionSurface.load(bad)
    bad.write_text("{not json")
    with pytest.raises(ValueError, match="not a JSON file"):
        QuaternionSurface.load(bad)


# Measured on bmw_e90_front, 17 x 9 nodes over +-80 mm x +-60 mm, 200 random points:
# wheel centre 3.5e-3 mm (not-a-knot) and 0.068 mm (paper/natural ends, worse at the edges);
# its travel and rack derivatives 1.5e-3 and 0.023. Bounds: twice those.
POSE_BOUNDS = {
    ("not-a-knot", "not-a-knot"): (7e-3, 3e-3),
    ("paper", "natural"): (0.14, 0.05),
}


@pytest.mark.parametrize("boundary", list(POSE_BOUNDS))
def test_pose_surface_on_the_steered_truth(boundary):
    from conftest_paths import load_bmw

    from quatspline.pose import PoseSurface

    m = load_bmw()
    t, r = np.linspace(-80.0, 80.0, 17), np.linspace(-60.0, 60.0, 9)
    tt, rr = np.meshgrid(t, r, indexing="ij")
    st = m.state(tt.ravel(), rr.ravel())
    ps = PoseSurface(t, r, st.rotation, st.wheel_center.reshape(t.size, r.size, 3), boundary)
    # at the nodes, the data (to rounding)
    np.testing.assert_allclose(ps.wheel_centre(tt.ravel(), rr.ravel()), st.wheel_center,
                               rtol=0, atol=1e-9)  # fmt: skip
    # the orientation is the QuaternionSurface of the same data
    x = np.random.default_rng(0).uniform([-80.0, -60.0], [80.0, 60.0], (200, 2))
    same = QuaternionSurface(t, r, st.rotation, boundary)
    rot, wc = ps.pose(x[:, 0], x[:, 1])
    assert np.array_equal(rot.as_quat(), same(x[:, 0], x[:, 1]).as_quat())
    # between the nodes, close to the exact truth and its partials
    exact = m.state(x[:, 0], x[:, 1])
    pos_bound, rate_bound = POSE_BOUNDS[boundary]
    assert np.abs(wc - exact.wheel_center).max() < pos_bound
    _, _, c_t, c_r = ps.velocity(x[:, 0], x[:, 1])
    assert np.abs(c_t - exact.wheel_center_velocity).max() < rate_bound
    assert np.abs(c_r - exact.wheel_center_rack_velocity).max() < rate_bound
    with pytest.raises(ValueError, match=r"wheel_centres must be finite with shape"):
        PoseSurface(t, r, st.rotation, np.zeros((t.size, r.size, 2)), boundary)


@settings(max_examples=15, deadline=None)
@given(
    nt=st.integers(4, 14),
    nr=st.integers(4, 9),
    seed=st.integers(0, 10**6),
    boundary=st.sampled_from([("not-a-knot", "not-a-knot"), ("paper", "natural")]),
)
def test_the_fast_table_equals_the_jets(nt, nr, seed, boundary):
    # The fast rotations (quatspline.basis.surface_table) against the reference
    # formula on jets, at random pairs, on knot lines and at the corners. The two
    # round differently (tangent half-angles against power series) over a product
    # of seven rotations: 4e-15 rad is about 20 eps; measured at most 9e-16.
    s = _surface(nt, nr, seed, boundary)
    rng = np.random.default_rng(seed)
    t = np.concatenate([rng.uniform(s.travel[0], s.travel[-1], 300), s.travel,
                        np.full(nr, s.travel[-1])])  # fmt: skip
    r = np.concatenate([rng.uniform(s.rack[0], s.rack[-1], 300), np.resize(s.rack, nt), s.rack])
    ref = s._jets(t, r, 1)[0]
    ref /= np.linalg.norm(ref, axis=1)[:, None]
    assert angle_between(s(t, r), Rotation.from_quat(ref)).max() <= 4e-15
    one = np.array([s(float(a), float(b)).as_quat() for a, b in zip(t[:40], r[:40], strict=True)])
    assert angle_between(Rotation.from_quat(one), Rotation.from_quat(ref[:40])).max() <= 4e-15
