"""Reproduction of Houdek, Verlinden & Hajzman, "Non-uniform quaternion spline
interpolation in vehicle kinematics": `snakemake --cores 2` (see README.md)."""

from snakemake.utils import min_version, validate

min_version("9.0")

from quatspline.study.config import check_config, check_yaml

check_yaml("configs/config.yaml")


configfile: "configs/config.yaml"


validate(config, "workflow/schemas/config.schema.yaml")
check_config(config)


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
include: "workflow/rules/tables.smk"
