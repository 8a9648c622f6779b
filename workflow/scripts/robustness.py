"""Solver robustness map (rule robustness)."""

import sys
from pathlib import Path

from quatspline.study.steps import robustness_study

sm = snakemake  # noqa: F821
with open(sm.log[0], "w") as sys.stderr:
    p = sm.params
    robustness_study(
        p.steps_deg,
        p.spacing_ratios,
        p.n,
        p.seeds,
        sm.output.table,
        Path(sm.output.figure).with_suffix(""),
    )
