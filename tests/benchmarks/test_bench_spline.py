"""Timings of this project side by side with scipy (and numpy-quaternion's SQUAD).

Skipped in the normal run (``--benchmark-skip`` in pyproject's addopts). Run with

    pytest tests/benchmarks --benchmark-only
    pytest tests/benchmarks --benchmark-only --benchmark-json=results/benchmarks/benchmarks.json

(the second is what the pipeline's opt-in ``benchmarks`` target runs;
:func:`quatspline.study.studies.benchmarks.benchmarks_table` turns the JSON into
``results/benchmarks.csv``). Each pytest-benchmark group is one task at one
size, ``"<kind> n=<n>"``, so its table compares the methods measured in the
same run; ``extra_info`` records ``kind``, ``method`` and ``n``:

* ``evaluate``: orientations at ``n`` sorted query times on a curve through
  1000 data rotations -- ``QuaternionBSpline.__call__``,
  ``RotationSpline.__call__``, ``Slerp.__call__`` and ``quaternion.squad``
  (numpy-quaternion; its call also builds the quadrangle points, which is its
  API);
* ``angular_velocity``: body-frame angular velocity, ``s(t, 1)`` against
  ``RotationSpline(t, 1)``;
* ``fit``: construction from ``n`` data rotations -- Newton with each of the
  four end conditions and the paper's fixed-point iteration (n <= 1000)
  against the ``RotationSpline`` constructor. The solves are compiled when
  numba is installed (``quatspline.fit.compiled``, the ``fast`` extra); the
  methods ending in ``[numpy]`` time the numpy path in the same run;
* ``fit_random``: the same on random rotations (steps up to 180 degrees, the
  free-link path);
* ``point_rotation``, ``point_rate``: one call with a single query time
  (``n=1``, a float) or a batch of 4, on a 33-point table -- what a
  simulation calls once per wheel per step.

Data everywhere: ``cases.smooth_path`` (a smooth rotation path, 0.15 rad
between neighbours, non-uniform knot spacings up to a ratio of 3). No timing
is asserted.
"""

import numpy as np
import pytest
from cases import smooth_path
from scipy.spatial.transform import Rotation, RotationSpline, Slerp

from quatspline import QuaternionBSpline
from quatspline.fit import compiled

N_DATA = 1000  # data rotations of the curve evaluated
N_QUERY = [10**3, 10**4, 10**5, 10**6]
N_FIT = [33, 98, 1000, 10**4]
N_FIT_FIXED_POINT = [33, 98, 1000]
REFERENCE = "RotationSpline"


def _label(benchmark, kind, method, n):
    benchmark.group = f"{kind} n={n}"
    benchmark.extra_info.update(kind=kind, method=method, n=n)


@pytest.fixture(scope="module")
def data():
    return smooth_path(N_DATA)


@pytest.fixture(scope="module")
def queries(data):
    t = data[0]
    rng = np.random.default_rng(1)
    return {n: np.sort(rng.uniform(t[0], t[-1], n)) for n in N_QUERY}


@pytest.fixture(scope="module")
def orientation(data):
    """Evaluation callables ``f(tq)`` of each method, fitted to the same data."""
    quaternion = pytest.importorskip("quaternion")  # numpy-quaternion (study extra)
    from quatspline.study.studies.peers import continuous_signs

    t, r = data
    ours = QuaternionBSpline(t, r, solver="newton")
    scipy_spline = RotationSpline(t, r)
    slerp = Slerp(t, r)
    wxyz = continuous_signs(r.as_quat())[:, [3, 0, 1, 2]]
    r_in = quaternion.from_float_array(wxyz)
    return {
        "QuaternionBSpline": ours,
        REFERENCE: scipy_spline,
        "Slerp": slerp,
        "SQUAD": lambda tq: quaternion.squad(r_in, t, tq),
    }


@pytest.fixture(scope="module")
def rate(data):
    t, r = data
    ours = QuaternionBSpline(t, r, solver="newton")
    scipy_spline = RotationSpline(t, r)
    return {
        "QuaternionBSpline": lambda tq: ours(tq, 1),
        REFERENCE: lambda tq: scipy_spline(tq, 1),
    }


