"""Timing of one design at one tolerance (issue #10 target: <= 2 s on this machine).

Run with ``pytest tests/benchmarks --benchmark-only``. Each round builds a fresh
Designer (no cache carried over).
"""

from pathlib import Path

import numpy as np
import pytest

from quatspline.design import Designer, design_table
from quatspline.suspension import DoubleWishbone, load_geometry

REPO = Path(__file__).resolve().parents[2]
MODEL = DoubleWishbone(load_geometry(REPO / "configs" / "suspension" / "hmmwv_front.yaml"))


def _source(t):
    return MODEL.rotation(t)  # pose(t).rotation without the hardpoints, the same numbers


@pytest.mark.parametrize("tol", [1e-5, 1e-7, 1e-9])
def test_bench_design_auto(benchmark, tol, rounds):
    table = benchmark.pedantic(
        lambda: design_table(_source, (-80.0, 80.0), tol, rate=MODEL.angular_velocity),
        rounds=rounds,
        iterations=1,
    )
    benchmark.extra_info.update(kind="design", method=f"auto, tol {tol:g}", n=len(table.travel))
    assert table.max_error <= tol


@pytest.mark.parametrize(
    "strategy, boundary",
    [("constant-angle", "paper"), ("equidistributed", "clamped"), ("adaptive", "not-a-knot")],
)
def test_bench_design_one(benchmark, strategy, boundary, rounds):
    def run():
        d = Designer(_source, (-80.0, 80.0), rate=MODEL.angular_velocity)
        return d.design(1e-7, strategy, boundary)

    table = benchmark.pedantic(run, rounds=rounds, iterations=1)
    method = f"{strategy} {boundary}, tol 1e-07"
    benchmark.extra_info.update(kind="design", method=method, n=len(table.travel))
    assert table.max_error <= 1e-7


@pytest.mark.parametrize("method", ["angular_velocity", "state().omega_body"])
def test_bench_exact_angular_velocity(benchmark, method):
    # The exact body rate at 5 travels, as the constant-angle placement asks for it: the
    # travel solve's order-1 state against the full state (three order-2 evaluations).
    travel = np.linspace(-80.0, 80.0, 5)
    f = (
        MODEL.angular_velocity
        if method == "angular_velocity"
        else (lambda t: MODEL.state(t).omega_body)
    )
    benchmark.group = "exact angular_velocity n=5"
    benchmark.extra_info.update(kind="exact angular_velocity", method=method, n=5)
    w = benchmark(f, travel)
    assert np.array_equal(w, MODEL.state(travel).omega_body)


@pytest.mark.parametrize("n", [8, 2400])
@pytest.mark.parametrize("method", ["rotation", "pose().rotation"])
def test_bench_exact_rotation(benchmark, method, n):
    # The design's source: 8 travels as in a certification's zoom round, 2400 as in its
    # samples of a 300-point table; the orientation alone against the whole pose.
    travel = np.linspace(-80.0, 80.0, n)
    f = MODEL.rotation if method == "rotation" else (lambda t: MODEL.pose(t).rotation)
    benchmark.group = f"exact rotation n={n}"
    benchmark.extra_info.update(kind="exact rotation", method=method, n=n)
    r = benchmark(f, travel)
    assert np.array_equal(r.as_quat(), MODEL.pose(travel).rotation.as_quat())


@pytest.mark.parametrize("n", [8, 2400])
@pytest.mark.parametrize("method", ["order-0 stops", "order-1 every iteration"])
def test_bench_travel_solve(benchmark, method, n):
    # The travel solve of rotation(): points whose step passes whatever the derivative
    # stop on an order-0 evaluation; asking for an order-1 field as well (omega) makes
    # every iteration order 1, as before. The same angles and quaternions.
    travel = np.linspace(-80.0, 80.0, n)
    rack = np.zeros(n)
    fields = ("quat",) if method == "order-0 stops" else ("quat", "omega")
    benchmark.group = f"travel solve n={n}"
    benchmark.extra_info.update(kind="travel solve", method=method, n=n)
    th, state = benchmark(MODEL._theta, travel, rack, True, fields)
    th_ref, ref = MODEL._theta(travel, rack, True, ("quat", "omega"))
    assert np.array_equal(th, th_ref) and np.array_equal(state.quat, ref.quat)


@pytest.fixture(scope="module")
def exact_first():
    """The same model with the table's first Newton step turned off: every slope unusable,
    so the first step takes an order-1 evaluation and the exact ds/dtheta."""
    model = DoubleWishbone(load_geometry(REPO / "configs" / "suspension" / "hmmwv_front.yaml"))
    model._map._slope_ok[:] = False
    return model


@pytest.mark.parametrize("n", [8, 2400])
@pytest.mark.parametrize("first_step", ["table slope", "exact slope"])
def test_bench_travel_first_step(benchmark, exact_first, first_step, n):
    # rotation()'s travel solve: the first Newton step on an order-0 evaluation and the
    # table's slope, against an order-1 evaluation and the exact one. The same roots to
    # working precision (a few eps of the longdouble angle).
    from quatspline.suspension.travel_map import _EPS

    model = MODEL if first_step == "table slope" else exact_first
    travel = np.linspace(-80.0, 80.0, n)
    benchmark.group = f"travel first step n={n}"
    benchmark.extra_info.update(kind="travel solve", method=first_step, n=n)
    th = benchmark(model._map.theta, travel)
    other = (exact_first if model is MODEL else MODEL)._map.theta(travel)
    assert np.max(np.abs(th - other)) <= 8 * _EPS
