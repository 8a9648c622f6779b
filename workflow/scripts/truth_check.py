"""results/truth_check.csv from the per-geometry cross-checks (rule truth_check)."""

from quatspline.study.job_log import job_log
from quatspline.study.steps import collect_truth_check

sm = snakemake  # noqa: F821
with job_log(sm.log[0]):
    collect_truth_check(sm.input.checks, sm.output[0])
