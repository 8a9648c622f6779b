"""The FMU: a clean fmpy validation, both interfaces simulated against the library.

fmpy simulates the FMU with a travel input sweeping the whole range (co-simulation and
model exchange); every recorded output equals the library's evaluation at the recorded
travel (<= 1e-14 rad for the orientation, as the issue asks; the C reproduces the
library's per-point arithmetic, so the differences are in fact zero here).
"""

import shutil
import zipfile

import numpy as np
import pytest
from export_build import CC, compile_c, needs_cc

from quatspline.cli import main
from quatspline.export import to_fmu
from quatspline.pose import PoseSpline

fmpy = pytest.importorskip("fmpy")
from fmpy import read_model_description, simulate_fmu  # noqa: E402
from fmpy.validation import validate_fmu  # noqa: E402

pytestmark = needs_cc

OUTPUTS = ["qx", "qy", "qz", "qw", "wx", "wy", "wz", "ax", "ay", "az", "wc_x", "wc_y", "wc_z",
           "wc_dx", "wc_dy", "wc_dz", "wc_ddx", "wc_ddy", "wc_ddz", "camber", "toe"]  # fmt: skip
UNITS = {"w": "rad/mm", "a": "rad/mm2", "wc_": "mm", "wc_d": "mm/mm", "wc_dd": "1/mm"}


@pytest.fixture(scope="session")
def fmus(tables, tmp_path_factory):
    d = tmp_path_factory.mktemp("fmu")
    assert main(["export", str(tables["sedan"]), "--fmu", str(d / "sedan.fmu")]) == 0
    to_fmu(PoseSpline.load(tables["bare"]), d / "bare.fmu")
    return {"sedan": d / "sedan.fmu", "bare": d / "bare.fmu"}


def sweep(lo, hi):
    return np.array([(0.0, lo), (1.0, hi)], dtype=[("time", float), ("travel", float)])


def simulate(fmu, kind, lo, hi, outputs, **kw):
    return simulate_fmu(str(fmu), fmi_type=kind, input=sweep(lo, hi), output=["travel", *outputs],
                        stop_time=1.0, output_interval=1e-3, **kw)  # fmt: skip


def unit_of(name):
    if name in ("camber", "toe"):
        return "deg"
    if name[0] == "q":
        return None
    return UNITS[name[:-1]]


def test_model_description_is_valid_with_the_variables_and_units(fmus):
    assert validate_fmu(str(fmus["sedan"])) == []
    assert validate_fmu(str(fmus["bare"])) == []
    md = read_model_description(str(fmus["sedan"]))
    assert md.fmiVersion == "2.0"
    assert md.modelExchange.modelIdentifier == md.coSimulation.modelIdentifier == "sedan"
    names = [v.name for v in md.modelVariables]
    assert names == ["travel", *OUTPUTS]
    travel = md.modelVariables[0]
    assert (travel.causality, travel.unit, travel.min, travel.max) == ("input", "mm", "-80.0",
                                                                         "80.0")  # fmt: skip
    for v in md.modelVariables[1:]:
        assert v.causality == "output" and v.unit == unit_of(v.name), v.name
    units = {u.name: u for u in md.unitDefinitions}
    assert set(units) == {"mm", "rad/mm", "rad/mm2", "mm/mm", "1/mm", "deg"}
    assert units["rad/mm2"].baseUnit.m == -2 and units["rad/mm2"].baseUnit.factor == 1e6
    assert [u.variable.name for u in md.outputs] == OUTPUTS
    with zipfile.ZipFile(fmus["sedan"]) as zf:
        members = set(zf.namelist())
    assert {"sources/sedan.c", "sources/sedan.h", "sources/sedan_fmi2.c",
            "binaries/linux64/sedan.so", "modelDescription.xml"} == members  # fmt: skip
    files = [f for b in md.buildConfigurations for s in b.sourceFileSets for f in s.sourceFiles]
    assert files == ["sedan.c", "sedan_fmi2.c"]  # <SourceFiles> (fmpy reads one model's)
    bare = [v.name for v in read_model_description(str(fmus["bare"])).modelVariables]
    assert bare == ["travel", *OUTPUTS[:10]]


def reference(pose, t):
    s = pose.orientation
    out = dict(zip(("qx", "qy", "qz", "qw"), s(t).as_quat().T, strict=True))
    out |= dict(zip(("wx", "wy", "wz"), s(t, 1).T, strict=True))
    out |= dict(zip(("ax", "ay", "az"), s(t, 2).T, strict=True))
    if pose.has_position:
        for k, prefix in enumerate(("wc_", "wc_d", "wc_dd")):
            out |= dict(zip((prefix + a for a in "xyz"), pose.wheel_centre(t, k).T, strict=True))
    if pose.metadata and pose.metadata.get("spin_axis"):
        a = s(t).as_matrix() @ np.asarray(pose.metadata["spin_axis"])
        out["camber"] = np.degrees(np.arctan2(-a[:, 2], np.hypot(a[:, 0], a[:, 1])))
        out["toe"] = np.degrees(np.arctan2(a[:, 0], a[:, 1]))
    return out


