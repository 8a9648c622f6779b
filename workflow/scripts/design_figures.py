"""Figures design_points_vs_tolerance and design_errors (rule design_figures)."""

from quatspline.study.job_log import job_log
from quatspline.study.steps import design_figures

sm = snakemake  # noqa: F821
with job_log(sm.log[0]):
    design_figures(
        sm.input.results,
        sm.input.errors,
        sm.input.tables,
        dict(sm.params.labels),
        sm.output.points,
        sm.output.errors,
        sm.params.figure_tol,
    )
