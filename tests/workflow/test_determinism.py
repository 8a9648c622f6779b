import io

import pandas as pd
import pytest
from conftest import SMALL, make_workdir, snakemake

pytestmark = pytest.mark.pipeline

# Wall-clock measurements: the only values allowed to differ between runs.
TIMING_COLUMNS = {"fit_seconds"}


def _csv_without_timings(path):
    df = pd.read_csv(path)
    df = df.drop(columns=[c for c in df.columns if c in TIMING_COLUMNS])
    buf = io.StringIO()
    df.to_csv(buf, index=False)
    return buf.getvalue()


def test_two_runs_give_byte_identical_outputs(small_run, tmp_path):
    again = make_workdir(tmp_path, **SMALL)
    snakemake("--cores", "2", cwd=again)
    first = sorted(
        p.relative_to(small_run)
        for p in (small_run / "results").rglob("*")
        if p.is_file() and p.suffix in {".csv", ".png", ".pdf", ".md", ".json"}
    )
    second = sorted(
        p.relative_to(again)
        for p in (again / "results").rglob("*")
        if p.is_file() and p.suffix in {".csv", ".png", ".pdf", ".md", ".json"}
    )
    assert first == second and len(first) > 50
    differing = []
    for rel in first:
        a, b = small_run / rel, again / rel
        if a.read_bytes() == b.read_bytes():
            continue
        if a.suffix == ".csv" and _csv_without_timings(a) == _csv_without_timings(b):
            continue  # only the fit timings differ
        differing.append(str(rel))
    assert not differing, differing
