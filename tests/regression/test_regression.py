"""The pipeline's outputs in results/ against the committed baselines.

Run after `snakemake --cores 2`. Without results/ these tests skip, unless
QUATSPLINE_REQUIRE_RESULTS=1 (set by .ci/run), where they fail. Regenerate
the baselines after an intended change with
`python -m quatspline.study.regression results tests/regression/baseline`.
"""

import os
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from quatspline.study.recordings.fit_case import read_orientations
from quatspline.study.regression import (
    DATA_ONLY_FIGURES,
    DESIGN_FIGURE,
    FIGURE_DATA,
    SAMPLED_FIGURE_DIR,
    TABLES,
    compare_designs,
    compare_png,
    compare_sampled,
    compare_tables,
    config_mismatch,
    sample_rows,
    sampled_spec,
)

pytestmark = pytest.mark.regression
REPO = Path(__file__).resolve().parents[2]
# QUATSPLINE_RESULTS: another run's directory (e.g. .ci/run's second run on other
# BLAS kernels, results/prescott); tests whose outputs it lacks are deselected there.
RESULTS = Path(os.environ.get("QUATSPLINE_RESULTS") or REPO / "results")
BASELINE = Path(__file__).parent / "baseline"
# RMS difference (0-255 grey levels) allowed between rendered and baseline PNGs:
# rendering is deterministic on the pinned matplotlib (bundled FreeType), so any
# real change to a curve, label or axis exceeds it while 1.0 absorbs antialiasing
# noise of a different CPU.
IMAGE_RMS_TOL = 1.0


def _skip_or_fail(why):
    if os.environ.get("QUATSPLINE_REQUIRE_RESULTS") == "1":
        pytest.fail(why)
    pytest.skip(why)


@pytest.fixture(scope="module")
def results():
    if not (RESULTS / "config.yaml").is_file():
        _skip_or_fail(f"{RESULTS} is missing: run `snakemake --cores 2` first")
    # Results of an edited configs/config.yaml are not a regression: say so, once.
    why = config_mismatch(RESULTS, BASELINE)
    if why:
        _skip_or_fail(why)
    return RESULTS


def _figure_files(ext):
    return sorted(p.name for p in (BASELINE / "figures").glob(f"*.{ext}"))


@pytest.mark.parametrize("table", [t for t in TABLES if (BASELINE / t).exists()])
def test_table_matches_baseline(results, table):
    spec = TABLES[table]
    diffs = compare_tables(
        pd.read_csv(results / table),
        pd.read_csv(BASELINE / table),
        spec["keys"],
        spec["exact"],
        spec["skip"],
        spec.get("floor"),
        name=table,
        status=spec.get("status"),
        rtols=spec.get("rtols"),
    )
    assert not diffs, "\n".join(diffs)


@pytest.mark.parametrize("name", _figure_files("csv"))
def test_figure_data_matches_baseline(results, name):
    actual = pd.read_csv(results / "figures" / name)
    base = pd.read_csv(BASELINE / "figures" / name)
    if name == DESIGN_FIGURE:
        diffs = compare_designs(actual, base, name=f"figures/{name}")
    else:
        kw = {"rtol": 1e-6, "atol": 1e-14} | FIGURE_DATA.get(name, {})
        diffs = compare_tables(actual, base, name=f"figures/{name}", **kw)
    assert not diffs, "\n".join(diffs)


def _sampled_files():
    folder = BASELINE / SAMPLED_FIGURE_DIR
    return sorted(p.name for p in folder.glob("*.csv")) if folder.is_dir() else []


@pytest.mark.parametrize("name", _sampled_files())
def test_sampled_map_figure_data_matches_baseline(results, name):
    actual = pd.read_csv(results / SAMPLED_FIGURE_DIR / name)
    base = pd.read_csv(BASELINE / SAMPLED_FIGURE_DIR / name)
    diffs = compare_sampled(actual, base, sampled_spec(name), f"{SAMPLED_FIGURE_DIR}/{name}")
    assert not diffs, "\n".join(diffs)


def test_sampled_baselines_catch_a_changed_error_and_a_lost_row():
    name = _sampled_files()[0]
    base = pd.read_csv(BASELINE / SAMPLED_FIGURE_DIR / name)
    spec = sampled_spec(name)
    full = base.copy()  # the results hold more rows than the baseline: those are not compared
    extra = full.iloc[[0]].copy()
    extra[spec["keys"][0]] += 0.5
    assert not compare_sampled(pd.concat([full, extra]), base, spec, name)
    bad = full.copy()
    column = [c for c in base.columns if c not in spec["keys"]][-1]
    k = int(np.flatnonzero(base[column].abs().to_numpy() > 1e-9)[0])
    bad.loc[k, column] *= 1.0 + 1e-4
    assert any(column in d for d in compare_sampled(bad, base, spec, name))
    assert compare_sampled(full.drop(index=k), base, spec, name)


