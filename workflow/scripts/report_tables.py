"""The results' tables as HTML pages for the report (rule report_tables)."""

from quatspline.study.job_log import job_log
from quatspline.study.steps import report_tables

sm = snakemake  # noqa: F821
with job_log(sm.log[0]):
    report_tables(sm.input.tables, sm.output, sm.params.titles, sm.params.intros)
