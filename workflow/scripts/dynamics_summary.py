"""The dynamics study's summary over every case, the report's table and the figures
(rule dynamics_summary)."""

from quatspline.study.job_log import job_log
from quatspline.study.steps import dynamics_summary

sm = snakemake  # noqa: F821
with job_log(sm.log[0]):
    dynamics_summary(
        sm.input.summaries,
        sm.input.series,
        sm.params.cases,
        sm.output.summary,
        sm.output.speedup,
        sm.params.figure_dir,
    )
