"""The hardpoints of one geometry file, labelled (rule corner_figure)."""

from quatspline.study.job_log import job_log
from quatspline.study.steps import corner_figure

sm = snakemake  # noqa: F821
with job_log(sm.log[0]):
    corner_figure(sm.input.geometry, sm.output[0], sm.params.label)
