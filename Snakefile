"""Reproduction of Houdek, Verlinden & Hajzman, "Non-uniform quaternion spline
interpolation in vehicle kinematics": `snakemake --cores 2` (see README.md)."""

import os

from snakemake.utils import min_version, validate

min_version("9.0")

from quatspline.study.config import check_yaml, prepare_config

check_yaml("configs/config.yaml")


configfile: "configs/config.yaml"


# The landing page of `snakemake --report`: the study, the claims, the headline figures.
report: "workflow/report/workflow.rst"


# Numeric strings from --config coerced, one short message per bad key, defaults filled in,
# checks beyond the schema (not again in a cluster job's own process: the main process ran
# them on the same config); CONFIG_OVERRIDES = keys that differ from configs/config.yaml.
CONFIG_OVERRIDES = prepare_config(
    config, f"{workflow.basedir}/workflow/schemas/config.schema.yaml", "configs/config.yaml",
    check=not workflow.remote_exec,
)
validate(config, "workflow/schemas/config.schema.yaml")
# Every job inherits the solve path (quatspline.fit.compiled reads this variable); a write,
# not a use of the environment (what the lint's envvars check is about).
os.environ.update(QUATSPLINE_COMPILED="1" if config["compiled_solves"] else "0")


include: "workflow/rules/common.smk"


rule all:
    input:
        all_outputs(),
    default_target: True


include: "workflow/rules/reference.smk"
include: "workflow/rules/fit.smk"
include: "workflow/rules/figures.smk"
include: "workflow/rules/recordings.smk"
include: "workflow/rules/studies.smk"
include: "workflow/rules/report.smk"
include: "workflow/rules/design.smk"
include: "workflow/rules/tables.smk"
include: "workflow/rules/maps.smk"
include: "workflow/rules/dynamics.smk"


if not RUN:  # the README's copies come from the full grid only


    include: "workflow/rules/readme.smk"
