"""Points needed per tolerance, strategy and end conditions on one geometry (rule design)."""

import sys

from quatspline.study.design import design_study
from quatspline.study.plotting import write_csv

sm = snakemake  # noqa: F821
with open(sm.log[0], "w") as sys.stderr:
    d = sm.params.design
    results, tables, errors = design_study(
        sm.input.geometry,
        sm.wildcards.geometry,
        sm.params.travel_range,
        d["tolerances"],
        d["strategies"],
        d["boundaries"],
        d["figure_tol"],
        d["max_n"],
        d["error_samples"],
        skip=d["skip"],
        log=sys.stderr,
    )
    write_csv(results, sm.output.results)
    write_csv(tables, sm.output.tables)
    write_csv(errors, sm.output.errors)
