"""The generated part of the report's landing page (rule report_landing)."""

from quatspline.study.job_log import job_log
from quatspline.study.steps import report_landing

sm = snakemake  # noqa: F821
with job_log(sm.log[0]):
    report_landing(
        sm.input.claims,
        sm.input.figures,
        sm.input.captions,
        sm.params.config,
        sm.params.overrides,
        sm.output[0],
        costs_csv=sm.input.costs,
    )
