"""The exported C of a 1-D table against the library: every output, every status.

The C repeats the library's arithmetic operation for operation (quatspline.export.c_curve),
so on the same libm it returns the per-point path's numbers bit for bit; the tests check
that, and the issue's tolerances against the vectorised evaluation: <= 1e-15 rad for
the orientation and <= 1e-12 mm for the wheel centre. Rates are compared relative to their
largest magnitude over the range (1e-12): a rate is a difference quotient's worth of
cancellation away from the rotation, so a few ulps of the orientation's intermediate
values (numpy's vectorised sin/cos, the body rate's tangent half-angle formula) can
become ~1e-14 of the rate, in rad/mm, a unit whose size depends on the table.
"""

import math

import numpy as np
import pandas as pd
import pytest
from export_build import CC, HERE, Driver, angle, c_arrays, compile_c, needs_cc

from quatspline.cli import main
from quatspline.export import c_sources, to_c
from quatspline.pose import PoseSpline

pytestmark = needs_cc


@pytest.fixture(scope="session")
def exported(tables, tmp_path_factory):
    """name -> (PoseSpline, Driver): sedan through the CLI, the others through to_c."""
    out = {}
    for key, path in tables.items():
        d = tmp_path_factory.mktemp(f"c_{key}")
        if key == "sedan":
            assert main(["export", str(path), "--c", str(d)]) == 0  # the default NAME: sedan
        else:
            to_c(PoseSpline.load(path), d, key)
        out[key] = (PoseSpline.load(path), Driver(d, key))
    return out


def travels(s, m=10_000, seed=0):
    """Random travels in the range, the knots, the ends and their neighbours."""
    t = s.times
    rng = np.random.default_rng(seed)
    ends = [t[0], t[-1], np.nextafter(t[0], np.inf), np.nextafter(t[-1], -np.inf)]
    return np.concatenate([rng.uniform(t[0], t[-1], m), t, ends])


def library(pose, t):
    s = pose.orientation
    out = {"rotation": s(t).as_quat()}
    for order in (1, 2):
        for frame in ("body", "space"):
            out[f"rate{order}{frame[0]}"] = s(t, order, frame)
    if pose.has_position:
        for k in range(3):
            out[f"wc{k}"] = pose.wheel_centre(t, k)
    return out


@pytest.mark.parametrize("key", ["sedan", "design", "bare", "free"])
def test_c_equals_the_vectorised_library(exported, key):
    pose, driver = exported[key]
    t = travels(pose.orientation)
    got, want = driver.run(t), library(pose, t)
    for name, ref in want.items():
        status, values = got[name]
        assert np.all(status == 0), name
        if name == "rotation":
            assert np.max(angle(values, ref)) <= 1e-15
            assert np.max(np.abs(np.sum(values**2, axis=1) - 1.0)) <= 2e-15  # unit, as the library
        elif name.startswith("rate"):
            scale = np.max(np.abs(ref))
            assert np.max(np.abs(values - ref)) <= 1e-12 * scale, name
        else:
            assert np.max(np.abs(values - ref)) <= 1e-12, name


def reference_kernel(s, x, order, frame):
    """The reference kernel (quatspline.basis.segment.evaluate) at one time, as NAME_rate's
    order 2 and space frame follow it (the scalar order-2 body query has its own path)."""
    out = np.empty((1, 3))
    s._evaluate_generic(np.array([x]), order, frame, out)
    return out[0]


