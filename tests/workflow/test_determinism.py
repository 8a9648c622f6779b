import pytest
from conftest import SMALL, make_workdir, snakemake

from quatspline.study.regression import csv_without_timings

pytestmark = pytest.mark.pipeline



def test_two_runs_give_byte_identical_outputs(small_run, tmp_path):
    again = make_workdir(tmp_path, **SMALL)
    snakemake("--cores", "2", cwd=again)
    first = sorted(
        p.relative_to(small_run)
        for p in (small_run / "results").rglob("*")
        if p.is_file() and p.suffix in {".csv", ".png", ".pdf", ".md", ".json"}
        and "benchmarks" not in p.relative_to(small_run / "results").parts  # timings
    )
    second = sorted(
        p.relative_to(again)
        for p in (again / "results").rglob("*")
        if p.is_file() and p.suffix in {".csv", ".png", ".pdf", ".md", ".json"}
        and "benchmarks" not in p.relative_to(again / "results").parts  # timings
    )
    assert first == second and len(first) > 50
    differing = []
    for rel in first:
        a, b = small_run / rel, again / rel
        if a.read_bytes() == b.read_bytes():
            continue
        if a.suffix == ".csv" and csv_without_timings(a) == csv_without_timings(b):
            continue  # only the fit timings differ
        differing.append(str(rel))
    assert not differing, differing
