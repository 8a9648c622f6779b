"""The exported C of a steered map (travel x rack) against the library, and its FMU.

The real map configs/tables/bmw_e90_map.csv (25 x 13, wheel centre) fitted with
`quatspline fit --spin-axis 0 1 0`. Tolerances as for a curve (test_c_curve.py): the
orientation <= 1e-15 rad from the vectorised evaluation, rates 1e-12 of their largest
magnitude, the wheel centre 1e-12 mm; and bit for bit where the C repeats the library's
operations on the same libm: the per-point rotation, the jets' rates, the B-spline.
"""

import re
import zipfile

import numpy as np
import pytest
from export_build import MAP_ORDERS, MapDriver, angle, c_arrays, needs_cc

from quatspline.cli import main
from quatspline.export import c_sources
from quatspline.pose import PoseSurface

pytestmark = needs_cc


@pytest.fixture(scope="module")
def exported(map_file, tmp_path_factory):
    d = tmp_path_factory.mktemp("c_map")
    assert main(["export", str(map_file), "--c", str(d), "--name", "bmw"]) == 0
    return PoseSurface.load(map_file), MapDriver(d, "bmw")


def pairs(s, m=5000, seed=0):
    """Random pairs on the grid, the nodes, the corners."""
    rng = np.random.default_rng(seed)
    tt, rr = np.meshgrid(s.travel, s.rack, indexing="ij")
    t = np.concatenate([rng.uniform(s.travel[0], s.travel[-1], m), tt.ravel()])
    r = np.concatenate([rng.uniform(s.rack[0], s.rack[-1], m), rr.ravel()])
    return t, r


def test_c_equals_the_library(exported):
    pose, driver = exported
    s = pose.orientation
    t, r = pairs(s)
    got = driver.run(t, r)
    for key, (status, _) in got.items():
        assert np.all(status == 0), key
    q = got["rotation"][1]
    assert np.max(angle(q, s(t, r).as_quat())) <= 1e-15
    for order in MAP_ORDERS:
        for frame in ("body", "space"):
            ref = s(t, r, order, frame)
            values = got[("rate", order, frame)][1]
            assert np.max(np.abs(values - ref)) <= 1e-12 * np.max(np.abs(ref)), (order, frame)
            assert np.array_equal(values, ref), (order, frame)  # the jets, operation for operation
    for order in [(0, 0), *MAP_ORDERS]:
        ref = pose.wheel_centre(t, r, order)
        values = got[("wc", order)][1]
        assert np.max(np.abs(values - ref)) <= 1e-12, order
        assert np.array_equal(values, ref), order  # scipy's NdBSpline arithmetic
    a = s(t, r).as_matrix() @ np.array([0.0, 1.0, 0.0])
    camber = np.degrees(np.arctan2(-a[:, 2], np.hypot(a[:, 0], a[:, 1])))
    toe = np.degrees(np.arctan2(a[:, 0], a[:, 1]))
    alignment = got["alignment"][1]
    assert np.max(np.abs(alignment[:, 0] - camber)) <= 1e-12
    assert np.max(np.abs(alignment[:, 1] - toe)) <= 1e-12


def test_the_rotation_is_the_per_point_path_bit_for_bit(exported):
    pose, driver = exported
    s = pose.orientation
    t, r = pairs(s, m=300, seed=1)
    q = driver.run(t, r)["rotation"][1]
    for k, (a, b) in enumerate(zip(t.tolist(), r.tolist(), strict=True)):
        assert np.array_equal(q[k], s(a, b).as_quat()), (a, b)


def test_rates_are_the_derivatives_of_the_c_rotation(exported):
    # Five-point differences inside grid cells (the surface is analytic there).
    pose, driver = exported
    s = pose.orientation
    ct = s.travel[:-1] + 0.4 * np.diff(s.travel)
    cr = s.rack[:-1] + 0.6 * np.diff(s.rack)
    t, r = (x.ravel() for x in np.meshgrid(ct, cr, indexing="ij"))
    ht, hr = 0.002 * (s.travel[1] - s.travel[0]), 0.002 * (s.rack[1] - s.rack[0])

    def fd(key, along):
        dt, dr = (ht, 0.0) if along == "t" else (0.0, hr)
        v = {d: driver.run(t + d * dt, r + d * dr)[key][1] for d in (-2, -1, 1, 2)}
        return (8 * (v[1] - v[-1]) - (v[2] - v[-2])) / (12 * (dt + dr))

    at = driver.run(t, r)
    q = at["rotation"][1]

    def body(dq):  # 2 vec(conj(q) dq)
        return 2 * (q[:, 3:4] * dq[:, :3] - dq[:, 3:4] * q[:, :3] - np.cross(q[:, :3], dq[:, :3]))

    cases = {
        (1, 0): body(fd("rotation", "t")),
        (0, 1): body(fd("rotation", "r")),
        (2, 0): fd(("rate", (1, 0), "body"), "t"),
        (1, 1): fd(("rate", (1, 0), "body"), "r"),
        (0, 2): fd(("rate", (0, 1), "body"), "r"),
    }
    for order, want in cases.items():
        values = at[("rate", order, "body")][1]
        assert np.max(np.abs(values - want)) <= 1e-7 * np.max(np.abs(values)), order
    for order, (base, along) in {(1, 0): ((0, 0), "t"), (0, 1): ((0, 0), "r"),
                                 (1, 1): ((1, 0), "r"), (0, 2): ((0, 1), "r")}.items():  # fmt: skip
        want = fd(("wc", base), along)
        values = at[("wc", order)][1]
        assert np.max(np.abs(values - want)) <= 1e-7 * np.max(np.abs(values)), order


