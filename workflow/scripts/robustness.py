"""Solver robustness map (rule robustness)."""

from pathlib import Path

from quatspline.study.job_log import job_log
from quatspline.study.steps import robustness_study

sm = snakemake  # noqa: F821
with job_log(sm.log[0]):
    p = sm.params
    robustness_study(
        p.steps_deg,
        p.spacing_ratios,
        p.n,
        p.seeds,
        sm.output.table,
        Path(sm.output.figure).with_suffix(""),
    )
