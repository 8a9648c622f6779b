import re

import pytest
from conftest import REPO, snakemake

pytestmark = pytest.mark.pipeline

# Accepted `snakemake --lint` findings, with the reason (README, "Lint"). Snakemake cannot
# silence a lint and exits 1 on any, printing this one once per rule; this test filters
# exactly it and fails, listing only the others, on anything else.
ACCEPTED = {
    # The study runs in the README's virtual environment pinned by constraints.txt;
    # the target machines have no conda or container runtime.
    "Specify a conda environment or container for each rule.",
}


def test_snakemake_lint_has_only_the_accepted_findings():
    proc = snakemake("--lint", cwd=REPO, check=False)
    text = proc.stdout + proc.stderr
    headings = re.findall(r"^Lints for (.+?) \(", text, re.M)
    findings = re.findall(r"^\s+\* (.+?):?$", text, re.M)
    assert findings, "lint printed nothing: the parser no longer matches its output"
    # Only rules have findings (none for the Snakefile as a whole), one accepted each.
    assert all(h.startswith("rule ") for h in headings), headings
    assert len(findings) == len(headings), (len(findings), len(headings))
    others = sorted({f.rstrip(":").strip() for f in findings} - ACCEPTED)
    assert not others, "\n".join(others)
