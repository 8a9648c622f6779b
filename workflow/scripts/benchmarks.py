"""results/benchmarks.csv and its figure (rule benchmarks)."""

from pathlib import Path

from quatspline.study.job_log import job_log
from quatspline.study.steps import benchmark_tables

sm = snakemake  # noqa: F821
with job_log(sm.log[0]):
    benchmark_tables(sm.input.data, sm.output.table, Path(sm.output.figure[0]).with_suffix(""))
