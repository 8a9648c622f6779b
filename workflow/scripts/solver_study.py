"""Fixed-point vs Newton table (rule solver_study)."""

from quatspline.study.job_log import job_log
from quatspline.study.steps import solver_study

sm = snakemake  # noqa: F821
with job_log(sm.log[0]):
    cases = [(g, int(n)) for g, n in sm.params.cases]
    solver_study(
        sm.input.summary, dict(zip(cases, sm.input.diagnostics, strict=True)), sm.output[0]
    )