@pytest.mark.parametrize("key", ["sedan", "design", "free"])
def test_c_is_the_per_point_path_bit_for_bit(exported, key):
    # Same operations in the same order, same libm (glibc's sin/cos for both here): the
    # rotation and the order-1 body rate are evaluate_point's, the rest the reference
    # kernel's (c_curve's docstring).
    pose, driver = exported[key]
    s = pose.orientation
    t = travels(s, m=400, seed=1)
    got = driver.run(t)
    frames = {"b": "body", "s": "space"}
    for k, x in enumerate(t.tolist()):
        assert np.array_equal(got["rotation"][1][k], s(x).as_quat()), x
        assert np.array_equal(got["rate1b"][1][k], s(x, 1)), x
        for name in ("rate1s", "rate2b", "rate2s"):
            order, frame = int(name[4]), frames[name[5]]
            assert np.array_equal(got[name][1][k], reference_kernel(s, x, order, frame)), (name, x)
        if pose.has_position:
            for order in range(3):
                assert np.array_equal(got[f"wc{order}"][1][k], pose.wheel_centre(x, order))
    # the library's scalar order-2 body path (evaluate_point_jet) is other operations: the
    # bound of the C against the vectorised library above (1e-12 of the rates' size)
    scalar = np.array([s(x, 2) for x in t.tolist()])
    assert np.max(np.abs(got["rate2b"][1] - scalar)) <= 1e-12 * np.max(np.abs(scalar))


@pytest.mark.parametrize("key", ["sedan", "design", "free"])
def test_rates_are_the_derivatives_of_the_c_rotation(exported, key):
    # Five-point central differences of the C's own outputs inside each segment (the
    # curve is analytic there, C2 across knots): the body rate w = 2 vec(q* dq/dt), its
    # derivative, the space rate R w, the wheel centre's derivatives.
    pose, driver = exported[key]
    knots = pose.orientation.times
    t = np.concatenate([knots[:-1] + f * np.diff(knots) for f in (0.3, 0.5, 0.7)])
    h = 0.002 * np.tile(np.diff(knots), 3)
    at = {d: driver.run(t + d * h) for d in (-2, -1, 0, 1, 2)}

    def fd(name):
        v = {d: at[d][name][1] for d in at}
        return (8 * (v[1] - v[-1]) - (v[2] - v[-2])) / (12 * h[:, None])

    q = at[0]["rotation"][1]
    dq = fd("rotation")
    # 2 conj(q) dq, vector part (scalar-last)
    w = 2 * (q[:, 3:4] * dq[:, :3] - dq[:, 3:4] * q[:, :3] - np.cross(q[:, :3], dq[:, :3]))
    rate, acc = at[0]["rate1b"][1], at[0]["rate2b"][1]
    print(key, np.max(np.abs(w - rate)) / np.max(np.abs(rate)),
          np.max(np.abs(fd("rate1b") - acc)) / np.max(np.abs(acc)))
    assert np.max(np.abs(w - rate)) <= 1e-8 * np.max(np.abs(rate))
    assert np.max(np.abs(fd("rate1b") - acc)) <= 1e-8 * np.max(np.abs(acc))
    space = pose.orientation(t).apply(rate)
    assert np.max(np.abs(space - at[0]["rate1s"][1])) <= 1e-14 * np.max(np.abs(rate))
    if pose.has_position:
        for k in (1, 2):
            d = fd(f"wc{k - 1}")
            print(k, np.max(np.abs(d - at[0][f"wc{k}"][1])) / np.max(np.abs(d)))
            assert np.max(np.abs(d - at[0][f"wc{k}"][1])) <= 1e-8 * np.max(np.abs(d))


def test_alignment_is_the_suspension_formula_and_the_table(exported):
    # camber = atan2(-a_z, hypot(a_x, a_y)), toe = atan2(a_x, a_y) of a = R a0
    # (SuspensionCorner.alignment_deg); at the designed table's nodes its exact columns.
    for key in ("sedan", "design"):
        pose, driver = exported[key]
        t = travels(pose.orientation, m=2000)
        status, v = driver.run(t)["alignment"]
        assert np.all(status == 0)
        a = pose.orientation(t).as_matrix() @ np.array([0.0, 1.0, 0.0])
        camber = np.degrees(np.arctan2(-a[:, 2], np.hypot(a[:, 0], a[:, 1])))
        toe = np.degrees(np.arctan2(a[:, 0], a[:, 1]))
        assert np.max(np.abs(v[:, 0] - camber)) <= 1e-12
        assert np.max(np.abs(v[:, 1] - toe)) <= 1e-12
    exact = pd.read_csv(HERE / "data/sedan_design_n8.csv", comment="#")
    status, v = exported["design"][1].run(exact["travel_mm"].to_numpy())["alignment"]
    assert np.all(status == 0)
    assert np.max(np.abs(v[:, 0] - exact["camber_deg"])) <= 1e-10
    assert np.max(np.abs(v[:, 1] - exact["toe_deg"])) <= 1e-10


