"""The rerun recording of one (geometry, n) (rule recording)."""

from quatspline.study.job_log import job_log
from quatspline.study.steps import recording

sm = snakemake  # noqa: F821
with job_log(sm.log[0]):
    recording(
        sm.input.geometry,
        sm.input.curve,
        sm.input.errors,
        sm.output[0],
        f"quatspline {sm.wildcards.geometry} n={sm.wildcards.n}",
        datapoints_csv=sm.input.datapoints,
        paper_method=sm.params.paper_method,
    )
