"""Check and solver figures of one user table (rule user_table_figures)."""

import sys

from quatspline.study.steps import user_table_figures

sm = snakemake  # noqa: F821
with open(sm.log[0], "w") as sys.stderr:
    user_table_figures(
        dict(sm.params.entry), list(sm.params.boundaries), sm.input.diagnostics, sm.params.out_dir
    )
