"""Fixed-point vs Newton table (rule solver_study)."""

import sys

from quatspline.study.steps import solver_study

sm = snakemake  # noqa: F821
with open(sm.log[0], "w") as sys.stderr:
    cases = [(g, int(n)) for g, n in sm.params.cases]
    solver_study(
        sm.input.summary, dict(zip(cases, sm.input.diagnostics, strict=True)), sm.output[0]
    )
