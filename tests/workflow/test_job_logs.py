"""A failing pipeline job leaves its traceback in the log Snakemake names."""

import pytest
from conftest import make_workdir, snakemake

from quatspline.study.job_log import job_log

pytestmark = pytest.mark.pipeline


def test_job_log_keeps_the_traceback_and_the_failure(tmp_path):
    log = tmp_path / "job.log"
    with pytest.raises(ValueError, match="bad table"), job_log(log) as stream:
        print("fitting", file=stream)
        raise ValueError("bad table")
    text = log.read_text()
    assert text.startswith("fitting\n")
    assert "Traceback (most recent call last)" in text and "ValueError: bad table" in text


def test_a_failing_job_leaves_its_traceback_in_its_log(tmp_path):
    # The config check passes (paper_method is a valid method), the figure job
    # does not: its method is not in the grid's boundaries.
    work = make_workdir(
        tmp_path,
        geometries=["hmmwv_front"],
        n_points=[13],
        truth_samples=120,
        boundaries=["paper", "natural"],
        paper_method={"variant": "nonuniform", "boundary": "natural", "solver": "fixed-point"},
    )
    proc = snakemake("--cores", "2", "results/figures/hmmwv_front/fig2_spacing.png",
                     cwd=work, check=False)  # fmt: skip
    assert proc.returncode != 0
    text = (work / "logs" / "figures" / "hmmwv_front.log").read_text()
    assert "Traceback (most recent call last)" in text
    assert "ValueError: config key 'paper_method'" in text
    assert "lost sys.stderr" not in proc.stderr
