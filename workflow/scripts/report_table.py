"""A table of the results as an HTML page for the report (rule report_table)."""

import sys

from quatspline.study.html import table_page

sm = snakemake  # noqa: F821
with open(sm.log[0], "w") as sys.stderr:
    table_page(sm.input.table, sm.output[0], sm.params.title, sm.params.intro)
