"""The hardpoints of one geometry file, labelled (rule corner_figure)."""

import sys
from pathlib import Path

from quatspline.study.corner import corner_figure

sm = snakemake  # noqa: F821
with open(sm.log[0], "w") as sys.stderr:
    corner_figure(sm.input.geometry, Path(sm.output[0]).with_suffix(""), sm.params.label)
