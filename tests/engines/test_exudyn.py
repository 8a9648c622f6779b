"""The Exudyn rebuild against the exact truth; the truth check with and without it."""

import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from quatspline.engines.truth_check import (
    TRUTH_CHECK_COLUMNS,
    TruthCheckError,
    check_truth,
    raise_on_failure,
)
from quatspline.metrics import angle_between
from quatspline.suspension import load_model, truth_table

CONFIG_DIR = Path(__file__).resolve().parents[2] / "configs" / "suspension"
GEOMETRIES = ("hmmwv_front", "sedan", "generic", "bmw_e90_front")
TRAVEL = np.linspace(-80.0, 80.0, 41)


@pytest.fixture(scope="module", params=GEOMETRIES)
def model(request):
    return load_model(CONFIG_DIR / f"{request.param}.yaml")


@pytest.fixture
def no_exudyn(monkeypatch):
    """Make ``import exudyn`` fail, as on an install without the study extra."""
    for name in [m for m in sys.modules if m == "exudyn" or m.startswith("exudyn.")]:
        monkeypatch.delitem(sys.modules, name)
    monkeypatch.setitem(sys.modules, "exudyn", None)


def test_engine_agrees_with_the_truth(model, tmp_path, monkeypatch):
    ex = pytest.importorskip("quatspline.engines.exudyn")
    pytest.importorskip("exudyn")
    monkeypatch.chdir(tmp_path)
    poses = ex.ExudynCorner(model.geometry).solve(TRAVEL)
    assert list(tmp_path.iterdir()) == []  # Exudyn writes no solution files
    exact = model.pose(TRAVEL)
    # the targets; measured ~1e-15 rad and ~3e-13 mm (Newton to 1e-14 in metres)
    assert angle_between(exact.rotation, poses.rotation).max() <= 1e-12
    assert np.linalg.norm(exact.wheel_center - poses.wheel_center, axis=1).max() <= 1e-9
    np.testing.assert_array_equal(poses.travel, TRAVEL)
    assert np.all(poses.iterations >= 1)


def test_engine_agrees_with_the_steered_truth(model):
    # Travel x rack (the steered corner): the tie rod's ground point moved along the
    # rack axis in the Exudyn model, the exact chain of quatspline.suspension.steering.
    ex = pytest.importorskip("quatspline.engines.exudyn")
    pytest.importorskip("exudyn")
    tt, rr = np.meshgrid(np.linspace(-80.0, 80.0, 9), np.linspace(-60.0, 60.0, 7), indexing="ij")
    t, r = tt.ravel(), rr.ravel()
    poses = ex.ExudynCorner(model.geometry).solve(t, r)
    exact = model.pose(t, r)
    # measured <= 4e-14 rad and 2e-12 mm on the four geometries
    assert angle_between(exact.rotation, poses.rotation).max() <= 1e-12
    assert np.linalg.norm(exact.wheel_center - poses.wheel_center, axis=1).max() <= 1e-9
    # the rack matters: the steered poses are far from the un-steered ones
    assert angle_between(model.pose(t).rotation, poses.rotation).max() > 0.1
    with pytest.raises(ValueError, match="rack must be a 1-D array"):
        ex.ExudynCorner(model.geometry).solve(t, r[:-1])


def test_engine_order_of_travels_does_not_matter(model):
    ex = pytest.importorskip("quatspline.engines.exudyn")
    pytest.importorskip("exudyn")
    t = np.array([60.0, -75.0, 0.0, 12.5, -3.0])
    a = ex.ExudynCorner(model.geometry).solve(t)
    b = model.pose(t)
    assert angle_between(a.rotation, b.rotation).max() <= 1e-12


def test_engine_is_a_real_check():
    # a geometry the truth was not computed for: the engine's poses then differ
    ex = pytest.importorskip("quatspline.engines.exudyn")
    pytest.importorskip("exudyn")
    m = load_model(CONFIG_DIR / "bmw_e90_front.yaml")
    d = dict(m.geometry.hardpoints)
    d["tie_rod_inner"] = d["tie_rod_inner"] + np.array([0.0, 0.0, 1.0])  # 1 mm higher rack
    other = type(m.geometry)(
        name="moved", source="test", units_published="mm", hardpoints=d, mechanism="macpherson"
    )
    poses = ex.ExudynCorner(other).solve(TRAVEL)
    assert angle_between(m.pose(TRAVEL).rotation, poses.rotation).max() > 1e-5


def test_engine_rejects_bad_input():
    ex = pytest.importorskip("quatspline.engines.exudyn")
    pytest.importorskip("exudyn")
    m = load_model(CONFIG_DIR / "hmmwv_front.yaml")
    with pytest.raises(ValueError, match="tolerance"):
        ex.ExudynCorner(m.geometry, tolerance=0.0)
    corner = ex.ExudynCorner(m.geometry)
    with pytest.raises(ValueError, match="1-D array of finite"):
        corner.solve([[0.0]])
    with pytest.raises(ValueError, match="1-D array of finite"):
        corner.solve([np.nan])


def test_engine_beyond_reach_raises_convergence_error():
    from quatspline.errors import ConvergenceError

    ex = pytest.importorskip("quatspline.engines.exudyn")
    pytest.importorskip("exudyn")
    m = load_model(CONFIG_DIR / "sedan.yaml")
    _, hi = m.travel_limits()
    with pytest.raises(ConvergenceError, match="did not converge"):
        ex.ExudynCorner(m.geometry).solve(np.array([hi + 200.0]))


