"""The pipeline's steps for users' tables and the wheel-centre error, without Snakemake."""

import numpy as np
import pandas as pd
import pytest
from conftest import REPO

from quatspline.accuracy import measure_error
from quatspline.pose import PoseSpline
from quatspline.study.figures.tables import user_table_figures
from quatspline.study.studies.case import run_case
from quatspline.study.studies.user_tables import user_table
from quatspline.study.studies.variants import variant_grid
from quatspline.suspension import datapoints_table, truth_table, uniform_travel
from quatspline.tables import Table

GRID = {
    "variants": ["nonuniform", "uniform-travel", "uniform-index"],
    "boundaries": ["paper", "clamped", "not-a-knot"],
    "solvers": ["fixed-point", "newton"],
    "peers": ["scipy-slerp"],
}
ENTRY = {"name": "rig", "csv": str(REPO / "configs/tables/sedan_rig.csv")}
TRUTH = str(REPO / "configs/tables/sedan_rig_truth.csv")
INTERIOR = {"first": 3, "last_from_end": 4}


def _run(tmp_path, entry):
    out = {
        k: tmp_path / f"{k}.csv" for k in ("summary", "errors", "controls", "diagnostics", "check")
    }
    user_table(entry, GRID, 1e-14, {"newton": 50, "fixed-point": 2000}, INTERIOR, out)
    return {k: pd.read_csv(p) for k, p in out.items()}, out


def test_table_without_truth_gets_the_estimate_only(tmp_path):
    t, out = _run(tmp_path, ENTRY)
    assert t["errors"].empty and t["summary"].max_abs_err_rad.isna().all()
    # uniform-travel needs uniformly spaced points, clamped the end rates: neither applies
    assert set(t["summary"].variant) == {"nonuniform", "uniform-index", "scipy-slerp"}
    assert "clamped" not in set(t["summary"].boundary) and t["summary"].converged.all()
    assert list(t["check"].boundary) == ["paper", "not-a-knot"]
    assert t["check"].max_error_rad.isna().all()
    assert (t["check"].estimated_max_error_rad > 0).all()
    user_table_figures(ENTRY, GRID["boundaries"], out["diagnostics"], tmp_path / "fig")
    for f in ("check", "solver_convergence"):
        assert (tmp_path / "fig" / f"{f}.png").stat().st_size > 1000
    data = pd.read_csv(tmp_path / "fig" / "check.csv")
    assert data.measured_rad.isna().all() and len(data) == 2 * 39


def test_table_with_truth_measures_like_check(tmp_path):
    t, _ = _run(tmp_path, {**ENTRY, "truth": TRUTH})
    s = t["summary"]
    row = s[(s.variant == "nonuniform") & (s.boundary == "not-a-knot")].iloc[0]
    check = t["check"].set_index("boundary")
    assert row.max_abs_err_rad == check.loc["not-a-knot", "max_error_rad"]
    assert row.wc_max_err_mm == pytest.approx(check.loc["not-a-knot", "wc_max_err_mm"], rel=1e-15)
    assert 1 / 3 < check.estimate_ratio.min() and check.estimate_ratio.max() < 3


def test_case_wheel_centre_error_is_the_pose_splines(models):
    m = models["hmmwv_front"]
    truth = truth_table(m, n_samples=200)
    dp = datapoints_table(m, uniform_travel(17))
    specs = variant_grid(
        ["uniform-travel"], ["paper", "not-a-knot", "clamped"], ["newton"], ["scipy-slerp"]
    )
    tables = run_case(
        "h", 17, truth, {"uniform": dp, "constant-angle": dp}, specs, 1e-14, {"newton": 50}
    )
    tt = Table(
        "t",
        truth.travel_mm.to_numpy(),
        m.pose(truth.travel_mm.to_numpy()).rotation,
        truth[["wc_x", "wc_y", "wc_z"]].to_numpy(),
    )
    w = dp[["wx_body", "wy_body", "wz_body"]].to_numpy()
    v = dp[["wc_vx", "wc_vy", "wc_vz"]].to_numpy()
    tab = Table(
        "d",
        dp.travel_mm.to_numpy(),
        m.pose(dp.travel_mm.to_numpy()).rotation,
        dp[["wc_x", "wc_y", "wc_z"]].to_numpy(),
        w,
        v,
    )
    summary = tables.summary.set_index("boundary")
    for b in ("paper", "not-a-knot", "clamped"):
        rep = measure_error(PoseSpline.from_table(tab, b), tt)
        assert summary.loc[b, "wc_max_err_mm"] == pytest.approx(
            rep.max_wheel_centre_error_mm, rel=1e-12
        )
    assert np.isnan(summary.loc["none", "wc_max_err_mm"])  # peers: orientation only
    e = tables.errors
    assert e[e.variant == "scipy-slerp"].wc_err_mm.isna().all()
    assert (e[e.variant == "uniform-travel"].wc_err_mm >= 0).all()