def test_sample_rows_keeps_every_fourth_value_of_each_grid_column():
    table = pd.DataFrame(
        [(t, r, t * r) for t in range(9) for r in range(5)], columns=["t", "r", "e"]
    )
    kept = sample_rows(table, ["t", "r"], every=4)
    assert sorted(set(kept.t)) == [0, 4, 8] and sorted(set(kept.r)) == [0, 4]
    assert len(kept) == 6


@pytest.mark.parametrize("name", [n for n in _figure_files("png") if n not in DATA_ONLY_FIGURES])
def test_figure_matches_baseline_image(results, name, tmp_path):
    # The diff image of a failure goes to tmp_path (pytest keeps the last runs), not results/.
    err = compare_png(
        results / "figures" / name, BASELINE / "figures" / name, IMAGE_RMS_TOL, tmp_path
    )
    assert err is None, err


def test_every_recording_holds_the_truth(results):
    rrds = sorted((results / "rerun").glob("*.rrd"))
    assert rrds
    for rrd in rrds:
        geometry = rrd.stem.rsplit("_n", 1)[0]
        truth = pd.read_csv(results / "truth" / f"{geometry}.csv")
        from rerun.chunk import RrdReader

        assert RrdReader(rrd).blueprints(), f"{rrd.name}: no default blueprint"
        t, q = read_orientations(rrd)
        np.testing.assert_array_equal(t, np.round(truth.travel_mm * 1000).astype(int))
        # Stored as float32: unit-quaternion components agree to float32 rounding.
        np.testing.assert_allclose(
            q, truth[["qx", "qy", "qz", "qw"]], atol=1.2e-7, err_msg=rrd.name
        )


def test_comparison_reports_a_perturbed_summary():
    base = pd.read_csv(BASELINE / "summary.csv")
    spec = TABLES["summary.csv"]
    assert not compare_tables(
        base.copy(), base, spec["keys"], spec["exact"], spec["skip"], spec.get("floor")
    )
    bad = base.copy()
    i = int(np.flatnonzero((bad.variant == "nonuniform") & (bad.boundary == "natural"))[0])
    bad.loc[i, "interior_max_err"] *= 1.001
    bad.loc[i + 1, "iterations"] += 1
    diffs = compare_tables(
        bad, base, spec["keys"], spec["exact"], spec["skip"], spec.get("floor"), name="summary.csv"
    )
    assert len(diffs) == 2
    assert "variant=nonuniform, boundary=natural" in diffs[0]
    assert "'interior_max_err'" in diffs[0] and "'iterations'" in diffs[1]
    dropped = compare_tables(base.iloc[1:], base, spec["keys"], name="summary.csv")
    assert any("row missing" in d for d in dropped)


def test_comparison_reports_a_perturbed_image(tmp_path):
    import matplotlib.image as mpimg

    name = _figure_files("png")[0]
    img = mpimg.imread(BASELINE / "figures" / name)
    img[40:60, :, :3] = 0.0  # a black band across the figure
    (tmp_path / "results").mkdir()
    changed = tmp_path / "results" / name
    mpimg.imsave(changed, img)
    err = compare_png(changed, BASELINE / "figures" / name, IMAGE_RMS_TOL, tmp_path / "diffs")
    assert err is not None and "RMS" in err
    assert any(p.name.endswith("-failed-diff.png") for p in (tmp_path / "diffs").iterdir())
    assert [p.name for p in (tmp_path / "results").iterdir()] == [name]  # nothing beside it


def test_results_of_another_config_are_named_not_compared(tmp_path):
    import shutil

    import yaml

    assert config_mismatch(BASELINE, BASELINE) is None
    record = yaml.safe_load((BASELINE / "config.yaml").read_text())
    record["config"]["n_points"] = [33]
    record["config"]["geometries"] = ["hmmwv_front"]
    (tmp_path / "config.yaml").write_text(yaml.safe_dump(record))
    why = config_mismatch(tmp_path, BASELINE)
    assert why.startswith("results/ come from another config")
    assert "n_points = [33]" in why and "geometries = ['hmmwv_front']" in why
    shutil.copyfile(BASELINE / "summary.csv", tmp_path / "summary.csv")
    (tmp_path / "config.yaml").unlink()
    assert "config.yaml is missing" in config_mismatch(tmp_path, BASELINE)


def test_timing_outputs_and_diff_images_never_become_baselines(tmp_path):
    from quatspline.study.regression import baseline_files

    (tmp_path / "figures").mkdir()
    for name in (
        "benchmarks.csv",
        "benchmarks.png",
        "fig3_error.csv",
        "fig3_error.png",
        "knots-failed-diff.png",
    ):
        (tmp_path / "figures" / name).write_text("x")
    assert [p.name for p in baseline_files(tmp_path)] == ["fig3_error.csv", "fig3_error.png"]
    (tmp_path / "config.yaml").write_text("config: {}\n")
    assert [p.name for p in baseline_files(tmp_path)][0] == "config.yaml"