@pytest.mark.parametrize("kind", ["CoSimulation", "ModelExchange"])
def test_simulated_outputs_equal_the_library(fmus, tables, kind):
    pose = PoseSpline.load(tables["sedan"])
    result = simulate(fmus["sedan"], kind, -80.0, 80.0, OUTPUTS)
    t = result["travel"]
    assert t.size > 900 and t.min() == -80.0 and t.max() >= 79.8
    want = reference(pose, t)
    q = np.stack([result[k] for k in ("qx", "qy", "qz", "qw")], axis=1)
    qr = np.stack([want[k] for k in ("qx", "qy", "qz", "qw")], axis=1)
    dot = np.abs(np.sum(q * qr, axis=1))
    cross = np.linalg.norm(q[:, 3:] * qr[:, :3] - qr[:, 3:] * q[:, :3]
                           - np.cross(q[:, :3], qr[:, :3]), axis=1)  # fmt: skip
    assert np.max(2 * np.arctan2(cross, dot)) <= 1e-14
    for name in OUTPUTS[4:]:
        scale = max(1.0, np.max(np.abs(want[name]))) if name[0] in "wa" else 1.0
        assert np.max(np.abs(result[name] - want[name])) <= 1e-12 * scale, name


def test_extrapolating_fmu_runs_beyond_the_range(fmus, tables):
    pose = PoseSpline.load(tables["bare"])
    lo, hi = pose.times[0], pose.times[-1]
    result = simulate(fmus["bare"], "ModelExchange", lo - 2.0, hi + 2.0, OUTPUTS[:10])
    t = result["travel"]
    assert t.min() < lo and t.max() > hi
    want = reference(pose, t)
    for name in OUTPUTS[:10]:
        assert np.max(np.abs(result[name] - want[name])) <= 1e-12 * max(1.0, np.max(np.abs(
            want[name]))), name  # fmt: skip


@pytest.mark.parametrize("kind", ["CoSimulation", "ModelExchange"])
def test_a_travel_out_of_range_is_an_error_with_a_logged_reason(fmus, kind):
    messages = []

    def logger(component, instance, status, category, message):
        messages.append((status, category.decode(), message.decode()))

    with pytest.raises(Exception, match="fmi2GetReal"):
        simulate(fmus["sedan"], kind, 0.0, 100.0, ["qx"], logger=logger)
    assert messages and messages[0][:2] == (3, "logStatusError")  # fmi2Error
    assert "outside the table's range" in messages[0][2] and "travel = 80." in messages[0][2]


def test_the_fmu_state_machine_refuses_wrong_calls(fmus, tables, tmp_path):
    from fmpy import extract
    from fmpy.fmi1 import FMICallException
    from fmpy.fmi2 import FMU2Slave

    md = read_model_description(str(fmus["sedan"]))
    unzipped = extract(str(fmus["sedan"]), str(tmp_path / "x"))
    fmu = FMU2Slave(guid=md.guid, unzipDirectory=unzipped, modelIdentifier="sedan",
                    instanceName="i")  # fmt: skip
    fmu.instantiate()
    with pytest.raises(FMICallException):
        fmu.getReal([1])  # before initialisation
    with pytest.raises(FMICallException):
        fmu.doStep(0.0, 0.1)  # before initialisation
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.setReal([0], [12.5])
    fmu.exitInitializationMode()
    with pytest.raises(FMICallException):
        fmu.setReal([1], [0.0])  # an output
    with pytest.raises(FMICallException):
        fmu.getReal([99])  # no such variable
    fmu.doStep(0.0, 0.1)
    q = fmu.getReal([1, 2, 3, 4])
    assert q == PoseSpline.load(tables["sedan"]).orientation(12.5).as_quat().tolist()
    assert fmu.getReal([0]) == [12.5]
    fmu.terminate()
    fmu.freeInstance()


def test_the_sources_inside_build_the_same_fmu(fmus, tmp_path):
    # As a user on another machine would: unzip, compile sources/ with the FMI 2 headers
    # (here fmpy's), replace the binary, simulate; the outputs are the same bits.
    from quatspline.export.compiler import fmi2_headers

    d = tmp_path / "unzipped"
    with zipfile.ZipFile(fmus["sedan"]) as zf:
        zf.extractall(d)
    src = d / "sources"
    binary = d / "binaries" / "linux64" / "sedan.so"
    binary.unlink()
    compile_c([src / "sedan.c", src / "sedan_fmi2.c"], binary, "-shared", "-fPIC",
              include=[fmi2_headers(), src])  # fmt: skip
    assert CC
    fresh = simulate(d, "CoSimulation", -80.0, 80.0, OUTPUTS)
    packed = simulate(fmus["sedan"], "CoSimulation", -80.0, 80.0, OUTPUTS)
    for name in ["travel", *OUTPUTS]:
        assert np.array_equal(fresh[name], packed[name]), name


def test_the_fmu_is_reproducible(tables, fmus, tmp_path):
    again = tmp_path / "sedan.fmu"
    assert main(["export", str(tables["sedan"]), "--fmu", str(again)]) == 0
    assert again.read_bytes() == fmus["sedan"].read_bytes()


def test_no_compiler_is_one_line_and_leaves_nothing(tables, tmp_path, monkeypatch, capsys):
    monkeypatch.setattr(shutil, "which", lambda name: None)
    target = tmp_path / "out" / "sedan.fmu"
    with pytest.raises(ValueError, match="install gcc"):
        to_fmu(PoseSpline.load(tables["sedan"]), target)
    assert main(["export", str(tables["sedan"]), "--fmu", str(target)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "install gcc" in err
    assert not target.exists() and list(tmp_path.rglob("*")) in ([], [tmp_path / "out"])
