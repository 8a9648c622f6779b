"""Points needed per tolerance, strategy and end conditions on one geometry (rule design)."""

import sys

from quatspline.study.steps import design

sm = snakemake  # noqa: F821
with open(sm.log[0], "w") as sys.stderr:
    design(
        sm.input.geometry,
        sm.wildcards.geometry,
        sm.params.travel_range,
        sm.params.design,
        {k: sm.output[k] for k in ("results", "tables", "errors")},
        log=sys.stderr,
    )
