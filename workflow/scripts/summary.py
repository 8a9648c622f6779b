"""results/summary.csv from the per-case summaries (rule summary)."""

import sys

from quatspline.study.steps import collect_summary

sm = snakemake  # noqa: F821
with open(sm.log[0], "w") as sys.stderr:
    collect_summary(list(sm.input.data), sm.output[0])
