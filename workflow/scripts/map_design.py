"""Map design per tolerance of one geometry (rule map_design)."""

from quatspline.study.job_log import job_log
from quatspline.study.steps import map_design

sm = snakemake  # noqa: F821
with job_log(sm.log[0]):
    map_design(sm.input.geometry, sm.wildcards.geometry, sm.params.maps, sm.output[0])
