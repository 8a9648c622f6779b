"""Error figures of one user table with a truth (rule user_table_error_figures)."""

from quatspline.study.job_log import job_log
from quatspline.study.steps import user_table_error_figures

sm = snakemake  # noqa: F821
with job_log(sm.log[0]):
    user_table_error_figures(
        dict(sm.params.entry),
        sm.input.errors,
        sm.params.out_dir,
        dict(sm.params.paper_method),
        list(sm.params.peers),
    )
