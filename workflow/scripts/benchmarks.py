"""results/benchmarks.csv and its figure (rule benchmarks)."""

import sys
from pathlib import Path

from quatspline.study.steps import benchmark_tables

sm = snakemake  # noqa: F821
with open(sm.log[0], "w") as sys.stderr:
    benchmark_tables(sm.input.data, sm.output.table, Path(sm.output.figure[0]).with_suffix(""))
