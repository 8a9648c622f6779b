"""results/benchmarks/rules.csv from the jobs' benchmark files (rule rule_costs)."""

from quatspline.study.job_log import job_log
from quatspline.study.steps import rule_costs

sm = snakemake  # noqa: F821
with job_log(sm.log[0]):
    rule_costs(sm.params.bench_dir, sm.output[0], sm.params.exclude, dict(sm.params.jobs))
