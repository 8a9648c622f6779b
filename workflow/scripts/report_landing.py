"""The generated part of the report's landing page (rule report_landing)."""

import sys

from quatspline.study.steps import report_landing

sm = snakemake  # noqa: F821
with open(sm.log[0], "w") as sys.stderr:
    report_landing(
        sm.input.claims,
        sm.input.figures,
        sm.input.captions,
        sm.params.config,
        sm.params.overrides,
        sm.output[0],
    )