def test_readme_copies_match_the_results(results, tmp_path):
    """docs/readme/ and README.md's claims table are the current results (rule readme)."""
    import yaml

    from quatspline.study.report.markdown import claims_markdown

    docs = REPO / "docs" / "readme"
    table = claims_markdown(pd.read_csv(results / "claims.csv"))
    regenerate = ("regenerate with `snakemake --cores 1 readme` and commit docs/readme, "
                  "docs/figures, README.md")
    assert (docs / "claims.md").read_text() == table + "\n", regenerate
    assert table in (REPO / "README.md").read_text(), regenerate
    paper = yaml.safe_load((results / "config.yaml").read_text())["config"]["paper_geometry"]
    copies = [
        (docs / "fig3_error.png", results / "figures" / "fig3_error.png"),
        (docs / "corner.png", results / "figures" / paper / "corner.png"),
    ]
    # the figures the docs' pages show (rule readme's DOCS_FIGURES)
    shown = sorted((REPO / "docs" / "figures").glob("*.png"))
    assert len(shown) >= 4
    copies += [(copy, results / "figures" / copy.name) for copy in shown]
    for copy, made in copies:
        err = compare_png(made, copy, IMAGE_RMS_TOL, tmp_path)
        assert err is None, f"{copy.relative_to(REPO)}: {err}; {regenerate}"


def test_a_refused_case_is_compared_by_its_status_only():
    base = pd.read_csv(BASELINE / "robustness.csv")
    spec = TABLES["robustness.csv"]
    kw = {k: spec.get(k) for k in ("exact", "skip", "floor", "status", "rtols")}
    refused = int(np.flatnonzero(base.status != "converged")[0])
    fitted = int(np.flatnonzero((base.status == "converged") & (base.solver == "newton"))[0])
    bad = base.copy()
    bad.loc[refused, ["residual_rad", "iterations"]] = [1.0, 7]  # chaotic: not a difference
    assert not compare_tables(bad, base, spec["keys"], **kw)
    bad.loc[fitted, "residual_rad"] = 1e-10  # above the round-off floor: a difference
    bad.loc[refused, "status"] = "converged"
    diffs = compare_tables(bad, base, spec["keys"], name="robustness.csv", **kw)
    assert len(diffs) == 2
    assert "'status'" in " ".join(diffs) and "'residual_rad'" in " ".join(diffs)


def test_a_design_may_step_only_at_its_threshold():
    base = pd.DataFrame(
        {"geometry": ["g", "g"], "strategy": ["s", "s"], "boundary": ["paper", "paper"],
         "tol_rad": [1e-8, 1e-7], "n": [46, 20], "max_err_rad": [9.87e-9, 5e-8]}
    )  # fmt: skip
    assert not compare_designs(base.copy(), base)
    stepped = base.assign(n=[47, 20], max_err_rad=[8e-9, 5e-8])  # 46 just passed: allowed
    assert not compare_designs(stepped, base)
    far = base.assign(n=[46, 21], max_err_rad=[9.87e-9, 4e-8])  # 20 passed far below tol
    assert compare_designs(far, base) == ["designs: [geometry=g, strategy=s, boundary=paper, "
                                          "tol_rad=1e-07] n 21 != baseline 20"]  # fmt: skip
    moved = base.assign(max_err_rad=[9.87e-9, 5.5e-8])
    assert len(compare_designs(moved, base)) == 1


def test_comparison_reports_a_perturbed_map_summary():
    base = pd.read_csv(BASELINE / "maps/summary.csv")
    spec = TABLES["maps/summary.csv"]
    args = (spec["keys"], spec["exact"], spec["skip"], spec.get("floor"))
    slower = base.assign(us_per_query=base.us_per_query * 3)  # a timing: never compared
    assert not compare_tables(slower, base, *args)
    bad = base.copy()
    i = int(np.flatnonzero(bad.method == "bilinear-slerp")[0])
    bad.loc[i, "toe_max_err_deg"] *= 1.0001
    diffs = compare_tables(bad, base, *args, name="maps/summary.csv")
    assert len(diffs) == 1 and "method=bilinear-slerp" in diffs[0] and "toe_max_err_deg" in diffs[0]


def test_comparison_reports_a_perturbed_dynamics_summary():
    base = pd.read_csv(BASELINE / "dynamics/summary.csv")
    spec = TABLES["dynamics/summary.csv"]
    args = (spec["keys"], spec["exact"], spec["skip"], spec.get("floor"))
    kw = {"rtols": spec.get("rtols")}
    # The timing and the note (its 1-2 digit values) are never compared.
    slower = base.assign(seconds_per_simulated_second=base.seconds_per_simulated_second * 3,
                         note="other text")  # fmt: skip
    assert not compare_tables(slower, base, *args, **kw)
    bad = base.copy()
    i = int(np.flatnonzero(bad.kinematics.str.startswith("table:"))[0])
    bad.loc[i, "max_travel_err_mm"] *= 1.001  # a table's trajectory error moved by 0.1 %
    bad.loc[0, "max_angle_err_rad"] = 1e-14  # exact's own error is 0
    diffs = compare_tables(bad, base, *args, name="dynamics/summary.csv", **kw)
    assert len(diffs) == 2 and "max_travel_err_mm" in " ".join(diffs)
    assert f"kinematics={bad.kinematics[i]}" in " ".join(diffs)
