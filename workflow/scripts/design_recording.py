"""The rerun recording of one geometry's table designs.

For a rule with inputs ``tables`` and ``errors`` (``results/design/{geometry}_*.csv``),
one ``.rrd`` output and the ``geometry`` wildcard; stderr goes to the rule's log if it has one.
"""

import contextlib
import sys

from quatspline.study.steps import design_recording

sm = snakemake  # noqa: F821
log = open(sm.log[0], "w") if sm.log else contextlib.nullcontext(sys.stderr)
with log as sys.stderr:
    design_recording(
        sm.input.tables, sm.input.errors, sm.output[0], f"quatspline design {sm.wildcards.geometry}"
    )
