"""One orientation query in compiled C against one in Python: the export's speed.

``python tests/export/export_speed.py [SPLINE.json ...]`` prints ns per query of the
exported C (``NAME_rotation``, ``NAME_rate`` order 1, or (1, 0) for a map) for
33- and 98-point curves (``cases.smooth_path``, as the benchmarks' point tables)
and the given files (fitted tables or maps), next to the library's single query
``s(t)`` (a float in, a Rotation out; and ``s(t, 1)``) and scipy's
``RotationSpline`` single query. The C harness calls the function on 10^6
precomputed random travels in a loop and reads the monotonic clock around it
(``-O2``, the FMU's flags); the Python timings are the best of five ``timeit``
rounds. No timing is asserted anywhere (the test only checks that the harness
runs). For the given curves it also times one co-simulation step of their FMU
through ``fmpy.simulate_fmu`` (10^4 steps).
"""

import subprocess
import sys
import tempfile
import timeit
from pathlib import Path

import numpy as np

HERE = Path(__file__).parent
sys.path.insert(0, str(HERE.parent / "spline"))

HARNESS = r"""
#define _POSIX_C_SOURCE 199309L
#include <stdio.h>
#include <stdlib.h>
#include <time.h>
#include "@N@.h"

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

/* argv[1]: calls; prints ns per call of NAME_rotation and of NAME_rate (w or w_t, body). */
int main(int argc, char **argv)
{
    const long n = argc > 1 ? atol(argv[1]) : 1000000L;
    double *t = malloc(n * sizeof *t), *r = malloc(n * sizeof *r), q[4], sum = 0.0, t0, t1, t2;
    long k;
    unsigned long long x = 88172645463325252ULL;
    if (!t || !r)
        return 1;
    for (k = 0; k < n; k++) { /* xorshift: uniform travels (and racks) in the range */
        x ^= x << 13, x ^= x >> 7, x ^= x << 17;
        t[k] = @N@_T_MIN + (@N@_T_MAX - @N@_T_MIN) * ((x >> 11) * (1.0 / 9007199254740992.0));
        x ^= x << 13, x ^= x >> 7, x ^= x << 17;
        r[k] = @RMIN@ + (@RMAX@ - @RMIN@) * ((x >> 11) * (1.0 / 9007199254740992.0));
    }
    t0 = now();
    for (k = 0; k < n; k++) {
        @N@_rotation(@ARGS@, q);
        sum += q[0];
    }
    t1 = now();
    for (k = 0; k < n; k++) {
        @N@_rate(@ARGS@, @ORDER@, 0, q);
        sum += q[0];
    }
    t2 = now();
    printf("%.3f %.3f %g\n", 1e9 * (t1 - t0) / n, 1e9 * (t2 - t1) / n, sum);
    free(t);
    free(r);
    return 0;
}
"""


def c_ns_per_query(spline, calls=1_000_000, cc=None):
    """``(rotation ns, rate ns)`` per call of the exported C of ``spline``."""
    import shutil

    from quatspline.export import to_c

    cc = cc or shutil.which("cc") or shutil.which("gcc")
    with tempfile.TemporaryDirectory() as tmp:
        d = Path(tmp)
        to_c(spline, d, "bench")
        surface = hasattr(spline, "rack")
        values = {"ARGS": "t[k], r[k]" if surface else "t[k]", "ORDER": "1, 0" if surface else "1",
                  "RMIN": "bench_R_MIN" if surface else "0.0",
                  "RMAX": "bench_R_MAX" if surface else "0.0", "N": "bench"}  # fmt: skip
        text = HARNESS
        for key, value in values.items():
            text = text.replace(f"@{key}@", value)
        (d / "harness.c").write_text(text)
        subprocess.run([cc, "-std=c99", "-O2", "-o", str(d / "harness"), str(d / "bench.c"),
                        str(d / "harness.c"), "-lm"], check=True)  # fmt: skip
        out = subprocess.run([str(d / "harness"), str(calls)], capture_output=True, text=True,
                             check=True).stdout.split()  # fmt: skip
    return float(out[0]), float(out[1])


def python_ns_per_query(f, number=20_000):
    """Best of five rounds, ns per call of ``f()``."""
    return 1e9 * min(timeit.repeat(f, number=number, repeat=5)) / number


def main():
    """Print the table (see the module docstring)."""
    from cases import smooth_path
    from scipy.spatial.transform import RotationSpline

    from quatspline import QuaternionBSpline
    from quatspline.export import load

    rows = []
    curves = {f"smooth n={n}": smooth_path(n) for n in (33, 98)}
    for label, (t, r) in curves.items():
        s = QuaternionBSpline(t, r)
        x = float(0.37 * t[-1])
        scipy_spline = RotationSpline(t, r)
        rows.append((label, s, x, scipy_spline))
    for path in sys.argv[1:]:
        pose = load(path)
        s = pose.orientation
        size = f"{s.travel.size}x{s.rack.size}" if hasattr(s, "rack") else f"n={len(s)}"
        rows.append((f"{Path(path).name} {size}", s, 12.5, None))
    print("table | C rotation ns | C rate ns | Python s(t) ns | Python s(t, 1) ns | "
          "scipy RotationSpline(t) ns | Python / C (rotation)")  # fmt: skip
    for label, s, x, sp in rows:
        c_rot, c_rate = c_ns_per_query(s)
        if hasattr(s, "rack"):  # a map: s(t, r); its rates take the vectorised path
            py_rot = python_ns_per_query(lambda s=s, x=x: s(x, 7.5))
            py_rate = python_ns_per_query(lambda s=s, x=x: s(x, 7.5, (1, 0)), number=10)
        else:
            py_rot = python_ns_per_query(lambda s=s, x=x: s(x))
            py_rate = python_ns_per_query(lambda s=s, x=x: s(x, 1))
        sc = python_ns_per_query(lambda sp=sp, x=x: sp(x)) if sp is not None else np.nan
        print(f"{label} | {c_rot:.1f} | {c_rate:.1f} | {py_rot:.0f} | {py_rate:.0f} | {sc:.0f} | "
              f"{py_rot / c_rot:.0f}")


def fmu_step_us(fmu, lo, hi, steps=10_000):
    """Wall time (us) per co-simulation step of ``fmpy.simulate_fmu`` on the FMU ``fmu``."""
    import time

    from fmpy import simulate_fmu

    signal = np.array([(0.0, lo), (1.0, hi)], dtype=[("time", float), ("travel", float)])
    start = time.perf_counter()
    simulate_fmu(str(fmu), fmi_type="CoSimulation", input=signal, stop_time=1.0,
                 output_interval=1.0 / steps, output=["qx", "wx"])  # fmt: skip
    return 1e6 * (time.perf_counter() - start) / steps


if __name__ == "__main__":
    main()
    for path in sys.argv[1:]:
        from quatspline.export import load, to_fmu

        pose = load(path)
        if hasattr(pose.orientation, "times"):
            with tempfile.TemporaryDirectory() as tmp:
                fmu = to_fmu(pose, Path(tmp) / "step.fmu")
                t = pose.orientation.times
                print(f"{Path(path).name}: FMU co-simulation step (fmpy) "
                      f"{fmu_step_us(fmu, t[0], t[-1]):.1f} us")  # fmt: skip
