"""docs/readme/ copies and README.md's claims table from results/ (rule readme)."""

import sys

from quatspline.study.steps import readme

sm = snakemake  # noqa: F821
with open(sm.log[0], "w") as sys.stderr:
    readme(
        sm.input.claims,
        sm.input.figure,
        sm.input.corner,
        sm.output.claims,
        sm.output.figure,
        sm.output.corner,
    )
