"""The swing of a fitted curve: how far it wanders from the shortest arcs between its data."""

import warnings

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation, Slerp

from quatspline import ConvergenceError, CurveWarning, QuaternionBSpline, angle_between
from quatspline.basis.segment import swing_bounds
from quatspline.metrics import SWING_SAMPLES, arc_distance
from quatspline.study.studies.robustness import synthetic_path


@given(seed=st.integers(0, 10**6))
def test_arc_distance_is_the_distance_to_the_nearest_arc_point(seed):
    p, r, q = Rotation.random(3, random_state=seed)
    arc = Slerp([0.0, 1.0], Rotation.concatenate([p, r]))(np.linspace(0.0, 1.0, 4001))
    brute = float(np.min(angle_between(q, arc)))
    got = float(arc_distance(q.as_quat(), p.as_quat(), r.as_quat()))
    # 4001 slerp samples of an arc <= pi: the nearest sample is <= pi/8000 rad off.
    assert got <= brute + 1e-12
    assert brute - got <= np.pi / 8000
    assert float(arc_distance(-q.as_quat(), p.as_quat(), -r.as_quat())) == pytest.approx(got)


def test_arc_distance_of_a_point_on_the_arc_is_zero():
    p, r = Rotation.random(2, random_state=7)
    mid = Slerp([0.0, 1.0], Rotation.concatenate([p, r]))([0.3])
    assert arc_distance(mid.as_quat()[0], p.as_quat(), r.as_quat()) < 1e-7


def _curve(s):
    return lambda tq: s(tq).as_quat()


def _sampled_swing(t, data, curve, samples):
    """Largest arc distance at ``samples - 1`` evenly spaced interior points per interval."""
    u = np.arange(1, samples) / samples
    tq = t[:-1, None] + u[None, :] * np.diff(t)[:, None]
    q = curve(tq.ravel()).reshape(t.size - 1, samples - 1, 4)
    return float(np.max(arc_distance(q, data[:-1, None, :], data[1:, None, :])))


def test_refined_swing_finds_the_peak_the_samples_miss():
    # The hypothesis-found curve whose 16 samples are 5.6 % below the dense maximum.
    t, r = synthetic_path(5, 1.5, 5.0, 0)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", CurveWarning)
        s = QuaternionBSpline(t, r, boundary="not-a-knot")
    coarse = _sampled_swing(t, s._data, _curve(s), SWING_SAMPLES)
    # Its peak is a kink in interval 3 (slopes ~6 rad per unit of the interval on both
    # sides): 200 000 samples there are within ~3e-5 rad of it, and never above.
    u = np.linspace(0.0, 1.0, 200_001)
    q = s(t[3] + u * (t[4] - t[3])).as_quat()
    fine = float(np.max(arc_distance(q, s._data[3], s._data[4])))
    assert fine - coarse > 0.05 * fine
    assert s._swing[1] == 3
    assert fine - 1e-4 <= s.max_swing <= fine + 1e-5


@given(
    n=st.integers(3, 12),
    seed=st.integers(0, 10**6),
    step=st.floats(0.05, 1.5),
    ratio=st.floats(1.0, 5.0),
    boundary=st.sampled_from(["paper", "natural", "not-a-knot"]),
)
def test_max_swing_matches_a_dense_sampling(n, seed, step, ratio, boundary):
    if boundary == "not-a-knot" and n < 4:
        n = 4
    t, r = synthetic_path(n, step, ratio, seed)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", CurveWarning)
        try:
            s = QuaternionBSpline(t, r, boundary=boundary)
        except ConvergenceError:
            return
    coarse = _sampled_swing(t, s._data, _curve(s), SWING_SAMPLES)
    dense = _sampled_swing(t, s._data, _curve(s), 32 * SWING_SAMPLES)
    # Refining only adds points: never below its own samples. The dense samples miss a
    # peak by ~1/1000 of what 16 samples miss (quadratic in the spacing; the 16 alone
    # were measured 5.6 % low), so 0.1 % tests the refinement, from both sides.
    assert s.max_swing >= coarse
    assert abs(dense - s.max_swing) <= 1e-3 * dense + 1e-12
    assert s.max_swing <= float(np.max(swing_bounds(s._coeffs, s._links))) + 1e-12