def test_statuses(exported):
    pose, driver = exported
    s = pose.orientation
    t = [np.nan, 0.0, np.inf, s.travel[-1] + 1e-9, 0.0, s.travel[0], s.travel[-1]]
    r = [0.0, np.nan, 0.0, 0.0, s.rack[0] - 1e-9, s.rack[0], s.rack[-1]]
    got = driver.run(t, r)
    for key, (status, values) in got.items():
        assert status.tolist() == [1, 1, 1, 2, 2, 0, 0], key
        assert np.all(np.isnan(values[:5])) and np.all(np.isfinite(values[5:])), key


def test_literals_round_trip_bit_for_bit(map_file):
    import json

    doc = json.loads(map_file.read_text())
    pose = PoseSurface.load(map_file)
    s = pose.orientation
    got = c_arrays(c_sources(pose, "m")["m.c"])
    pos = doc["metadata"]["pose"]["position"]
    want = {
        "m_travel": doc["travel"], "m_rack": doc["rack"],
        "m_controls": doc["state"]["controls"], "m_links": doc["state"]["links"],
        "m_inner": s._table._inner, "m_outer": s._table._outer,
        "m_travel_basis": s._t.coeffs, "m_rack_basis": s._r.coeffs,
        "m_wc_knots_t": pos["knots"][0], "m_wc_knots_r": pos["knots"][1],
        "m_wc_coefficients": pos["coefficients"], "m_spin_axis": [0.0, 1.0, 0.0],
    }  # fmt: skip
    assert set(want) <= set(got)
    for name, ref in want.items():
        ref = np.asarray(ref, dtype=float).ravel()
        assert got[name].view(np.int64).tolist() == ref.view(np.int64).tolist(), name


@pytest.mark.parametrize("kind", ["CoSimulation", "ModelExchange"])
def test_the_map_fmu(map_file, tmp_path, kind):
    fmpy = pytest.importorskip("fmpy")
    from fmpy.validation import validate_fmu

    fmu = tmp_path / "bmw.fmu"
    assert main(["export", str(map_file), "--fmu", str(fmu)]) == 0
    assert validate_fmu(str(fmu)) == []
    md = fmpy.read_model_description(str(fmu))
    assert [v.name for v in md.modelVariables[:2]] == ["travel", "rack"]
    assert md.modelVariables[1].unit == "mm" and md.modelVariables[1].causality == "input"
    with zipfile.ZipFile(fmu) as zf:
        assert re.search(r"int bmw_rate\(double t, double r, int order_t, int order_r",
                         zf.read("sources/bmw.h").decode())  # fmt: skip
    pose = PoseSurface.load(map_file)
    s = pose.orientation
    signal = np.array([(0.0, -80.0, -60.0), (1.0, 80.0, 60.0)],
                      dtype=[("time", float), ("travel", float), ("rack", float)])  # fmt: skip
    names = ["qx", "qy", "qz", "qw", "wx", "wy", "wz", "ax", "ay", "az", "wc_x", "wc_dy",
             "wc_ddz", "camber", "toe"]  # fmt: skip
    res = fmpy.simulate_fmu(str(fmu), fmi_type=kind, input=signal, stop_time=1.0,
                            output=["travel", "rack", *names], output_interval=1e-3)  # fmt: skip
    t, r = res["travel"], res["rack"]
    assert t.size > 900 and r.min() == -60.0
    q = np.stack([res[k] for k in ("qx", "qy", "qz", "qw")], axis=1)
    assert np.max(angle(q, s(t, r).as_quat())) <= 1e-14
    w = np.stack([res[k] for k in ("wx", "wy", "wz")], axis=1)
    assert np.array_equal(w, s(t, r, (1, 0)))
    acc = np.stack([res[k] for k in ("ax", "ay", "az")], axis=1)
    assert np.array_equal(acc, s(t, r, (2, 0)))
    assert np.array_equal(res["wc_dy"], pose.wheel_centre(t, r, (1, 0))[:, 1])
    assert np.array_equal(res["wc_ddz"], pose.wheel_centre(t, r, (2, 0))[:, 2])
