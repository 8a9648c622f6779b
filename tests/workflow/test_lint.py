import re

import pytest
from conftest import REPO, snakemake

pytestmark = pytest.mark.pipeline

# Accepted `snakemake --lint` findings, with the reason (README, "Lint"):
ACCEPTED = {
    # The study runs in the README's virtual environment pinned by constraints.txt;
    # the target machines have no conda or container runtime.
    "Specify a conda environment or container for each rule.",
}


def test_snakemake_lint_has_only_the_accepted_findings():
    proc = snakemake("--lint", cwd=REPO, check=False)
    text = proc.stdout + proc.stderr
    findings = {m.group(1).rstrip(":").strip() for m in re.finditer(r"^\s+\* (.+?):?$", text, re.M)}
    assert findings, "lint printed nothing: the parser no longer matches its output"
    assert findings <= ACCEPTED, findings - ACCEPTED
