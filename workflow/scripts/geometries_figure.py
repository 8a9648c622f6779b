"""results/figures/geometries (rule geometries_figure)."""

import sys
from pathlib import Path

from quatspline.study.steps import geometry_comparison

sm = snakemake  # noqa: F821
with open(sm.log[0], "w") as sys.stderr:
    geometry_comparison(
        dict(zip(sm.params.geometries, sm.input.errors, strict=True)),
        sm.input.summary,
        Path(sm.output[0]).with_suffix(""),
        int(sm.params.n),
        sm.params.paper_method,
        sm.params.labels,
        sm.params.first,
    )
