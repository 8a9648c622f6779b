"""Camber and toe: sign conventions and plausible HMMWV curves."""

import numpy as np
from scipy.spatial.transform import Rotation

TRAVEL = np.linspace(-80.0, 80.0, 161)


def test_zero_static_camber_and_toe(any_model):
    model = any_model
    # spin axis +y at design (no spindle-axis point in the sources): 0 deg to rounding
    assert abs(model.camber_deg(0.0)) <= 1e-12 and abs(model.toe_deg(0.0)) <= 1e-12


def test_sign_conventions(hmmwv):
    # left wheel: rotating about +x by -a moves the top of the wheel outboard (+y):
    # positive camber; rotating about +z by -a points its front inboard (toe-in): positive toe
    a = np.deg2rad(2.0)
    top = Rotation.from_rotvec([-a, 0.0, 0.0]).apply([0.0, 0.0, 1.0])
    front = Rotation.from_rotvec([0.0, 0.0, -a]).apply([1.0, 0.0, 0.0])
    assert top[1] > 0 and front[1] < 0
    tilt = Rotation.from_rotvec([-a, 0.0, 0.0]).as_matrix()[None]
    steer = Rotation.from_rotvec([0.0, 0.0, -a]).as_matrix()[None]
    camber, toe = hmmwv._alignment(tilt)
    np.testing.assert_allclose([camber[0], toe[0]], [2.0, 0.0], atol=1e-12)
    camber, toe = hmmwv._alignment(steer)
    np.testing.assert_allclose([camber[0], toe[0]], [0.0, 2.0], atol=1e-12)


def test_hmmwv_camber_curve_plausible(hmmwv):
    camber = hmmwv.camber_deg(TRAVEL)
    # short-long-arm: camber goes negative (top inward) in bump, positive in rebound,
    # several degrees over +-80 mm (measured 3.63 deg: -2.54 .. +1.09)
    assert camber[-1] < -2.0 and camber[0] > 0.5
    assert 3.0 < camber.max() - camber.min() < 6.0
    assert np.all(np.diff(camber) < 0)
    toe = hmmwv.toe_deg(TRAVEL)
    # fixed rack: some bump steer, but well under a degree (measured -0.26 .. +0.71)
    assert 0.2 < np.ptp(toe) < 2.0


def test_alignment_matches_state(any_model):
    model = any_model
    st = model.state(TRAVEL)
    np.testing.assert_array_equal(st.camber_deg, model.camber_deg(TRAVEL))
    np.testing.assert_array_equal(st.toe_deg, model.toe_deg(TRAVEL))
    axis = st.rotation.apply(np.array(model.geometry.spin_axis))
    # same formula from the float64 rotation: agree to ~1e-14 deg
    np.testing.assert_allclose(
        st.camber_deg, np.degrees(np.arcsin(-axis[:, 2])), rtol=0, atol=1e-12
    )
