"""Every method fitted on one grid of one geometry and measured on the truth (rule map_fit)."""

from quatspline.study.job_log import job_log
from quatspline.study.steps import map_fit

sm = snakemake  # noqa: F821
with job_log(sm.log[0]):
    map_fit(
        sm.input.geometry,
        sm.wildcards.geometry,
        sm.input.truth,
        sm.params.grid,
        sm.params.maps,
        {k: sm.output[k] for k in ("summary", "errors", "nodes", "diagnostics", "toe")},
    )