def test_a_curve_that_swings_warns_and_names_the_interval():
    # 15 degree steps on alternating knots of ratio 100 (33 points): it converges,
    # but every C2 interpolant oscillates on such knots.
    t, r = synthetic_path(33, np.deg2rad(15.0), 100.0, 0)
    with pytest.warns(CurveWarning, match=r"swings .* between data points \d+ and \d+") as rec:
        s = QuaternionBSpline(t, r)
    assert s.max_swing > np.radians(90.0)
    assert f"{np.degrees(s.max_swing):.0f} degrees" in str(rec[0].message)


def test_a_tame_suspension_table_does_not_warn():
    from quatspline.suspension import DoubleWishbone, constant_angle_travel, load_geometry

    model = DoubleWishbone(load_geometry("configs/suspension/hmmwv_front.yaml"))
    travel = constant_angle_travel(model, 33, (-80.0, 80.0))
    with warnings.catch_warnings():
        warnings.simplefilter("error", CurveWarning)
        s = QuaternionBSpline(travel, model.pose(travel).rotation)
    steps = angle_between(s(travel[:-1]), s(travel[1:]))
    # The curve bows off the chord by about 1 % of the 0.21 degree step here.
    assert 0.0 < s.max_swing < 0.05 * float(np.max(steps))


@pytest.mark.parametrize(("step_deg", "ratio", "seed"), [(15, 100, 0), (45, 100, 0), (170, 10, 1)])
def test_no_tame_curve_is_refused_naming_the_spacing_ratio(step_deg, ratio, seed):
    t, r = synthetic_path(12, np.deg2rad(step_deg), float(ratio), seed)
    with pytest.raises(ConvergenceError, match=f"knot spacing ratio {ratio:g} ") as info:
        QuaternionBSpline(t, r)
    err = info.value
    assert "links reached" in str(err) and len(str(err)) < 600
    assert err.stages[0].startswith("shortest-arc Newton") and len(err.stages) >= 3


def test_path_following_that_creeps_gives_up_early():
    # 90 degree steps at ratio 100: the branch from the trivial curve folds near
    # lambda = 0.05; path following stops after about a quarter of its budget.
    from quatspline.fit import free_links

    t, r = synthetic_path(12, np.deg2rad(90.0), 100.0, 1)
    with pytest.raises(ConvergenceError) as info:
        QuaternionBSpline(t, r)
    creep = [s for s in info.value.stages if "creeps" in s]
    assert creep, info.value.stages
    used = int(creep[0].split(" after ")[1].split(" of ")[0])
    assert used < 0.5 * 10 * 50  # the corrector budget is 10 max_iter
    assert free_links.CREEP_AFTER * 500 <= used


@given(seed=st.integers(0, 10**6))
def test_the_float_arc_distance_is_the_array_one(seed):
    from quatspline.metrics import arc_distance_point

    q, p, r = Rotation.random(3, random_state=seed).as_quat()
    assert arc_distance_point(q, p, r) == pytest.approx(float(arc_distance(q, p, r)), abs=1e-15)


def test_the_fit_time_swing_check_agrees_with_max_swing():
    t, r = synthetic_path(33, np.deg2rad(15.0), 100.0, 0)
    with pytest.warns(CurveWarning):
        s = QuaternionBSpline(t, r)
    every = list(range(len(t) - 1))
    swing, interval = s._swing_of(every)
    assert (swing, interval) == pytest.approx(s._swing, abs=1e-15)
    # Checking against a limit refines the peaks near or above it, as max_swing does ...
    assert s._swing_of(every, 0.5 * s.max_swing) == pytest.approx(s._swing, abs=1e-15)
    # ... and far below it keeps the samples' maximum (no refinement needed to decide).
    coarse = _sampled_swing(t, s._data, _curve(s), SWING_SAMPLES)
    assert s._swing_of(every, 10.0 * s.max_swing)[0] == pytest.approx(coarse, abs=1e-15)
    assert coarse < s.max_swing
