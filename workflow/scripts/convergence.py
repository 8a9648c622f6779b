"""Convergence-order study (rule convergence)."""

import sys
from pathlib import Path

from quatspline.study.steps import convergence_study

sm = snakemake  # noqa: F821
with open(sm.log[0], "w") as sys.stderr:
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
