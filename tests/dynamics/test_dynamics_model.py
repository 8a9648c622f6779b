"""The corner's equation and its integration: M', energy, sources, parameters, step halving.

Tolerances are stated at each test with their reason.
"""

import dataclasses

import numpy as np
import pytest
import yaml
from dynamics_cases import GEOMETRIES, REPO, corner, exact, parameters, table
from hypothesis import given, settings
from hypothesis import strategies as st

from quatspline.dynamics import (
    ROADS,
    CornerDynamics,
    HalfSineBump,
    ReferenceKinematics,
    compare,
    effect_halving,
    parameters_from_mapping,
    simulate,
    step_halving,
)


@settings(max_examples=25, deadline=None)
@given(s=st.floats(-90.0, 90.0), geometry=st.sampled_from(GEOMETRIES))
def test_mass_derivative_by_central_differences(s, geometry):
    # h = 1e-6 m (1e-3 mm): truncation h^2 M''' / 6 and rounding eps M / h, both
    # ~1e-9 of M' here (M' ~ 10 kg/m, M ~ 80 kg).
    c = corner(geometry)
    x, h = 1e-3 * s, 1e-6
    fd = (c.terms(0, x + h, 0).mass - c.terms(0, x - h, 0).mass) / (2 * h)
    got = c.terms(0, x, 0).dmass
    assert abs(fd - got) <= 1e-6 * max(abs(got), 1.0)


@pytest.mark.parametrize("geometry", GEOMETRIES)
def test_design_pose_is_the_static_equilibrium(geometry):
    # The free length is solved for it: the residual force is rounding of ~1e4 N.
    t = corner(geometry).terms(0.0, 0.0, 0.0)
    assert abs(t.force) < 1e-9 * 1e4
    assert t.tyre == pytest.approx(parameters(geometry).static_tyre_load, rel=1e-15)


@pytest.mark.parametrize("geometry", GEOMETRIES)
def test_energy_drifts_at_the_integrators_order(geometry):
    # No damping, flat road, tyre in contact throughout (a 0.2 m/s push): the
    # total energy is conserved by the equation, so its drift is RK4's: on a
    # near-harmonic oscillator its amplitude error per step is (w dt)^6 / 144,
    # i.e. O(dt^5) over a fixed time, and a generic term O(dt^4): halving the
    # step divides the drift by 16..32 (accepted 12..40), and it is small.
    p = dataclasses.replace(parameters(geometry), damping=0.0)
    c = CornerDynamics(p, exact(geometry), corner(geometry).free_length)
    drift = []
    for dt in (2e-3, 1e-3):
        run = simulate(c, lambda t: 0.0, 0.2, dt, v0=0.2)
        assert run.tyre_force.min() > 0.0
        states = zip(1e-3 * run.travel, 1e-3 * run.velocity, strict=True)
        e = np.array([c.energy(x, v) for x, v in states])
        drift.append(np.max(np.abs(e - e[0])) / e[0])
    assert drift[0] < 1e-5
    assert 12.0 < drift[0] / drift[1] < 40.0


def test_exact_and_table_models_agree_to_round_off_on_the_same_source():
    # The "table" slot filled by the exact kinematics of the vectorised model
    # (ReferenceKinematics): the same equation and integrator, kinematics equal
    # to ~1e-12 relative, so the runs agree to rounding: 1e-9 mm of travel,
    # 1e-12 rad, 1e-6 N on a 1e4 N spring force, over 30 steps of the bump.
    c_ref = corner("hmmwv_front", ReferenceKinematics(exact("hmmwv_front").model))
    road = HalfSineBump(start=0.0)
    a = simulate(corner("hmmwv_front"), road, 0.006, 2e-4)
    b = simulate(c_ref, road, 0.006, 2e-4)
    err = compare(b, a)
    assert err["max_travel_err_mm"] < 1e-9
    assert err["max_angle_err_rad"] < 1e-12
    assert err["max_spring_force_err_N"] < 1e-6
    assert a.road.max() > 1.0 and a.travel.max() > 1e-3  # the bump has started


