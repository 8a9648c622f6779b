"""Case tables and error check of one user table (rule user_table)."""

import sys

from quatspline.study.steps import user_table

sm = snakemake  # noqa: F821
with open(sm.log[0], "w") as sys.stderr:
    user_table(
        dict(sm.params.entry),
        dict(sm.params.grid),
        sm.params.tol,
        dict(sm.params.max_iter),
        dict(sm.params.interior),
        {k: sm.output[k] for k in ("summary", "errors", "controls", "diagnostics", "check")},
    )
