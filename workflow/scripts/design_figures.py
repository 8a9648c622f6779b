"""Figures design_points_vs_tolerance and design_errors (rule design_figures)."""

import sys
from pathlib import Path

import pandas as pd

from quatspline.study.design_figures import figure_errors, figure_points_vs_tolerance

sm = snakemake  # noqa: F821
with open(sm.log[0], "w") as sys.stderr:
    results = pd.concat([pd.read_csv(p) for p in sm.input.results], ignore_index=True)
    errors = pd.concat([pd.read_csv(p) for p in sm.input.errors], ignore_index=True)
    tables = pd.concat([pd.read_csv(p) for p in sm.input.tables], ignore_index=True)
    labels = dict(sm.params.labels)
    figure_points_vs_tolerance(results, Path(sm.output.points).with_suffix(""), labels)
    figure_errors(
        errors,
        tables,
        results,
        Path(sm.output.errors).with_suffix(""),
        float(sm.params.figure_tol),
        labels,
    )
