"""Time to refuse where no tame curve exists (issue #20's target: well under a second, n <= 100).

The three cases of the issue: 12 points of ``synthetic_path`` with 15 and 45 degree
steps on alternating knots of spacing ratio 100, and 170 degrees at ratio 10; and
the same paths with 100 points. One warm-up round first (numba's cache is loaded
once per process). Beside them, the 12-point cases with the paper's ends on the numpy
path (methods ending in `` [numpy]``, ``QUATSPLINE_COMPILED=0``): what the compiled
path saves the pipeline's robustness map, whose refusals run there.
Run with ``pytest tests/benchmarks --benchmark-only``.
"""

import numpy as np
import pytest

from quatspline import ConvergenceError, QuaternionBSpline
from quatspline.fit import compiled
from quatspline.study.studies.robustness import synthetic_path

CASES = [(15.0, 100.0, 0), (45.0, 100.0, 0), (170.0, 10.0, 1)]


@pytest.mark.parametrize("n", [12, 100])
@pytest.mark.parametrize("boundary", ["paper", "not-a-knot"])
@pytest.mark.parametrize(("step_deg", "ratio", "seed"), CASES)
def test_bench_refusal(benchmark, step_deg, ratio, seed, boundary, n, rounds):
    _bench_refusal(benchmark, step_deg, ratio, seed, boundary, n, rounds, "")


@pytest.mark.parametrize(("step_deg", "ratio", "seed"), CASES)
def test_bench_refusal_numpy(benchmark, monkeypatch, step_deg, ratio, seed, rounds):
    monkeypatch.setenv(compiled.ENV, "0")
    _bench_refusal(benchmark, step_deg, ratio, seed, "paper", 12, rounds, " [numpy]")


def _bench_refusal(benchmark, step_deg, ratio, seed, boundary, n, rounds, suffix):
    t, r = synthetic_path(n, np.deg2rad(step_deg), ratio, seed)

    def refuse():
        with pytest.raises(ConvergenceError, match=f"knot spacing ratio {ratio:g} "):
            QuaternionBSpline(t, r, boundary=boundary)

    benchmark.pedantic(refuse, rounds=rounds, iterations=1, warmup_rounds=1)
    benchmark.extra_info.update(
        kind="refusal", method=f"{step_deg:g} deg, ratio {ratio:g}, {boundary}{suffix}", n=len(t)
    )
