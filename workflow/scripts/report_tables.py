"""The results' tables as HTML pages for the report (rule report_tables)."""

import sys

from quatspline.study.html import table_page

sm = snakemake  # noqa: F821
with open(sm.log[0], "w") as sys.stderr:
    for args in zip(sm.input.tables, sm.output, sm.params.titles, sm.params.intros, strict=True):
        table_page(*args)
