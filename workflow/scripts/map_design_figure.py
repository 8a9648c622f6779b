"""Grid nodes needed per tolerance over the geometries (rule map_design_figure)."""

from quatspline.study.job_log import job_log
from quatspline.study.steps import map_design_figure

sm = snakemake  # noqa: F821
with job_log(sm.log[0]):
    map_design_figure(list(sm.input.designs), sm.output.png[: -len(".png")])
