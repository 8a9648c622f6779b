"""`snakemake --cores 2 benchmarks` (a README command) runs for real: timings, table, figure."""

import importlib.util

import pandas as pd
import pytest
from conftest import make_workdir, snakemake

pytestmark = pytest.mark.pipeline


def test_benchmarks_rule_runs_and_reads_every_benchmark(tmp_path):
    work = make_workdir(tmp_path, benchmarks={"max_time": 0.001, "min_rounds": 1})
    snakemake("--cores", "2", "benchmarks", cwd=work)
    table = pd.read_csv(work / "results" / "benchmarks.csv")
    assert {"evaluate", "fit", "design", "refusal"} <= set(table.group)
    assert (table.median_s > 0).all() and (table.rounds >= 1).all()
    design = table[table.group == "design"]
    assert len(design) == 6 and (design.n >= 4).all() and design.ratio_vs_scipy.isna().all()
    fit = table[(table.group == "fit") & (table.method == "RotationSpline")]
    assert (fit.ratio_vs_scipy == 1.0).all()
    if importlib.util.find_spec("numba") is not None:
        # the default (compiled) path is timed too, whatever the pipeline's compiled_solves
        fits = set(table[table.group == "fit"].method)
        assert {"QuaternionBSpline newton paper", "QuaternionBSpline newton paper [numpy]"} <= fits
    for ext in ("png", "pdf", "csv"):
        assert (work / "results" / "figures" / f"benchmarks.{ext}").stat().st_size > 0
