"""The maps study's summary over every geometry and grid, and its convergence figure
(rule maps_summary)."""

from quatspline.study.job_log import job_log
from quatspline.study.steps import maps_summary

sm = snakemake  # noqa: F821
with job_log(sm.log[0]):
    maps_summary(sm.input.summaries, sm.output.summary, sm.output.convergence[: -len(".png")])
