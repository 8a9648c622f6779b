import json
import shutil
import subprocess

import numpy as np
import pandas as pd
import pytest
from conftest import REPO, SMALL, make_workdir, snakemake

from quatspline import QuaternionBSpline, angle_between
from quatspline.study.recordings.fit_case import read_orientations
from quatspline.study.studies.error_measure import mean_spacing_angle
from quatspline.study.studies.variants import rotations_of

pytestmark = pytest.mark.pipeline


def test_dry_run_of_the_default_config():
    proc = snakemake("-n", "--forceall", "--cores", "2", cwd=REPO)
    assert "fit_case" in proc.stdout and "report" in proc.stdout


def test_small_run_writes_every_output(small_run):
    for g in SMALL["geometries"]:
        assert (small_run / f"results/truth/{g}.csv").is_file()
        for n in SMALL["n_points"]:
            for s in ("constant-angle", "uniform"):
                assert (small_run / f"results/datapoints/{g}/{s}_n{n}.csv").is_file()
            assert (small_run / f"results/rerun/{g}_n{n}.rrd").stat().st_size > 10_000
        for f in (
            "fig2_spacing",
            "fig3_error",
            "fig4_error_zoom",
            "boundary_conditions",
            "knots",
            "solver_convergence",
            "peers",
        ):
            for ext in ("png", "pdf", "csv"):
                assert (small_run / f"results/figures/{g}/{f}.{ext}").stat().st_size > 1000
    for f in ("geometries", "convergence", "robustness", "fig3_error"):
        assert (small_run / f"results/figures/{f}.png").is_file()
    report = (small_run / "results/report.md").read_text()
    assert "## Claims" in report and "reproduced" in report
    env = json.loads((small_run / "results/environment.json").read_text())
    assert env["numpy"] == np.__version__ and env["rerun-sdk"]


def test_summary_agrees_with_the_library(small_run):
    summary = pd.read_csv(small_run / "results/summary.csv")
    want = {
        "geometry",
        "n",
        "variant",
        "boundary",
        "solver",
        "theta_deg",
        "max_err",
        "interior_max_err",
        "rms_err",
        "argmax_travel_mm",
        "iterations",
        "residual_rad",
        "fit_seconds",
        "converged",
    }
    assert want <= set(summary.columns)
    assert set(summary.geometry) == set(SMALL["geometries"])
    truth = pd.read_csv(small_run / "results/truth/hmmwv_front.csv")
    dp = pd.read_csv(small_run / "results/datapoints/hmmwv_front/constant-angle_n13.csv")
    data = rotations_of(dp)
    s = QuaternionBSpline(dp.travel_mm.to_numpy(), data, boundary="natural", solver="newton")
    te = angle_between(rotations_of(truth), s(truth.travel_mm.to_numpy())) / mean_spacing_angle(
        data
    )
    row = summary[
        (summary.geometry == "hmmwv_front")
        & (summary.n == 13)
        & (summary.variant == "nonuniform")
        & (summary.boundary == "natural")
        & (summary.solver == "newton")
    ].iloc[0]
    # Same data, same code path: equal to rounding of the CSV round trip.
    assert row.max_err == pytest.approx(te.max(), rel=1e-12)
    assert row.argmax_travel_mm == pytest.approx(truth.travel_mm[np.argmax(te)])
    assert bool(row.converged)


def test_recording_holds_the_truth_orientations(small_run):
    truth = pd.read_csv(small_run / "results/truth/sedan.csv")
    t, q = read_orientations(small_run / "results/rerun/sedan_n13.rrd")
    np.testing.assert_array_equal(t, np.round(truth.travel_mm.to_numpy() * 1000).astype(int))
    # rerun stores float32: agreement to float32 rounding of unit quaternion components.
    np.testing.assert_allclose(q, truth[["qx", "qy", "qz", "qw"]].to_numpy(), atol=1.2e-7)


def test_second_run_does_nothing(small_run):
    proc = snakemake("-n", "--cores", "2", cwd=small_run)
    assert "Nothing to be done" in proc.stdout + proc.stderr


