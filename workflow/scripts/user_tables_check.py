"""All user tables' error checks in results/tables.csv (rule user_tables_check)."""

import sys

from quatspline.study.steps import user_tables_check

sm = snakemake  # noqa: F821
with open(sm.log[0], "w") as sys.stderr:
    user_tables_check(list(sm.input.data), sm.output[0])
