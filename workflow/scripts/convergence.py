"""Convergence-order study (rule convergence)."""

from pathlib import Path

from quatspline.study.job_log import job_log
from quatspline.study.steps import convergence_study

sm = snakemake  # noqa: F821
with job_log(sm.log[0]):
    convergence_study(
        sm.input.geometry,
        sm.params.n_points,
        sm.params.travel_range,
        sm.params.n_samples,
        sm.params.interior,
        sm.output.table,
        sm.output.orders,
        Path(sm.output.figure).with_suffix(""),
    )
