"""docs/readme/ copies and README.md's claims table from results/ (rule readme)."""

import shutil
import sys
from pathlib import Path

import pandas as pd

from quatspline.study.report import claims_markdown, readme_block

sm = snakemake  # noqa: F821
with open(sm.log[0], "w") as sys.stderr:
    table = claims_markdown(pd.read_csv(sm.input.claims))
    Path(sm.output.claims).write_text(table + "\n", encoding="utf-8")
    shutil.copyfile(sm.input.figure, sm.output.figure)
    shutil.copyfile(sm.input.corner, sm.output.corner)
    readme = Path("README.md")
    readme.write_text(readme_block(readme.read_text(encoding="utf-8"), table), encoding="utf-8")
