"""Timing of one design at one tolerance (issue #10 target: <= 2 s on this machine).

Run with ``pytest tests/benchmarks --benchmark-only``. Each round builds a fresh
Designer (no cache carried over).
"""

from pathlib import Path

import pytest

from quatspline.design import Designer, design_table
from quatspline.suspension import DoubleWishbone, load_geometry

REPO = Path(__file__).resolve().parents[2]
MODEL = DoubleWishbone(load_geometry(REPO / "configs" / "suspension" / "hmmwv_front.yaml"))


def _source(t):
    return MODEL.pose(t).rotation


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