@pytest.mark.parametrize("n", N_QUERY)
@pytest.mark.parametrize("method", ["QuaternionBSpline", REFERENCE, "Slerp", "SQUAD"])
def test_evaluate(benchmark, orientation, queries, method, n):
    f, tq = orientation[method], queries[n]
    f(tq)  # warm caches outside the timing
    _label(benchmark, "evaluate", method, n)
    out = benchmark(f, tq)
    assert len(out) == n


@pytest.mark.parametrize("n", N_QUERY)
@pytest.mark.parametrize("method", ["QuaternionBSpline", REFERENCE])
def test_angular_velocity(benchmark, rate, queries, method, n):
    f, tq = rate[method], queries[n]
    f(tq)
    _label(benchmark, "angular_velocity", method, n)
    out = benchmark(f, tq)
    assert out.shape == (n, 3)


BOUNDARIES = ["paper", "natural", "clamped", "not-a-knot"]
NUMPY = " [numpy]"  # method suffix: the numpy path (QUATSPLINE_COMPILED=0)
FIT_CASES = [
    *((f"QuaternionBSpline newton {b}", n) for n in N_FIT for b in BOUNDARIES),
    *((REFERENCE, n) for n in N_FIT),
    *(("QuaternionBSpline fixed-point", n) for n in N_FIT_FIXED_POINT),
    *((f"QuaternionBSpline newton {b}{NUMPY}", n) for n in N_FIT for b in BOUNDARIES),
    *((f"QuaternionBSpline fixed-point{NUMPY}", n) for n in N_FIT_FIXED_POINT),
]


def _fitter(method, t, r):
    if method == REFERENCE:
        return lambda: RotationSpline(t, r)
    parts = method.removesuffix(NUMPY).split()
    solver, boundary = parts[1], parts[2] if len(parts) > 2 else "paper"
    kw = {}
    if boundary == "clamped":
        # The curve's own end rates (from a natural fit): a realistic clamped table.
        s = QuaternionBSpline(t, r, boundary="natural")
        kw = {"start_rate": s(t[0], 1), "end_rate": s(t[-1], 1)}
    return lambda: QuaternionBSpline(t, r, boundary=boundary, solver=solver, **kw)


@pytest.mark.parametrize("method,n", FIT_CASES)
def test_fit(benchmark, monkeypatch, method, n, rounds):
    if method.endswith(NUMPY):
        monkeypatch.setenv(compiled.ENV, "0")
    elif method != REFERENCE and not compiled.enabled():
        pytest.skip("the compiled solves are off (numba not installed, or QUATSPLINE_COMPILED=0)")
    t, r = smooth_path(n)
    fit = _fitter(method, t, r)
    _label(benchmark, "fit", method, n)
    if method.removesuffix(NUMPY).endswith("fixed-point") and n >= 1000:
        benchmark.pedantic(fit, rounds=rounds, iterations=1)
    else:
        fit()
        benchmark(fit)


N_RANDOM = [10, 50]


@pytest.mark.parametrize("n", N_RANDOM)
@pytest.mark.parametrize("method", ["QuaternionBSpline newton natural", REFERENCE])
def test_fit_random_rotations(benchmark, method, n):
    # Random rotations (data steps up to 180 deg): the free-link path.
    r = Rotation.random(n, random_state=1)
    t = np.arange(float(n))
    fit = _fitter(method, t, r)
    _label(benchmark, "fit_random", method, n)
    fit()
    benchmark(fit)


@pytest.fixture(scope="module")
def table_splines():
    t, r = smooth_path(33)
    return t, {"QuaternionBSpline": QuaternionBSpline(t, r), REFERENCE: RotationSpline(t, r)}


@pytest.mark.parametrize("n", [1, 4])
@pytest.mark.parametrize("order", [0, 1])
@pytest.mark.parametrize("method", ["QuaternionBSpline", REFERENCE])
def test_point_query(benchmark, table_splines, method, order, n):
    # A simulation's look-up: one query time per call (a float), or a batch of 4.
    t, splines = table_splines
    f = splines[method]
    tq = 0.37 * t[-1] if n == 1 else np.array([0.1, 0.37, 0.62, 0.9]) * t[-1]
    f(tq, order)
    _label(benchmark, "point_rotation" if order == 0 else "point_rate", method, n)
    benchmark(f, tq, order)
