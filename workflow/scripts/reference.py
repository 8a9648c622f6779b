"""Exact truth, look-up tables and Exudyn cross-check of one geometry (rule reference)."""

from quatspline.study.job_log import job_log
from quatspline.study.steps import reference

sm = snakemake  # noqa: F821
with job_log(sm.log[0]):
    keys = [(s, n) for s in sm.params.samplings for n in sm.params.n_points]
    reference(
        sm.input.geometry,
        sm.params.travel_range,
        sm.params.n_samples,
        sm.params.n_points,
        sm.params.rtol,
        sm.output.truth,
        dict(zip(keys, sm.output.datapoints, strict=True)),
        truth_check_csv=sm.output.truth_check,
        truth_check_tol=dict(sm.params.truth_check_tol),
    )