def test_nan_and_out_of_range_give_nan_and_a_status(exported):
    pose, driver = exported["sedan"]
    lo, hi = pose.times[0], pose.times[-1]
    cases = {math.nan: 1, math.inf: 1, -math.inf: 1, np.nextafter(lo, -np.inf): 2,
             hi + 1e-9: 2, 1e300: 2}  # fmt: skip
    got = driver.run(list(cases))
    for name, (status, values) in got.items():
        assert status.tolist() == list(cases.values()), name
        assert np.all(np.isnan(values)), name
    for t in cases:
        with pytest.raises(ValueError):
            pose.orientation(t)
    # the same through ctypes, and the arguments that do not exist
    assert driver.call("rotation", 0.0, n=4)[0] == 0
    for order, frame in ((0, 0), (3, 0), (1, 2), (-1, 1)):
        status, v = driver.call("rate", 0.0, order, frame)
        assert status == 4 and np.all(np.isnan(v))
    for order in (-1, 3):
        status, v = driver.call("wheel_center", 0.0, order)
        assert status == 4 and np.all(np.isnan(v))


def test_extrapolation_follows_the_spline(exported):
    for key in ("bare", "free"):
        pose, driver = exported[key]
        s = pose.orientation
        lo, hi = s.times[0], s.times[-1]
        span = hi - lo
        t = np.concatenate([np.linspace(lo - 0.3 * span, lo, 50),
                            np.linspace(hi, hi + 0.3 * span, 50)])  # fmt: skip
        got, want = driver.run(t), library(pose, t)
        assert np.all(got["rotation"][0] == 0)
        assert np.max(angle(got["rotation"][1], want["rotation"])) <= 1e-15
        for name in ("rate1b", "rate2s"):
            ref = want[name]
            assert np.max(np.abs(got[name][1] - ref)) <= 1e-12 * np.max(np.abs(ref))
        # so far out that the end polynomials overflow: status 3, the library's ValueError
        far = driver.run([1e300, -1e300])
        assert far["rotation"][0].tolist() == [3, 3]
        assert np.all(np.isnan(far["rotation"][1]))
        with pytest.raises(ValueError, match="too far"):
            s(1e300)


@pytest.mark.parametrize("key", ["sedan", "free"])
def test_literals_round_trip_bit_for_bit(tables, key):
    import json

    doc = json.loads(tables[key].read_text())
    pose = PoseSpline.load(tables[key])
    s = pose.orientation
    got = c_arrays(c_sources(pose, "t")["t.c"])
    want = {
        "t_times": doc["times"],
        "t_knots": doc["knots"],
        "t_controls": doc["state"]["controls"],
        "t_links": doc["state"]["links"],
        "t_segments": s._fast._table,
        "t_basis": s._coeffs,
    }
    if pose.has_position:
        want["t_wheel_center_coefficients"] = doc["metadata"]["pose"]["position"]["coefficients"]
        want["t_spin_axis"] = [0.0, 1.0, 0.0]
    assert set(got) == set(want)
    for name, ref in want.items():
        ref = np.asarray(ref, dtype=float).ravel()
        assert got[name].view(np.int64).tolist() == ref.view(np.int64).tolist(), name


def test_strict_compile_and_no_symbols_beyond_the_prefix(tmp_path, tables):
    to_c(PoseSpline.load(tables["sedan"]), tmp_path, "sedan")
    obj = compile_c([tmp_path / "sedan.c"], tmp_path / "sedan.o", "-c")
    import subprocess

    nm = subprocess.run(["nm", "-g", "--defined-only", str(obj)], capture_output=True,
                        text=True, check=True).stdout  # fmt: skip
    names = {line.split()[-1] for line in nm.splitlines() if line.strip()}
    assert names and all(n.startswith("sedan_") for n in names), names
    assert {"sedan_rotation", "sedan_rate", "sedan_wheel_center", "sedan_alignment"} <= names
    assert CC  # cc or gcc