def test_integration_error_is_far_below_the_tables_effect():
    # Step halving at the study's step (2e-4 s) on the bump. Each run's own RK4
    # error (~1e-4 mm here: the road's kinks and the tyre's lift-off lower the
    # order) is common to the exact and the table run and cancels from their
    # difference; what is left, the change of the difference under halving,
    # must be 100 times below the difference a 33-point table makes.
    road = ROADS["bump"]
    own = step_halving(corner("hmmwv_front"), road, 0.12, 2e-4)
    out = effect_halving(corner("hmmwv_front", table("hmmwv_front")), corner("hmmwv_front"),
                         road, 0.12, 2e-4)  # fmt: skip
    for key in ("max_travel_err_mm", "max_angle_err_rad", "max_spring_force_err_N"):
        assert out["change"][key] < 1e-2 * out["effect"][key], key
        assert out["change"][key] < 1e-2 * own[key], key  # the cancellation is real
    assert own["coarse"].travel.max() > 30.0  # the bump went through


def test_outputs_of_a_run():
    run = simulate(corner("bmw_e90_front", table("bmw_e90_front")), ROADS["sweep"], 0.01, 2e-4)
    n = 51
    assert run.time.shape == run.travel.shape == run.spring_force.shape == (n,)
    assert run.wheel_centre.shape == (n, 3) and run.quaternion.shape == (n, 4)
    assert len(run.rotation) == n and run.kinematics == "table:uniform-n33"
    assert run.seconds_per_simulated_second > 0
    np.testing.assert_allclose(run.wheel_centre[:, 2] - run.wheel_centre[0, 2], run.travel,
                               atol=1e-6)  # fmt: skip


def test_leaving_the_tables_range_names_the_time():
    narrow = table("hmmwv_front", 9, -20.0, 20.0)
    with pytest.raises(ValueError, match=r"travel 2\d\.\d+ mm at t = 0\.0\d+ s leaves"):
        simulate(corner("hmmwv_front", narrow), ROADS["bump"], 0.1, 2e-4)


def _data(geometry="hmmwv_front"):
    return yaml.safe_load((REPO / "configs" / "dynamics" / f"{geometry}.yaml").read_text())


@pytest.mark.parametrize(
    ("edit", "key"),
    [
        (lambda d: d["body"].update(mass_kg=-1.0), "body.mass_kg"),
        (
            lambda d: d["body"].update(inertia_kg_m2=[[1, 0, 0], [0, -1, 0], [0, 0, 1]]),
            "body.inertia_kg_m2",
        ),  # fmt: skip
        (
            lambda d: d["body"].update(inertia_kg_m2=[[1, 2, 0], [2, 1, 0], [0, 0, 1]]),
            "body.inertia_kg_m2",
        ),  # fmt: skip
        (
            lambda d: d["body"].update(inertia_kg_m2=[[1, 0.5, 0], [0, 1, 0], [0, 0, 1]]),
            "body.inertia_kg_m2",
        ),  # fmt: skip
        (
            lambda d: d["spring"].update(upright_point=d["spring"]["chassis_point_mm"]),
            "spring.chassis_point_mm",
        ),  # fmt: skip
        (lambda d: d["spring"].update(rate_N_per_mm=0.0), "spring.rate_N_per_mm"),
        (lambda d: d["spring"].update(damping_N_s_per_mm=-1.0), "spring.damping_N_s_per_mm"),
        (lambda d: d["tyre"].update(rate_N_per_mm="stiff"), "tyre.rate_N_per_mm"),
        (lambda d: d["tyre"].update(pressure_bar=2.4), "tyre.pressure_bar"),
        (lambda d: d.update(wheelbase_mm=2700), "wheelbase_mm"),
        (lambda d: d["body"].pop("mass_kg"), "body.mass_kg"),
    ],
)
def test_bad_parameters_name_the_key(edit, key):
    d = _data()
    edit(d)
    with pytest.raises(ValueError, match=key.replace(".", r"\.")):
        parameters_from_mapping(d)


def test_a_spring_end_off_the_upright_or_of_zero_length_on_the_geometry():
    d = _data()
    d["spring"]["upright_point"] = "upper_arm_front"
    with pytest.raises(ValueError, match="spring.upright_point"):
        CornerDynamics(parameters_from_mapping(d), exact("hmmwv_front"))
    d = _data("bmw_e90_front")
    d["spring"]["chassis_point_mm"] = [-5.08, 619.76, -1.27]  # strut_lower itself
    with pytest.raises(ValueError, match="spring.chassis_point_mm: the coil-over has zero length"):
        CornerDynamics(parameters_from_mapping(d), exact("bmw_e90_front"))
