"""results/truth_check.csv from the per-geometry cross-checks (rule truth_check)."""

import sys

from quatspline.study.steps import collect_truth_check

sm = snakemake  # noqa: F821
with open(sm.log[0], "w") as sys.stderr:
    collect_truth_check(sm.input.checks, sm.output[0])
