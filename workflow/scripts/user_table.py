"""Case tables and error check of one user table (rule user_table)."""

from quatspline.study.job_log import job_log
from quatspline.study.steps import user_table

sm = snakemake  # noqa: F821
with job_log(sm.log[0]):
    user_table(
        dict(sm.params.entry),
        dict(sm.params.grid),
        sm.params.tol,
        dict(sm.params.max_iter),
        dict(sm.params.interior),
        {k: sm.output[k] for k in ("summary", "errors", "controls", "diagnostics", "check")},
    )
