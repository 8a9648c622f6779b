"""The hardpoints of one geometry file, labelled (rule corner_figure)."""

import sys

from quatspline.study.steps import corner_figure

sm = snakemake  # noqa: F821
with open(sm.log[0], "w") as sys.stderr:
    corner_figure(sm.input.geometry, sm.output[0], sm.params.label)
