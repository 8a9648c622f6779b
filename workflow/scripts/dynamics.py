"""One (geometry, road) of the dynamics study: exact, tables and Exudyn side by side
(rule dynamics)."""

from quatspline.study.job_log import job_log
from quatspline.study.steps import dynamics

sm = snakemake  # noqa: F821
with job_log(sm.log[0]):
    dynamics(
        sm.input.parameters,
        sm.wildcards.geometry,
        sm.wildcards.road,
        sm.params.dynamics,
        sm.params.travel_range,
        sm.params.rtol,
        sm.output.series,
        sm.output.summary,
        design_tables_csv=sm.input.design[0] if sm.input.design else None,
    )
