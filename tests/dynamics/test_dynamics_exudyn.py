"""The reduced corner against Exudyn's full dynamics: the difference scales with the arm mass.

A short run (30 ms, 150 steps of 2e-4 s, the bump from t = 0, the wheel up
~30 mm). The reduced model is the massless-arm limit, so the largest travel
difference must fall nearly in proportion to the arm mass between 1 % and
0.1 % of the corner mass (ratio accepted 4..12 for the factor 10: what is
left at zero arm mass is the engines' own discretisation, generalized-alpha
at this step being second order), and stay small against the travel itself
(< 0.5 % of it at 1 %).
"""

import numpy as np
import pytest
from dynamics_cases import GEOMETRIES, corner, parameters

from quatspline.dynamics import HalfSineBump, compare, simulate

pytest.importorskip("exudyn")

from quatspline.engines.exudyn_dynamics import ExudynCornerDynamics, massless_limit  # noqa: E402


@pytest.mark.parametrize("geometry", GEOMETRIES)
def test_exudyn_against_the_reduced_model_scales_with_the_arm_mass(geometry):
    road, duration, dt = HalfSineBump(start=0.0), 0.03, 2e-4
    reduced = corner(geometry)
    ref = simulate(reduced, road, duration, dt)
    m = parameters(geometry).mass
    masses = (1e-2 * m, 1e-3 * m)
    err = []
    for arm_mass in masses:
        run = ExudynCornerDynamics(parameters(geometry), reduced.free_length, arm_mass).simulate(
            road, duration, dt
        )
        assert run.time.shape == ref.time.shape and run.kinematics == "exudyn"
        err.append(compare(run, ref))
    travel = [e["max_travel_err_mm"] for e in err]
    assert 4.0 < travel[0] / travel[1] < 12.0
    assert travel[0] < 5e-3 * np.abs(ref.travel).max()
    assert err[0]["max_angle_err_rad"] > err[1]["max_angle_err_rad"]
    assert abs(massless_limit(masses, travel)) < travel[1]


def test_massless_limit_is_the_linear_extrapolation():
    assert massless_limit((2.0, 1.0), (5.0, 3.0)) == pytest.approx(1.0)
    with pytest.raises(ValueError, match="arm_mass"):
        ExudynCornerDynamics(parameters("hmmwv_front"), 0.5, 0.0)