@pytest.mark.parametrize(
    "override,match",
    [
        (
            {"geometries": ["hmmwv_front", "nope"]},
            "config key 'geometries': unknown geometry 'nope'",
        ),
        ({"n_points": [3, 33]}, "config key 'n_points': boundary 'not-a-knot' needs n >= 4"),
        ({"travel_range": [-500.0, 80.0]}, "config key 'travel_range'"),
        ({"boundaries": ["paper", "periodic"]}, "periodic"),
        ({"paper_geometry": "sedan", "geometries": ["hmmwv_front"]}, "config key 'paper_geometry'"),
        (
            {"design": {**SMALL["design"], "skip": [["constant-angle", "paper"]]}},
            "config key 'design': the paper's method",
        ),
        ({"design": {**SMALL["design"], "tolerances": [0.0]}}, "design"),
        (
            {"maps": {**SMALL["maps"], "rack_range": [-60.0, 400.0]}},
            "config key 'maps.rack_range': geometry 'hmmwv_front' cannot reach travel",
        ),
        (
            {"maps": {**SMALL["maps"], "grids": [[9, 3]]}},
            "config key 'maps.grids': [9, 3] has 3 rack points; the rack boundary 'not-a-knot'",
        ),
        ({"maps": {**SMALL["maps"], "peers": ["spline-of-the-week"]}}, "config key 'maps.peers"),
    ],
)
def test_invalid_config_stops_before_any_job(tmp_path, override, match):
    work = make_workdir(tmp_path, **override)
    proc = snakemake("--cores", "1", cwd=work, check=False)
    assert proc.returncode != 0
    assert match in proc.stdout + proc.stderr
    assert not (work / "results").exists()


def test_a_geometry_name_must_match_its_file(tmp_path):
    work = make_workdir(tmp_path)
    path = work / "configs/suspension/sedan.yaml"
    path.write_text(path.read_text().replace("name: sedan", "name: sedan_v2"))
    proc = snakemake("--cores", "1", "-n", cwd=work, check=False)
    assert proc.returncode != 0
    assert "says name: 'sedan_v2', but the file name makes it 'sedan'" in proc.stdout + proc.stderr


def test_a_partial_run_needs_its_own_results_directory(tmp_path):
    work = make_workdir(tmp_path)
    proc = snakemake("--cores", "1", "-n", "--config", "n_points=[33]", cwd=work, check=False)
    assert proc.returncode != 0
    out = proc.stdout + proc.stderr
    assert "config keys n_points differ from configs/config.yaml" in out
    assert "--config run=NAME" in out and len(out.splitlines()) < 12
    proc = snakemake("--cores", "1", "-n", "--config", "run=part", "n_points=[33]", cwd=work)
    assert "results/part/fits/hmmwv_front/n33/summary.csv" in proc.stdout
    assert "results/fits/" not in proc.stdout


def test_malformed_yaml_is_reported(tmp_path):
    work = make_workdir(tmp_path)
    (work / "configs" / "config.yaml").write_text("geometries: [hmmwv_front\n")
    proc = snakemake("--cores", "1", cwd=work, check=False)
    assert proc.returncode != 0
    assert "configs/config.yaml: malformed YAML at line 2" in proc.stdout + proc.stderr


def test_html_report_opens_on_the_study(small_run):
    snakemake("--cores", "1", "--report", "results/report.html", cwd=small_run)
    html = (small_run / "results/report.html").read_text(errors="replace")
    # The landing page: the study, where the results come from, the claims, headline figures;
    # categories by geometry and kind; tables as pages; every geometry's figures.
    for text in (
        "non-uniform quaternion spline interpolation in vehicle kinematics",
        "Where these results come from",
        "The paper's claims",
        "Headline figures",
        "HMMWV front (Chrono): the paper's stand-in",
        '"Sedan front (Chrono)"',
        "The paper's figures",
        "End conditions and knots",
        '"Studies"',
        "sedan/fig3_error.png",
        "claims.html",
        "summary.html",
    ):
        assert text in html, text
    landing = (small_run / "results/report/landing.rst").read_text()
    # fig3_error, fig4_error_zoom, peers, geometries, design_points_vs_tolerance,
    # map_convergence
    assert landing.count("data:image/png;base64") == 6
    assert "Steered corners (2-D maps)" in html  # the maps figures' subcategory


@pytest.mark.skipif(shutil.which("chromium") is None, reason="chromium is not installed")
def test_html_report_screenshot_shows_the_landing_page(small_run, tmp_path):
    import matplotlib.image as mpimg

    report = small_run / "results/report.html"
    if not report.is_file():
        snakemake("--cores", "1", "--report", "results/report.html", cwd=small_run)
    png = tmp_path / "report.png"
    subprocess.run(
        [
            "chromium",
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            f"--screenshot={png}",
            "--window-size=1400,1000",
            "--virtual-time-budget=10000",
            f"file://{report}",
        ],
        capture_output=True,
        timeout=120,
        check=True,
    )
    img = mpimg.imread(png)[:, 420:1000, :3].mean(axis=2)  # right of the menu, left of the graph
    dark = float((img < 0.4).mean())
    # Text of the description and the claims table: a few per cent of dark pixels; Snakemake's
    # default landing page (rule graph and an empty column) has almost none there.
    assert dark > 0.02, dark


