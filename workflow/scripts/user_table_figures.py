"""Check and solver figures of one user table (rule user_table_figures)."""

from quatspline.study.job_log import job_log
from quatspline.study.steps import user_table_figures

sm = snakemake  # noqa: F821
with job_log(sm.log[0]):
    user_table_figures(
        dict(sm.params.entry), list(sm.params.boundaries), sm.input.diagnostics, sm.params.out_dir
    )
