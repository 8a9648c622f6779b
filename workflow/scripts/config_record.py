"""results/config.yaml: the config of this run and its overrides (rule config_record)."""

from quatspline.study.job_log import job_log
from quatspline.study.steps import record_config

sm = snakemake  # noqa: F821
with job_log(sm.log[0]):
    record_config(sm.params.config, sm.params.overrides, sm.output[0])
