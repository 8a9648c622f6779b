"""Reference data products: truth table, constant-angle / uniform travels, datapoint tables."""

import time

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from quatspline.errors import ConvergenceError
from quatspline.metrics import angle_between, successive_angles
from quatspline.suspension.sampling import (
    DATAPOINT_COLUMNS,
    TRUTH_COLUMNS,
    constant_angle_travel,
    continuous_quaternions,
    datapoints_table,
    truth_table,
    uniform_travel,
)

EXPECTED_TRUTH = (
    "travel_mm, qx, qy, qz, qw, wx_body, wy_body, wz_body, ax_body, ay_body, az_body, "
    "wx_space, wy_space, wz_space, ax_space, ay_space, az_space, wc_x, wc_y, wc_z, "
    "wc_vx, wc_vy, wc_vz, camber_deg, toe_deg"
).split(", ")


def test_truth_table_columns_and_content(any_model):
    model = any_model
    df = truth_table(model)
    assert list(df.columns) == EXPECTED_TRUTH == list(TRUTH_COLUMNS)
    assert len(df) == 500 and df.notna().all().all()
    np.testing.assert_array_equal(df.travel_mm, np.linspace(-80.0, 80.0, 500))
    q = df[["qx", "qy", "qz", "qw"]].to_numpy()
    st = model.state(df.travel_mm.to_numpy())
    # the table holds the model's rotations (sign aside): bit-level agreement
    assert np.max(angle_between(Rotation.from_quat(q), st.rotation)) <= 1e-16
    assert np.all(np.einsum("ij,ij->i", q[1:], q[:-1]) > 0)  # continuous sign
    assert q[np.argmin(np.abs(df.travel_mm)), 3] >= 0
    np.testing.assert_array_equal(df[["wx_body", "wy_body", "wz_body"]], st.omega_body)
    np.testing.assert_array_equal(df[["ax_space", "ay_space", "az_space"]], st.alpha_space)
    np.testing.assert_array_equal(df[["wc_x", "wc_y", "wc_z"]], st.wheel_center)
    np.testing.assert_array_equal(df[["wc_vx", "wc_vy", "wc_vz"]], st.wheel_center_velocity)
    np.testing.assert_array_equal(df.camber_deg, st.camber_deg)
    assert df.attrs["geometry"] == model.geometry.name and "Chrono" in df.attrs["source"]


def test_truth_table_fast(hmmwv):
    t0 = time.perf_counter()
    truth_table(hmmwv, n_samples=500)
    # "well under a second"; measured ~0.01 s
    assert time.perf_counter() - t0 < 0.5


def test_truth_table_configurable(hmmwv):
    df = truth_table(hmmwv, travel_range=(-10.0, 30.0), n_samples=7)
    np.testing.assert_array_equal(df.travel_mm, np.linspace(-10.0, 30.0, 7))


def test_continuous_quaternions_fixes_signs():
    rot = Rotation.from_rotvec(np.outer(np.linspace(-3.0, 3.0, 41), [0.3, -0.2, 1.1]))
    q = rot.as_quat()
    flipped = q * np.where(np.arange(41) % 3 == 0, -1.0, 1.0)[:, None]
    travel = np.linspace(-5.0, 5.0, 41)
    out = continuous_quaternions(travel, Rotation.from_quat(flipped))
    assert np.all(np.einsum("ij,ij->i", out[1:], out[:-1]) > 0)
    assert out[20, 3] >= 0
    # rotation angle 3 * |axis| = 3.5 rad > pi at the ends: qw < 0 there on the continuous branch
    assert out[0, 3] < 0 and out[-1, 3] < 0


@pytest.mark.parametrize("n", [33, 49, 98])
def test_constant_angle_spacing_hits_1e_12(any_model, n):
    model = any_model
    t = constant_angle_travel(model, n)
    assert t.shape == (n,) and t[0] == -80.0 and t[-1] == 80.0
    assert np.all(np.diff(t) > 0)
    phi = successive_angles(model.pose(t).rotation)
    # the paper's/issue's 1e-12 relative; measured ~1e-14 (float64 quaternion floor)
    assert np.max(np.abs(phi / phi.mean() - 1.0)) <= 1e-12
    # and it really is non-uniform in travel (ratio of spacings ~1.6 on HMMWV)
    assert np.diff(t).max() / np.diff(t).min() > 1.2


