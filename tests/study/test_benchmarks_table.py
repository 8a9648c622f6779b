import json

import numpy as np
import pandas as pd
import pytest

from quatspline.study.studies.benchmarks import COLUMNS, benchmarks_table, figure_benchmarks


def _bench(kind, method, n, median, minimum, rounds, extra=True):
    out = {
        "group": f"{kind} n={n}",
        "name": f"test_{kind}[{method}-{n}]",
        "stats": {"median": median, "min": minimum, "rounds": rounds, "mean": median},
    }
    if extra:
        out["extra_info"] = {"kind": kind, "method": method, "n": n}
    return out


@pytest.fixture
def json_path(tmp_path):
    doc = {
        "machine_info": {},
        "benchmarks": [
            _bench("fit", "QuaternionBSpline newton", 10000, 0.02, 0.019, 40),
            _bench("fit", "RotationSpline", 10000, 0.03, 0.029, 30),
            _bench("evaluate", "Slerp", 1000, 0.0006, 0.0005, 900),
            _bench("evaluate", "QuaternionBSpline", 1000, 0.0002, 0.00018, 3000),
            _bench("evaluate", "RotationSpline", 1000, 0.0005, 0.00049, 1700),
            _bench("evaluate", "QuaternionBSpline", 10**6, 0.15, 0.14, 7),
            _bench("evaluate", "RotationSpline", 10**6, 0.6, 0.59, 5),
            # No reference in this group: ratio NaN. No extra_info: parsed from the group.
            _bench("angular_velocity", "test_x", 1000, 0.001, 0.001, 10, extra=False),
        ],
    }
    path = tmp_path / "bench.json"
    path.write_text(json.dumps(doc))
    return path


def test_rows_columns_order_and_ratios(json_path):
    df = benchmarks_table(json_path)
    assert list(df.columns) == COLUMNS
    assert list(zip(df.group, df.n, df.method, strict=True)) == [
        ("evaluate", 1000, "QuaternionBSpline"),
        ("evaluate", 1000, "RotationSpline"),
        ("evaluate", 1000, "Slerp"),
        ("evaluate", 10**6, "QuaternionBSpline"),
        ("evaluate", 10**6, "RotationSpline"),
        ("angular_velocity", 1000, "test_angular_velocity[test_x-1000]"),
        ("fit", 10000, "QuaternionBSpline newton"),
        ("fit", 10000, "RotationSpline"),
    ]
    ratio = dict(zip(zip(df.group, df.n, df.method, strict=True), df.ratio_vs_scipy, strict=True))
    # scipy's median over the method's, in the same group and n (> 1: faster than scipy).
    assert ratio["evaluate", 1000, "QuaternionBSpline"] == pytest.approx(2.5)
    assert ratio["evaluate", 1000, "Slerp"] == pytest.approx(0.5 / 0.6)
    assert ratio["evaluate", 10**6, "QuaternionBSpline"] == pytest.approx(4.0)
    assert ratio["fit", 10000, "QuaternionBSpline newton"] == pytest.approx(1.5)
    assert ratio["fit", 10000, "RotationSpline"] == 1.0
    assert np.isnan(ratio["angular_velocity", 1000, "test_angular_velocity[test_x-1000]"])
    row = df[(df.group == "fit") & (df.method == "RotationSpline")].iloc[0]
    assert (row.median_s, row.min_s, row.rounds) == (0.03, 0.029, 30)
    assert df.rounds.dtype.kind == "i" and df.n.dtype.kind == "i"


def test_unlabelled_benchmark_is_an_error(tmp_path):
    bad = _bench("fit", "x", 10, 1.0, 1.0, 1, extra=False)
    bad["group"] = None
    path = tmp_path / "bad.json"
    path.write_text(json.dumps({"benchmarks": [bad]}))
    with pytest.raises(ValueError, match="neither extra_info"):
        benchmarks_table(path)


def test_figure_writes_png_pdf_and_the_table(json_path, tmp_path):
    df = benchmarks_table(json_path)
    files = figure_benchmarks(df, tmp_path / "fig" / "benchmarks")
    assert sorted(p.suffix for p in files) == [".csv", ".pdf", ".png"]
    back = pd.read_csv(tmp_path / "fig" / "benchmarks.csv")
    assert list(back.columns) == COLUMNS and len(back) == len(df)