def test_one_variant_alone_through_a_target(tmp_path):
    work = make_workdir(
        tmp_path,
        variants=["uniform-index"],
        boundaries=["not-a-knot"],
        solvers=["newton"],
        peers=[],
        n_points=[13],
    )
    snakemake("--cores", "1", "results/fits/hmmwv_front/n13/summary.csv", cwd=work)
    s = pd.read_csv(work / "results/fits/hmmwv_front/n13/summary.csv")
    assert s[["variant", "boundary", "solver"]].values.tolist() == [
        ["uniform-index", "not-a-knot", "newton"]
    ]
    assert bool(s.converged.iloc[0])


def test_small_run_writes_the_design_study(small_run):
    for g in SMALL["geometries"]:
        res = pd.read_csv(small_run / f"results/design/{g}.csv")
        assert list(res.columns) == [
            "geometry",
            "strategy",
            "boundary",
            "tol_rad",
            "n",
            "max_err_rad",
        ]
        assert len(res) == 2 * 2 * 2 and (res.max_err_rad <= res.tol_rad).all()
        tables = pd.read_csv(small_run / f"results/design/{g}_tables.csv")
        assert list(tables.columns) == [
            "geometry",
            "strategy",
            "boundary",
            "tol_rad",
            "n",
            "travel_mm",
        ]
        errors = pd.read_csv(small_run / f"results/design/{g}_errors.csv")
        assert list(errors.columns) == [
            "geometry",
            "strategy",
            "boundary",
            "tol_rad",
            "travel_mm",
            "err_rad",
        ]
        assert len(errors) == 4 * 200
    for f in ("design_points_vs_tolerance", "design_errors"):
        assert (small_run / f"results/figures/{f}.png").stat().st_size > 10_000
    report = (small_run / "results/report.md").read_text()
    assert "## Look-up table design for a tolerance" in report
    assert "times fewer points than the paper's method" in report


def test_every_job_of_the_small_run_has_its_cost(small_run):
    costs = pd.read_csv(small_run / "results" / "benchmarks" / "rules.csv")
    assert list(costs.columns) == ["rule", "wildcards", "wall_s", "cpu_s", "max_rss_mb"]
    ran = {p.name for p in (small_run / "results" / "benchmarks" / "rules").iterdir()}
    report_rules = {"report", "report_tables", "report_landing", "rule_costs"}
    assert set(costs.rule) == ran - report_rules
    # A fresh run has no stale benchmark file: the current jobs the workflow lists for the
    # table (costed_jobs) are every job that ran, one row each.
    files = {
        (p.parent.name, "" if p.stem == "job" else p.stem)
        for p in (small_run / "results" / "benchmarks" / "rules").glob("*/*.tsv")
        if p.parent.name not in report_rules
    }
    assert set(zip(costs.rule, costs.wildcards.fillna(""), strict=True)) == files
    assert len(costs) == len(files)
    assert {"reference", "fit_case", "geometry_figures", "robustness", "design"} <= set(costs.rule)
    fits = costs[costs.rule == "fit_case"]
    # One fit job per geometry (every n of the grid in one interpreter).
    assert set(fits.wildcards) == {f"geometry={g}" for g in ("hmmwv_front", "sedan")}
    assert (costs.wall_s > 0).all() and (costs.cpu_s >= 0).all()
    # Every job that runs Python has measurable CPU time (paper_figures only copies files).
    assert (costs[costs.rule != "paper_figures"].cpu_s > 0).all()
    assert (costs.max_rss_mb < 1000).all()  # the Slurm profile asks for 1000 MB per job
    landing = (small_run / "results" / "report" / "landing.rst").read_text()
    assert f"Cost of the run before the report: {len(costs)} jobs" in landing


def test_small_run_writes_the_maps_study(small_run):
    from quatspline.study.studies.maps import SUMMARY_COLUMNS

    s = pd.read_csv(small_run / "results/maps/summary.csv")
    assert list(s.columns) == SUMMARY_COLUMNS
    methods = set(zip(s.method, s.boundary, strict=True))
    assert ("quaternion-surface", "not-a-knot/not-a-knot") in methods
    assert {m for m, b in methods if b == "-"} == set(SMALL["maps"]["peers"])
    assert set(s.grid) == {"9x5"} and set(s.geometry) == {"hmmwv_front"}
    # the not-a-knot surface beats bilinear slerp on the same grid
    best = s.set_index(["method", "boundary"]).max_err_rad
    assert best["quaternion-surface", "not-a-knot/not-a-knot"] < best["bilinear-slerp", "-"]
    check = pd.read_csv(small_run / "results/maps/hmmwv_front/truth_check.csv")
    assert check.status.iloc[0] in ("passed", "skipped")
    errors = pd.read_csv(small_run / "results/maps/hmmwv_front/9x5/errors.csv")
    assert len(errors) == 41 * 25 and errors.iloc[:, 2:].to_numpy().max() == s.max_err_rad.max()
