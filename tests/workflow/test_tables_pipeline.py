"""Users' tables in the pipeline: the example table in the small run, bad tables, no truth."""

import numpy as np
import pandas as pd
import pytest
from conftest import make_workdir, snakemake

from quatspline.accuracy import estimate_error
from quatspline.pose import PoseSpline
from quatspline.tables import read_table


def test_example_table_runs_in_the_small_run(small_run, monkeypatch):
    # The same solve path as the pipeline's jobs (config compiled_solves: false), so that
    # the estimates below are the same numbers, not the same to rounding.
    monkeypatch.setenv("QUATSPLINE_COMPILED", "0")
    res = small_run / "results"
    check = pd.read_csv(res / "tables.csv")
    assert list(check.boundary) == ["paper", "natural", "not-a-knot"]  # clamped: no end rates
    table = read_table(small_run / "configs/tables/sedan_rig.csv")
    truth = read_table(small_run / "configs/tables/sedan_rig_truth.csv")
    for row in check.itertuples():
        est = estimate_error(table, row.boundary)
        assert row.estimated_max_error_rad == est.max_error_rad
        assert 1 / 3 < row.estimate_ratio < 3
        fit = PoseSpline.from_table(table, row.boundary)
        x = truth.travel
        dist = np.linalg.norm(fit.wheel_centre(x) - truth.wheel_centre, axis=1).max()
        assert row.wc_max_err_mm == pytest.approx(dist, rel=1e-15)
    summary = pd.read_csv(res / "tables/sedan_rig/summary.csv")
    assert set(summary.variant) >= {"nonuniform", "uniform-index", "scipy-slerp"}
    assert set(summary.sampling) == {"table"} and summary.converged.all()
    nu = summary[(summary.variant == "nonuniform") & (summary.solver == "newton")]
    assert nu.set_index("boundary").max_abs_err_rad.to_dict() == pytest.approx(
        check.set_index("boundary").max_error_rad.to_dict(), rel=1e-15
    )
    for f in ("check", "solver_convergence", "fig3_error", "boundary_conditions", "knots"):
        for ext in ("png", "pdf", "csv"):
            assert (res / f"figures/tables/sedan_rig/{f}.{ext}").stat().st_size > 500
    report = (res / "report.md").read_text()
    assert "## Your own tables: estimated and measured error" in report
    assert "| sedan_rig | 40 | not-a-knot |" in report
    assert "wheel centre max err (mm)" in report


def test_table_without_truth_dry_run_and_its_estimate(tmp_path):
    entry = {"name": "rig", "csv": "configs/tables/sedan_rig.csv"}
    work = make_workdir(tmp_path, tables=[entry])
    proc = snakemake("-n", "--cores", "1", cwd=work)
    out = proc.stdout + proc.stderr
    assert "user_table " in out and "user_table_figures" in out
    assert "user_table_error_figures" not in out


@pytest.mark.parametrize(
    "tables, match",
    [
        ([{"name": "a", "csv": "configs/tables/nope.csv"}], "config key 'tables[0]' (a): "),
        (
            [{"name": "a", "csv": "configs/tables/sedan_rig.csv", "options": {"euler": "xyz"}}],
            "missing column 'euler_1'",
        ),
        (
            [{"name": "a", "csv": "configs/tables/sedan_rig.csv"}] * 2,
            "config key 'tables': name 'a' appears more than once",
        ),
        ([{"name": "a b", "csv": "x.csv"}], "does not match"),
    ],
)
def test_bad_table_config_stops_before_any_job(tmp_path, tables, match):
    work = make_workdir(tmp_path, tables=tables)
    proc = snakemake("--cores", "1", cwd=work, check=False)
    assert proc.returncode != 0
    assert match in proc.stdout + proc.stderr
    assert not (work / "results").exists()
