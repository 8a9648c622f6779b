"""The results' tables as HTML pages for the report (rule report_tables)."""

import sys

from quatspline.study.steps import report_tables

sm = snakemake  # noqa: F821
with open(sm.log[0], "w") as sys.stderr:
    report_tables(sm.input.tables, sm.output, sm.params.titles, sm.params.intros)
