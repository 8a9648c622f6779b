"""Every variant of the grid for one (geometry, n) (rule fit_case)."""

from quatspline.study.job_log import job_log
from quatspline.study.steps import fit_case

sm = snakemake  # noqa: F821
with job_log(sm.log[0]):
    fit_case(
        sm.wildcards.geometry,
        int(sm.wildcards.n),
        sm.input.truth,
        dict(zip(sm.params.samplings, sm.input.datapoints, strict=True)),
        sm.params.grid,
        sm.params.tol,
        sm.params.max_iter,
        sm.params.interior,
        sm.params.paper_method,
        {k: sm.output[k] for k in ("summary", "errors", "controls", "diagnostics", "curve")},
    )
