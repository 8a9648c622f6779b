"""results/figures/geometries (rule geometries_figure)."""

from pathlib import Path

from quatspline.study.job_log import job_log
from quatspline.study.steps import geometry_comparison

sm = snakemake  # noqa: F821
with job_log(sm.log[0]):
    geometry_comparison(
        dict(zip(sm.params.geometries, sm.input.errors, strict=True)),
        sm.input.summary,
        Path(sm.output[0]).with_suffix(""),
        int(sm.params.n),
        sm.params.paper_method,
        sm.params.labels,
        sm.params.first,
    )
