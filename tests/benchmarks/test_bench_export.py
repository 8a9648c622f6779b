"""One orientation query in the exported C against one in Python (``quatspline.export``).

Group ``export_query`` (``n`` = the table's points, 33 and 98, ``cases.smooth_path``):
each timed call makes ``QUERIES`` single queries at precomputed random travels, so
the median over ``QUERIES`` is the time of one query, the unit a simulation pays per
wheel and step:

* ``exported C rotation``, ``exported C rate``: ``bench_rotation`` and ``bench_rate``
  (order 1, body frame) of the exported C (``-O2``, the FMU's flags) called in a C
  loop, the loop itself one ctypes call;
* ``QuaternionBSpline point``: the library's single query ``s(t)`` on a float;
* ``RotationSpline``: scipy's single query, the reference of the ratio.

Skipped without a C compiler. No timing is asserted.
"""

import ctypes
import shutil
import subprocess

import numpy as np
import pytest
from cases import smooth_path
from scipy.spatial.transform import RotationSpline

from quatspline import QuaternionBSpline
from quatspline.export import to_c

QUERIES = 1000
CC = shutil.which("cc") or shutil.which("gcc")
LOOP = r"""
#include "bench.h"

/* Sum of the first component of NAME_rotation (or NAME_rate) at t[0..n-1]. */
double loop_rotation(const double *t, long n)
{
    double q[4], sum = 0.0;
    long k;
    for (k = 0; k < n; k++) {
        bench_rotation(t[k], q);
        sum += q[0];
    }
    return sum;
}

double loop_rate(const double *t, long n)
{
    double v[3], sum = 0.0;
    long k;
    for (k = 0; k < n; k++) {
        bench_rate(t[k], 1, 0, v);
        sum += v[0];
    }
    return sum;
}
"""

pytestmark = pytest.mark.skipif(CC is None, reason="no C compiler (cc or gcc)")


@pytest.fixture(scope="module", params=[33, 98])
def table(request, tmp_path_factory):
    n = request.param
    t, r = smooth_path(n)
    d = tmp_path_factory.mktemp(f"export_n{n}")
    spline = QuaternionBSpline(t, r)
    to_c(spline, d, "bench")
    (d / "loop.c").write_text(LOOP)
    lib = d / "libbench.so"
    subprocess.run([CC, "-std=c99", "-O2", "-shared", "-fPIC", "-o", str(lib), str(d / "bench.c"),
                    str(d / "loop.c"), "-lm"], check=True)  # fmt: skip
    c = ctypes.CDLL(str(lib))
    for f in (c.loop_rotation, c.loop_rate):
        f.restype = ctypes.c_double
        f.argtypes = [ctypes.POINTER(ctypes.c_double), ctypes.c_long]
    rng = np.random.default_rng(7)
    queries = np.ascontiguousarray(rng.uniform(t[0], t[-1], QUERIES))
    return n, spline, RotationSpline(t, r), c, queries


def _label(benchmark, method, n):
    benchmark.group = f"export_query n={n}"
    benchmark.extra_info.update(kind="export_query", method=method, n=n, queries=QUERIES)


@pytest.mark.parametrize("which", ["rotation", "rate"])
def test_bench_exported_c(benchmark, table, which):
    n, spline, _, c, queries = table
    _label(benchmark, f"exported C {which}", n)
    pointer = queries.ctypes.data_as(ctypes.POINTER(ctypes.c_double))
    loop = c.loop_rotation if which == "rotation" else c.loop_rate
    got = benchmark(loop, pointer, QUERIES)
    if which == "rotation":  # the C computed the library's curve
        assert got == pytest.approx(float(np.sum(spline(queries).as_quat()[:, 0])), rel=1e-12)


def test_bench_library_point_query(benchmark, table):
    n, spline, _, _, queries = table
    _label(benchmark, "QuaternionBSpline point", n)
    points = [float(x) for x in queries]
    benchmark(lambda: [spline(x) for x in points])


def test_bench_scipy_point_query(benchmark, table):
    n, _, scipy_spline, _, queries = table
    _label(benchmark, "RotationSpline", n)
    points = [float(x) for x in queries]
    benchmark(lambda: [scipy_spline(x) for x in points])
