"""results/config.yaml: the config of this run and its overrides (rule config_record)."""

import sys

from quatspline.study.steps import record_config

sm = snakemake  # noqa: F821
with open(sm.log[0], "w") as sys.stderr:
    record_config(sm.params.config, sm.params.overrides, sm.output[0])
