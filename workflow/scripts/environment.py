"""results/environment.json (rule environment)."""

import sys

from quatspline.study.steps import environment

sm = snakemake  # noqa: F821
with open(sm.log[0], "w") as sys.stderr:
    environment(sm.output[0])
