"""Error figures of one user table with a truth (rule user_table_error_figures)."""

import sys

from quatspline.study.steps import user_table_error_figures

sm = snakemake  # noqa: F821
with open(sm.log[0], "w") as sys.stderr:
    user_table_error_figures(
        dict(sm.params.entry),
        sm.input.errors,
        sm.params.out_dir,
        dict(sm.params.paper_method),
        list(sm.params.peers),
    )
