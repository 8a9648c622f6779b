"""All user tables' error checks in results/tables.csv (rule user_tables_check)."""

import sys

from quatspline.study.user_tables import collect_checks

sm = snakemake  # noqa: F821
with open(sm.log[0], "w") as sys.stderr:
    collect_checks(list(sm.input), sm.output[0])
