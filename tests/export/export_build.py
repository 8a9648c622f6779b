"""Helpers of the export tests: fitted tables, compiled C, a driver printing %.17g.

A module of its own (not conftest.py): test modules import its names, and every test
folder's conftest is a module named ``conftest``.
"""

import ctypes
import re
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest
from cases import smooth_path  # tests/spline, on pytest's pythonpath
from scipy.spatial.transform import Rotation

from quatspline import QuaternionBSpline
from quatspline.cli import main

HERE = Path(__file__).parent
REPO = HERE.parent.parent

CC = shutil.which("cc") or shutil.which("gcc")
needs_cc = pytest.mark.skipif(CC is None, reason="no C compiler (cc or gcc)")
STRICT = ["-std=c99", "-O2", "-Wall", "-Wextra", "-Werror", "-pedantic"]


def fit(table, out, *options):
    assert main(["fit", str(table), "-o", str(out), *options]) == 0
    return out


@pytest.fixture(scope="session")
def tables(tmp_path_factory):
    """Spline files: name -> path (fitted tables, a bare curve, free links + extrapolation)."""
    d = tmp_path_factory.mktemp("tables")
    out = {
        # the real rig table (40 points, not-a-knot), with the spin axis for camber and toe
        "sedan": fit(REPO / "configs/tables/sedan_rig.csv", d / "sedan.json",
                     "--spin-axis", "0", "1", "0"),  # fmt: skip
        # a designed table (8 points, clamped ends, exact camber/toe columns)
        "design": fit(HERE / "data/sedan_design_n8.csv", d / "design.json",
                      "--boundary", "clamped", "--spin-axis", "0", "1", "0"),  # fmt: skip
    }
    # a bare curve that extrapolates, mirrored knots, no wheel centre
    t, r = smooth_path(12, seed=3)
    QuaternionBSpline(t, r, extrapolate=True, knot_extension="mirror").save(d / "bare.json")
    out["bare"] = d / "bare.json"
    # random rotations: links beyond pi (free links), extrapolating
    s = QuaternionBSpline(np.arange(10.0), Rotation.random(10, random_state=4),
                          boundary="natural", extrapolate=True)  # fmt: skip
    assert np.max(np.linalg.norm(s.links, axis=1)) > np.pi
    s.save(d / "free.json")
    out["free"] = d / "free.json"
    return out


def compile_c(sources, output, *flags, include=()):
    cmd = [CC, *STRICT, *flags, *(f"-I{p}" for p in include), "-o", str(output),
           *map(str, sources), "-lm"]  # fmt: skip
    proc = subprocess.run(cmd, capture_output=True, text=True, check=False)
    assert proc.returncode == 0, proc.stderr
    return output


DRIVER = r"""
#include <stdio.h>
#include <stdlib.h>
#include "@N@.h"

/* One line per travel on stdin: for each call its status and outputs (%.17g). */
int main(void)
{
    char line[256];
    while (fgets(line, sizeof line, stdin)) {
        const double t = strtod(line, NULL);
        double q[4], v[3];
        int order, frame, k, status = @N@_rotation(t, q);
        printf("%d %.17g %.17g %.17g %.17g", status, q[0], q[1], q[2], q[3]);
        for (order = 1; order <= 2; order++)
            for (frame = 0; frame <= 1; frame++) {
                status = @N@_rate(t, order, frame, v);
                printf(" %d %.17g %.17g %.17g", status, v[0], v[1], v[2]);
            }
#if @N@_HAS_WHEEL_CENTER
        for (k = 0; k <= 2; k++) {
            status = @N@_wheel_center(t, k, v);
            printf(" %d %.17g %.17g %.17g", status, v[0], v[1], v[2]);
        }
#else
        (void)k;
#endif
#if @N@_HAS_ALIGNMENT
        status = @N@_alignment(t, &v[0], &v[1]);
        printf(" %d %.17g %.17g", status, v[0], v[1]);
#endif
        printf("\n");
    }
    return 0;
}
"""


class Driver:
    """The exported C of one spline, compiled with a driver: ``run(travels)`` -> outputs."""

    def __init__(self, directory: Path, name: str):
        self.name = name
        (directory / "driver.c").write_text(DRIVER.replace("@N@", name))
        self.exe = compile_c([directory / f"{name}.c", directory / "driver.c"],
                             directory / "driver", include=[directory])  # fmt: skip
        self.lib = ctypes.CDLL(str(compile_c([directory / f"{name}.c"], directory / f"{name}.so",
                                             "-shared", "-fPIC")))  # fmt: skip

    def run(self, travels) -> dict:
        """Status and values per call: ``{"rotation": (status (m,), values (m, 4)), ...}``."""
        text = "".join(f"{float(t)!r}\n" for t in travels)
        proc = subprocess.run([str(self.exe)], input=text, capture_output=True, text=True,
                              check=True)  # fmt: skip
        rows = [line.split() for line in proc.stdout.splitlines()]
        cols = np.array([[float(x) for x in row] for row in rows])
        keys = ["rotation"] + [f"rate{o}{'bs'[f]}" for o in (1, 2) for f in (0, 1)]
        widths = [4, 3, 3, 3, 3]
        if self.has("HAS_WHEEL_CENTER"):
            keys += ["wc0", "wc1", "wc2"]
            widths += [3, 3, 3]
        if self.has("HAS_ALIGNMENT"):
            keys.append("alignment")
            widths.append(2)
        out, k = {}, 0
        for key, w in zip(keys, widths, strict=True):
            out[key] = (cols[:, k].astype(int), cols[:, k + 1 : k + 1 + w])
            k += 1 + w
        assert k == cols.shape[1]
        return out

    def has(self, macro) -> bool:
        header = (self.exe.parent / f"{self.name}.h").read_text()
        return f"#define {self.name}_{macro} 1" in header

    def call(self, function, t, *args, n=3):
        """One call through ctypes: (status, outputs)."""
        buf = (ctypes.c_double * n)()
        f = getattr(self.lib, f"{self.name}_{function}")
        f.restype = ctypes.c_int
        status = f(ctypes.c_double(t), *map(ctypes.c_int, args), buf)
        return status, np.array(buf[:])


