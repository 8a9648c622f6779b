"""Figures design_points_vs_tolerance and design_errors (rule design_figures)."""

import sys

from quatspline.study.steps import design_figures

sm = snakemake  # noqa: F821
with open(sm.log[0], "w") as sys.stderr:
    design_figures(
        sm.input.results,
        sm.input.errors,
        sm.input.tables,
        dict(sm.params.labels),
        sm.output.points,
        sm.output.errors,
        sm.params.figure_tol,
    )
