"""The rerun recording of one geometry's table designs.

For a rule with inputs ``tables`` and ``errors`` (``results/design/{geometry}_*.csv``),
one ``.rrd`` output and the ``geometry`` wildcard; stderr goes to the rule's log if it has one.
"""

from quatspline.study.job_log import job_log
from quatspline.study.steps import design_recording

sm = snakemake  # noqa: F821
with job_log(sm.log[0] if sm.log else None):
    design_recording(
        sm.input.tables, sm.input.errors, sm.output[0], f"quatspline design {sm.wildcards.geometry}"
    )
