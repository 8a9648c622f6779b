"""The generated part of the report's landing page (rule report_landing)."""

import sys
from pathlib import Path

from quatspline.study.html import landing_rst
from quatspline.study.report import provenance

sm = snakemake  # noqa: F821
with open(sm.log[0], "w") as sys.stderr:
    captions = [" ".join(Path(c).read_text().split()) for c in sm.input.captions]
    landing_rst(
        sm.input.claims,
        list(zip(sm.input.figures, captions, strict=True)),
        provenance(sm.params.config, sm.params.overrides),
        sm.output[0],
    )
