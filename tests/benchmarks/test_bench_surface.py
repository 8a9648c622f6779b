"""Timings of the steered map (``QuaternionSurface``) beside the 1-D curve, in one run.

Skipped in the normal run, like every benchmark; run with
``pytest tests/benchmarks/test_bench_surface.py --benchmark-only``. The data
are the exact steered truth of ``bmw_e90_front`` on ``+-80 mm x +-60 mm``;
the 1-D curve is its rack = 0 line on the same travel grid (33 points), so a
group compares a map query with a curve query of the same table size:

* ``surface_evaluate``: orientations at ``n`` random query pairs (the surface)
  or times (the curve, and scipy's ``RotationSpline`` on the same 33 points,
  the suite's reference);
* ``surface_point``: one query, two Python floats (the surface) or one
  (the curve): a simulation's look-up per wheel per step;
* ``surface_fit``: the construction on ``nt x nr`` grids (``n = nt * nr``),
  compiled when numba is installed; ``[numpy]`` the numpy path.

No timing is asserted; the README quotes the ratios of a run.
"""

import numpy as np
import pytest
from conftest_paths import load_bmw
from scipy.spatial.transform import RotationSpline

from quatspline import QuaternionBSpline
from quatspline.fit import compiled
from quatspline.surface import QuaternionSurface

N_QUERY = [10**4, 10**6]
GRIDS = [(17, 9), (33, 17), (65, 33)]
NUMPY = " [numpy]"


def _label(benchmark, kind, method, n):
    benchmark.group = f"{kind} n={n}"
    benchmark.extra_info.update(kind=kind, method=method, n=n)


def _truth(nt, nr):
    m = load_bmw()
    t, r = np.linspace(-80.0, 80.0, nt), np.linspace(-60.0, 60.0, nr)
    tt, rr = np.meshgrid(t, r, indexing="ij")
    return t, r, m.state(tt.ravel(), rr.ravel()).rotation


@pytest.fixture(scope="module")
def tables():
    t, r, rot = _truth(33, 17)
    line = rot[np.arange(33) * 17 + 8]  # rack = 0
    return {
        "QuaternionSurface": QuaternionSurface(t, r, rot),
        "QuaternionBSpline": QuaternionBSpline(t, line, boundary="not-a-knot"),
        "RotationSpline": RotationSpline(t, line),
    }


@pytest.mark.parametrize("n", N_QUERY)
@pytest.mark.parametrize("method", ["QuaternionSurface", "QuaternionBSpline", "RotationSpline"])
def test_surface_evaluate(benchmark, tables, method, n, rounds):
    rng = np.random.default_rng(1)
    tq, rq = rng.uniform(-80.0, 80.0, n), rng.uniform(-60.0, 60.0, n)
    f = tables[method]
    call = (lambda: f(tq, rq)) if method == "QuaternionSurface" else (lambda: f(tq))
    call()
    _label(benchmark, "surface_evaluate", method, n)
    if n >= 10**6:  # a second per call: fixed rounds, no calibration
        out = benchmark.pedantic(call, rounds=max(rounds, 1) * 2 - 1, iterations=1)
    else:
        out = benchmark(call)
    assert len(out) == n


@pytest.mark.parametrize("method", ["QuaternionSurface", "QuaternionBSpline", "RotationSpline"])
def test_surface_point(benchmark, tables, method):
    f = tables[method]
    call = (lambda: f(12.5, -20.0)) if method == "QuaternionSurface" else (lambda: f(12.5))
    call()
    _label(benchmark, "surface_point", method, 1)
    assert benchmark(call).single


@pytest.mark.parametrize("grid", GRIDS, ids=[f"{a}x{b}" for a, b in GRIDS])
@pytest.mark.parametrize("method", ["QuaternionSurface", f"QuaternionSurface{NUMPY}"])
def test_surface_fit(benchmark, monkeypatch, method, grid, rounds):
    if method.endswith(NUMPY):
        monkeypatch.setenv(compiled.ENV, "0")
    elif not compiled.enabled():
        pytest.skip("the compiled solves are off (numba not installed, or QUATSPLINE_COMPILED=0)")
    t, r, rot = _truth(*grid)
    QuaternionSurface(t, r, rot)
    _label(benchmark, "surface_fit", method, grid[0] * grid[1])
    if method.endswith(NUMPY):  # up to a second per fit: fixed rounds, no calibration
        surface = benchmark.pedantic(QuaternionSurface, args=(t, r, rot),
                                     rounds=max(rounds, 1) * 2 - 1, iterations=1)  # fmt: skip
    else:
        surface = benchmark(QuaternionSurface, t, r, rot)
    assert surface.residual <= 1e-12
