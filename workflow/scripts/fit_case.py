"""Every variant of the grid for every n of one geometry (rule fit_case)."""

from quatspline.study.job_log import job_log
from quatspline.study.steps import fit_cases

sm = snakemake  # noqa: F821
with job_log(sm.log[0]):
    ns = [int(n) for n in sm.params.n_points]
    keys = [(s, n) for s in sm.params.samplings for n in ns]
    fit_cases(
        sm.wildcards.geometry,
        ns,
        sm.input.truth,
        dict(zip(keys, sm.input.datapoints, strict=True)),
        sm.params.grid,
        sm.params.tol,
        sm.params.max_iter,
        sm.params.interior,
        sm.params.paper_method,
        {k: sm.output[k] for k in ("summary", "errors", "controls", "diagnostics", "curve")},
    )
