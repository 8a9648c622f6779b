"""docs/readme/ copies and README.md's claims table from results/ (rule readme)."""

from quatspline.study.job_log import job_log
from quatspline.study.steps import readme

sm = snakemake  # noqa: F821
with job_log(sm.log[0]):
    readme(
        sm.input.claims,
        sm.input.figure,
        sm.input.corner,
        sm.output.claims,
        sm.output.figure,
        sm.output.corner,
        dict(zip(sm.input.docs_figures, sm.output.docs_figures, strict=True)),
    )
