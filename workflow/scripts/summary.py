"""results/summary.csv from the per-case summaries (rule summary)."""

from quatspline.study.job_log import job_log
from quatspline.study.steps import collect_summary

sm = snakemake  # noqa: F821
with job_log(sm.log[0]):
    collect_summary(list(sm.input.data), sm.output[0])