def test_truth_check_passes_and_fails(model):
    pytest.importorskip("exudyn")
    truth = truth_table(model, n_samples=25)
    row, seconds = check_truth(model.geometry, truth, 1e-12, 1e-9)
    assert list(row.columns) == list(TRUTH_CHECK_COLUMNS)
    r = row.iloc[0]
    assert r.status == "passed" and r.travels_checked == 25 and seconds > 0.0
    assert r.max_angle_diff_rad <= 1e-12 and r.max_wheel_center_diff_mm <= 1e-9
    assert r.mechanism == model.geometry.mechanism and r.engine.startswith("exudyn 1.")
    raise_on_failure(row)
    # a truth table that is wrong by 1e-9 rad in one sample fails, with a message
    bad = truth.copy()
    bad.loc[7, ["qx", "qy", "qz", "qw"]] = bad.loc[
        7, ["qx", "qy", "qz", "qw"]
    ].to_numpy() + np.array([1e-9, 0.0, 0.0, 0.0])
    row, _ = check_truth(model.geometry, bad, 1e-12, 1e-9)
    assert row.iloc[0].status == "failed"
    with pytest.raises(TruthCheckError, match=rf"{model.geometry.name} .*max angle difference"):
        raise_on_failure(row)


def test_truth_check_without_exudyn_is_skipped_not_passed(no_exudyn):
    from quatspline.engines import exudyn as ex

    assert not ex.available()
    m = load_model(CONFIG_DIR / "hmmwv_front.yaml")
    with pytest.raises(ImportError, match="pip install"):
        ex.ExudynCorner(m.geometry)
    row, seconds = check_truth(m.geometry, truth_table(m, n_samples=10), 1e-12, 1e-9)
    r = row.iloc[0]
    assert r.status == "skipped" and r.travels_checked == 0 and np.isnan(seconds)
    assert np.isnan(r.max_angle_diff_rad) and "not installed" in r.engine
    raise_on_failure(row)  # skipped is no failure, but never "passed"


def _reference(tmp_path, geometry, check=True):
    from quatspline.study.steps import reference

    out = tmp_path / geometry
    reference(
        CONFIG_DIR / f"{geometry}.yaml",
        (-80.0, 80.0),
        20,
        [9],
        1e-12,
        out / "truth.csv",
        {("constant-angle", 9): out / "ca.csv", ("uniform", 9): out / "u.csv"},
        truth_check_csv=out / "check.csv" if check else None,
        truth_check_tol={"angle_tol_rad": 1e-12, "wheel_center_tol_mm": 1e-9},
    )
    return out


def test_reference_step_with_exudyn(tmp_path):
    pytest.importorskip("exudyn")
    from quatspline.study.steps import collect_truth_check

    outs = [_reference(tmp_path, g) for g in ("hmmwv_front", "bmw_e90_front")]
    collect_truth_check([o / "check.csv" for o in outs], tmp_path / "truth_check.csv")
    table = pd.read_csv(tmp_path / "truth_check.csv")
    assert list(table.geometry) == ["hmmwv_front", "bmw_e90_front"]
    assert list(table.mechanism) == ["double-wishbone", "macpherson"]
    assert (table.status == "passed").all() and (table.travels_checked == 20).all()


def test_reference_step_without_exudyn(tmp_path, no_exudyn):
    from quatspline.study.report.markdown import truth_check_section

    out = _reference(tmp_path, "bmw_e90_front")
    table = pd.read_csv(out / "check.csv")
    assert list(table.status) == ["skipped"]
    assert (out / "truth.csv").is_file() and (out / "ca.csv").is_file()
    intro, shown = truth_check_section(table)
    assert "NOT CHECKED" in intro and "passed" not in intro
    assert list(shown.status) == ["skipped"]


def test_failed_check_stops_the_collection(tmp_path):
    from quatspline.study.steps import collect_truth_check

    row = {c: 0 for c in TRUTH_CHECK_COLUMNS}
    row.update(
        geometry="x",
        mechanism="macpherson",
        status="failed",
        max_angle_diff_rad=1e-6,
        max_wheel_center_diff_mm=1e-3,
        angle_tol_rad=1e-12,
        wheel_center_tol_mm=1e-9,
        engine="exudyn",
    )
    pd.DataFrame([row]).to_csv(tmp_path / "x.csv", index=False)
    with pytest.raises(TruthCheckError, match="x \\(macpherson\\): max angle difference 1e-06"):
        collect_truth_check([tmp_path / "x.csv"], tmp_path / "truth_check.csv")
    assert not (tmp_path / "truth_check.csv").exists()


def test_report_section_states_the_agreement():
    from quatspline.study.report.markdown import truth_check_section

    rows = []
    for g, status, a in (("a", "passed", 2e-14), ("b", "skipped", np.nan)):
        row = {c: np.nan for c in TRUTH_CHECK_COLUMNS}
        row.update(
            geometry=g,
            mechanism="double-wishbone",
            status=status,
            max_angle_diff_rad=a,
            max_wheel_center_diff_mm=a,
            travels_checked=500 if status == "passed" else 0,
            angle_tol_rad=1e-12,
            wheel_center_tol_mm=1e-9,
        )
        rows.append(row)
    intro, shown = truth_check_section(pd.DataFrame(rows))
    assert "2e-14 rad" in intro and "1 of 1 geometries passed" in intro
    assert "NOT CHECKED (exudyn is not installed): b" in intro
    assert list(shown.columns)[:3] == ["geometry", "mechanism", "status"]
