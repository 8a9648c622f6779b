"""Heat maps of every method's error, the bump steer and the recording of one geometry
(rule map_figures)."""

from quatspline.study.job_log import job_log
from quatspline.study.steps import map_figures

sm = snakemake  # noqa: F821
with job_log(sm.log[0]):
    map_figures(
        sm.input.geometry,
        sm.input.errors,
        sm.input.nodes,
        sm.input.toe,
        sm.params.label,
        sm.params.grid,
        sm.output.error[: -len(".png")],
        sm.output.bump[: -len(".png")],
        recording=sm.output.recording,
        maps=sm.params.maps,
    )