def test_constant_angle_other_range_and_two_points(hmmwv):
    t = constant_angle_travel(hmmwv, 17, travel_range=(-20.0, 60.0))
    phi = successive_angles(hmmwv.pose(t).rotation)
    assert t[0] == -20.0 and t[-1] == 60.0
    assert np.max(np.abs(phi / phi.mean() - 1.0)) <= 1e-12  # as above
    np.testing.assert_array_equal(constant_angle_travel(hmmwv, 2), [-80.0, 80.0])


def test_constant_angle_unreachable_tolerance_raises(hmmwv):
    # 1e-18 is below the rounding floor of a 1e-3 rad angle: must not pretend success
    with pytest.raises(ConvergenceError, match=r"spread .* > rtol 1e-18") as exc:
        constant_angle_travel(hmmwv, 9, rtol=1e-18, max_iter=3)
    assert exc.value.iterations == 3 and exc.value.residual > 1e-18
    assert len(exc.value.history) == 4


def test_uniform_travel():
    np.testing.assert_array_equal(uniform_travel(5), [-80.0, -40.0, 0.0, 40.0, 80.0])
    np.testing.assert_array_equal(uniform_travel(3, (0.0, 10.0)), [0.0, 5.0, 10.0])


def test_datapoints_table(hmmwv):
    t = constant_angle_travel(hmmwv, 33)
    df = datapoints_table(hmmwv, t)
    assert list(df.columns[:6]) == ["travel_mm", "qx", "qy", "qz", "qw", "angle_to_next_rad"]
    assert list(df.columns) == list(DATAPOINT_COLUMNS)
    assert set(TRUTH_COLUMNS) <= set(df.columns)
    assert np.isnan(df.angle_to_next_rad.iloc[-1])
    phi = df.angle_to_next_rad.to_numpy()[:-1]
    np.testing.assert_array_equal(phi, successive_angles(hmmwv.pose(t).rotation))
    # exact body rate at the ends, for a clamped spline boundary
    np.testing.assert_array_equal(
        df[["wx_body", "wy_body", "wz_body"]].to_numpy()[[0, -1]],
        hmmwv.angular_velocity(t[[0, -1]]),
    )
    df_u = datapoints_table(hmmwv, uniform_travel(49))
    assert len(df_u) == 49 and np.ptp(df_u.angle_to_next_rad.iloc[:-1]) > 1e-4


@pytest.mark.parametrize(
    ("call", "match"),
    [
        (lambda m: truth_table(m, travel_range=(-80.0, 700.0)), r"travel 700\.0 mm is outside"),
        (lambda m: truth_table(m, travel_range=(10.0, -10.0)), r"min < max"),
        (lambda m: truth_table(m, travel_range=(0.0, np.nan)), r"finite"),
        (lambda m: truth_table(m, travel_range=5.0), r"two numbers"),
        (lambda m: truth_table(m, n_samples=1), r"n_samples must be an integer >= 2, got 1"),
        (lambda m: truth_table(m, n_samples=10.0), r"n_samples must be an integer >= 2"),
        (lambda m: constant_angle_travel(m, 1), r"n must be an integer >= 2, got 1"),
        (lambda m: constant_angle_travel(m, 9, rtol=0.0), r"rtol must be a positive number"),
        (lambda m: constant_angle_travel(m, 9, (-300.0, 0.0)), r"outside the reachable range"),
        (lambda m: uniform_travel(0), r"n must be an integer >= 2, got 0"),
        (lambda m: datapoints_table(m, [0.0, 1.0, 1.0]), r"strictly increasing; travel\[2\]"),
        (lambda m: datapoints_table(m, [0.0]), r"at least 2 values"),
        (lambda m: datapoints_table(m, [0.0, np.nan]), r"travel must be finite"),
    ],
)
def test_bad_arguments_raise_named_value_error(hmmwv, call, match):
    with pytest.raises(ValueError, match=match):
        call(hmmwv)