@pytest.fixture(scope="session")
def map_file(tmp_path_factory):
    """The BMW E90 steered map (25 x 13, wheel centre) fitted with its spin axis."""
    d = tmp_path_factory.mktemp("map")
    return fit(REPO / "configs/tables/bmw_e90_map.csv", d / "bmw.json",
               "--spin-axis", "0", "1", "0")  # fmt: skip


MAP_ORDERS = [(1, 0), (0, 1), (2, 0), (1, 1), (0, 2)]

MAP_DRIVER = r"""
#include <stdio.h>
#include <stdlib.h>
#include "@N@.h"

/* One pair "t r" per line on stdin: each call's status and outputs (%.17g). */
int main(void)
{
    static const int orders[5][2] = {{1, 0}, {0, 1}, {2, 0}, {1, 1}, {0, 2}};
    char line[256];
    while (fgets(line, sizeof line, stdin)) {
        char *end;
        const double t = strtod(line, &end), r = strtod(end, NULL);
        double q[4], v[3];
        int k, frame, status = @N@_rotation(t, r, q);
        printf("%d %.17g %.17g %.17g %.17g", status, q[0], q[1], q[2], q[3]);
        for (k = 0; k < 5; k++)
            for (frame = 0; frame <= 1; frame++) {
                status = @N@_rate(t, r, orders[k][0], orders[k][1], frame, v);
                printf(" %d %.17g %.17g %.17g", status, v[0], v[1], v[2]);
            }
        status = @N@_wheel_center(t, r, 0, 0, v);
        printf(" %d %.17g %.17g %.17g", status, v[0], v[1], v[2]);
        for (k = 0; k < 5; k++) {
            status = @N@_wheel_center(t, r, orders[k][0], orders[k][1], v);
            printf(" %d %.17g %.17g %.17g", status, v[0], v[1], v[2]);
        }
        status = @N@_alignment(t, r, &v[0], &v[1]);
        printf(" %d %.17g %.17g\n", status, v[0], v[1]);
    }
    return 0;
}
"""


class MapDriver:
    """The exported C of a map (with wheel centre and spin axis) and its driver."""

    def __init__(self, directory: Path, name: str):
        (directory / "driver.c").write_text(MAP_DRIVER.replace("@N@", name))
        self.exe = compile_c([directory / f"{name}.c", directory / "driver.c"],
                             directory / "driver", include=[directory])  # fmt: skip

    def run(self, t, r) -> dict:
        """``{"rotation": (status, (m, 4)), ("rate", order, frame): ..., ("wc", order): ...}``."""
        text = "".join(f"{float(a)!r} {float(b)!r}\n" for a, b in zip(t, r, strict=True))
        proc = subprocess.run([str(self.exe)], input=text, capture_output=True, text=True,
                              check=True)  # fmt: skip
        cols = np.array([[float(x) for x in line.split()] for line in proc.stdout.splitlines()])
        keys = [("rotation", 4)]
        keys += [(("rate", o, f), 3) for o in MAP_ORDERS for f in ("body", "space")]
        keys += [(("wc", o), 3) for o in [(0, 0), *MAP_ORDERS]] + [("alignment", 2)]
        out, k = {}, 0
        for key, w in keys:
            out[key] = (cols[:, k].astype(int), cols[:, k + 1 : k + 1 + w])
            k += 1 + w
        assert k == cols.shape[1]
        return out


def angle(a, b):
    """Angle (rad) between quaternion arrays (m, 4), sign-blind, without normalising."""
    aw, av, bw, bv = a[:, 3], a[:, :3], b[:, 3], b[:, :3]
    w = aw * bw + np.sum(av * bv, axis=1)
    v = aw[:, None] * bv - bw[:, None] * av - np.cross(av, bv)
    return 2.0 * np.arctan2(np.linalg.norm(v, axis=1), np.abs(w))


def c_arrays(text):
    """Every ``const double NAME[...] = {...};`` of a C file as a flat float array."""
    out = {}
    for name, body in re.findall(r"^const double (\w+)\[[^=]*= \{(.*?)^\};", text, re.S | re.M):
        out[name] = np.array([float(x) for x in re.findall(r"[-+.\deE]+(?=[,}\s])", body)])
    return out
