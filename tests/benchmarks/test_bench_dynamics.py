"""Timings of the dynamics' kinematics queries and runs, fast path beside the slow one.

Skipped in the normal run (``--benchmark-skip``); run with
``pytest tests/benchmarks/test_bench_dynamics.py --benchmark-only``. Groups
(``extra_info``: ``kind``, ``method``, ``n``):

* ``dynamics_point exact n=1``: one travel's jet (wheel centre, orientation
  and their first and second travel derivatives) of the exact model -- the
  float path :class:`~quatspline.dynamics.ExactKinematics` against the
  vectorised :meth:`SuspensionCorner.state` (extended precision, all partials);
* ``dynamics_point table n=1``: the same from a 33-point
  :class:`~quatspline.pose.PoseSpline` -- its :meth:`point_jet` against the
  vectorised kernels on a one-point array (the generic order-2 kernel, orders
  0 and 1 and the wheel centre's ``PPoly``), what a scalar order-2 query cost
  before the point path;
* ``dynamics_run n=250``: 250 RK4 steps (0.05 s simulated at 2e-4 s) of the
  HMMWV corner over the bump, exact against the table (n counts steps).

No timing is asserted.
"""

import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "dynamics"))
from dynamics_cases import corner, exact, table  # noqa: E402

from quatspline.dynamics import ROADS, ReferenceKinematics, simulate  # noqa: E402

TRAVELS = np.linspace(-80.0, 80.0, 101).tolist()


def _label(benchmark, kind, method, n):
    benchmark.group = f"{kind} n={n}"
    benchmark.extra_info.update(kind=kind, method=method, n=n)


def _cycle(f):
    it = iter(())

    def call():
        nonlocal it
        try:
            return f(next(it))
        except StopIteration:
            it = iter(TRAVELS)
            return f(next(it))

    return call


@pytest.mark.parametrize("method", ["ExactKinematics (float path)", "SuspensionCorner.state"])
def test_exact_point(benchmark, method):
    src = exact("hmmwv_front")
    f = src if method.startswith("Exact") else ReferenceKinematics(src.model)
    _label(benchmark, "dynamics_point exact", method, 1)
    jet = benchmark(_cycle(f))
    assert len(jet.alpha) == 3


@pytest.mark.parametrize("method", ["PoseSpline.point_jet", "vectorised kernels, one point"])
def test_table_point(benchmark, method):
    src = table("hmmwv_front")
    pose = src.pose
    out = np.empty((1, 3))

    def slow(s):
        t = np.array([s])
        pose.orientation._evaluate_generic(t, 2, "body", out)
        return pose(t), pose(t, 1), out, [pose.position(t, k) for k in range(3)]

    _label(benchmark, "dynamics_point table", method, 1)
    benchmark(_cycle(src if method.startswith("PoseSpline") else slow))


@pytest.mark.parametrize("method", ["exact", "table:uniform-n33"])
def test_run(benchmark, method):
    c = corner("hmmwv_front", None if method == "exact" else table("hmmwv_front"))
    _label(benchmark, "dynamics_run", method, 250)
    run = benchmark.pedantic(simulate, (c, ROADS["bump"], 0.05, 2e-4), rounds=3, iterations=1)
    assert run.time.size == 251
