"""results/environment.json (rule environment)."""

from quatspline.study.job_log import job_log
from quatspline.study.steps import environment

sm = snakemake  # noqa: F821
with job_log(sm.log[0]):
    environment(sm.output[0])
