"""The design study's tables, figures, report section and the `quatspline design` command."""

from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from quatspline.cli import main
from quatspline.study.figures.design import figure_errors, figure_points_vs_tolerance
from quatspline.study.report.markdown import design_section
from quatspline.study.studies.design import (
    ERROR_COLUMNS,
    RESULT_COLUMNS,
    TABLE_COLUMNS,
    design_study,
    factor_table,
)
from quatspline.suspension import datapoints_table

REPO = Path(__file__).resolve().parents[2]
GEOMETRY = REPO / "configs" / "suspension" / "sedan.yaml"


@pytest.fixture(scope="module")
def study():
    return design_study(
        GEOMETRY,
        "sedan",
        (-80.0, 80.0),
        [1e-5, 1e-6],
        ["constant-angle", "equidistributed"],
        ["paper", "clamped"],
        1e-6,
        2000,
        300,
        skip=[["equidistributed", "paper"]],
    )


def test_tables_have_exactly_the_contract_columns(study):
    results, tables, errors = study
    assert list(results.columns) == RESULT_COLUMNS
    assert (
        list(tables.columns)
        == TABLE_COLUMNS
        == ["geometry", "strategy", "boundary", "tol_rad", "n", "travel_mm"]
    )
    assert (
        list(errors.columns)
        == ERROR_COLUMNS
        == ["geometry", "strategy", "boundary", "tol_rad", "travel_mm", "err_rad"]
    )
    assert len(results) == 3 * 2  # three designs (one skipped), two tolerances
    assert not ((results.strategy == "equidistributed") & (results.boundary == "paper")).any()
    assert (results.max_err_rad <= results.tol_rad).all()
    for (s, b), t in tables.groupby(["strategy", "boundary"]):
        row = results[(results.strategy == s) & (results.boundary == b) & (results.tol_rad == 1e-6)]
        assert len(t) == t.n.iloc[0] == row.n.iloc[0]
        e = errors[(errors.strategy == s) & (errors.boundary == b)]
        assert len(e) == 300 and e.err_rad.max() <= row.max_err_rad.iloc[0] * (1 + 1e-9)


def test_factor_and_report_section(study):
    results = study[0]
    f = factor_table(results)
    row = f[f.tol_rad == 1e-6].iloc[0]
    paper = results[
        (results.strategy == "constant-angle")
        & (results.boundary == "paper")
        & (results.tol_rad == 1e-6)
    ].n.iloc[0]
    assert row.paper_n == paper and row.factor == pytest.approx(paper / row.best_n)
    assert row.factor > 5
    intro, table = design_section(results, 1e-6)
    assert f"sedan {paper} -> {row.best_n}" in intro and "times fewer points" in intro
    assert len(table) == 2


def test_figures_are_written(study, tmp_path):
    results, tables, errors = study
    out = figure_points_vs_tolerance(results, tmp_path / "points")
    out += figure_errors(errors, tables, results, tmp_path / "errors", 1e-6)
    for p in out:
        assert p.stat().st_size > (300 if p.suffix == ".csv" else 5000)
    data = pd.read_csv(tmp_path / "errors.csv")
    assert {"constant-angle"} <= set(data.strategy)
    assert (data.interval_max_err_rad <= 1e-6).all()


def test_design_command_writes_the_datapoints_table(tmp_path, capsys):
    out = tmp_path / "table.csv"
    rc = main(["design", str(GEOMETRY), "--tol", "1e-6", "--range", "-60", "70", "-o", str(out)])
    assert rc == 0
    text = capsys.readouterr().out
    df = pd.read_csv(out)
    assert f"n = {len(df)}" in text and "strategy = " in text and "boundary = " in text
    assert "max_error_rad = " in text
    assert df.travel_mm.iloc[0] == -60.0 and df.travel_mm.iloc[-1] == 70.0
    from quatspline.suspension import DoubleWishbone, load_geometry

    ref = datapoints_table(DoubleWishbone(load_geometry(GEOMETRY)), df.travel_mm.to_numpy())
    assert list(df.columns) == list(ref.columns)
    np.testing.assert_allclose(
        df[["qx", "qy", "qz", "qw", "wc_x", "wc_z"]],
        ref[["qx", "qy", "qz", "qw", "wc_x", "wc_z"]],
        rtol=0,
        atol=1e-15,
    )


@pytest.mark.parametrize(
    "args, match",
    [
        (["--tol", "nan"], "tol must be a positive"),
        (["--tol", "1e-7", "--range", "-900", "80"], "cannot be evaluated on the travel range"),
        (["--tol", "1e-13", "--max-n", "30"], "best achieved"),
    ],
)
def test_design_command_errors(tmp_path, capsys, args, match):
    rc = main(["design", str(GEOMETRY), *args, "-o", str(tmp_path / "t.csv")])
    assert rc == 2
    err = capsys.readouterr().err
    assert err.startswith("quatspline design: error:") and match in err
    assert not (tmp_path / "t.csv").exists()
