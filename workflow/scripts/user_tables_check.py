"""All user tables' error checks in results/tables.csv (rule user_tables_check)."""

from quatspline.study.job_log import job_log
from quatspline.study.steps import user_tables_check

sm = snakemake  # noqa: F821
with job_log(sm.log[0]):
    user_tables_check(list(sm.input.data), sm.output[0])
