"""Points needed per tolerance, strategy and end conditions on one geometry, and its
recording (rule design)."""

from quatspline.study.job_log import job_log
from quatspline.study.steps import design, design_recording

sm = snakemake  # noqa: F821
with job_log(sm.log[0]) as log:
    design(
        sm.input.geometry,
        sm.wildcards.geometry,
        sm.params.travel_range,
        sm.params.design,
        {k: sm.output[k] for k in ("results", "tables", "errors")},
        log=log,
    )
    design_recording(
        sm.output.tables,
        sm.output.errors,
        sm.output.recording,
        f"quatspline design {sm.wildcards.geometry}",
    )
