"""A job's library sources are one input, their hashes: a change reruns exactly its importers."""

import shutil

import pytest
import yaml
from conftest import REPO, snakemake

pytestmark = pytest.mark.pipeline

TINY = {"steps_deg": [30], "spacing_ratios": [1], "n": 5, "seeds": [0]}


def _copy(tmp):
    """The workflow with its own copy of the sources (the jobs still import the repository's)."""
    for name in ("Snakefile", "workflow", "configs", "paper", "src"):
        src = REPO / name
        if src.is_dir():
            shutil.copytree(src, tmp / name, ignore=shutil.ignore_patterns("__pycache__"))
        else:
            shutil.copy2(src, tmp / name)
    cfg = yaml.safe_load((tmp / "configs" / "config.yaml").read_text())
    cfg["robustness"] = TINY
    (tmp / "configs" / "config.yaml").write_text(yaml.safe_dump(cfg, sort_keys=False))
    return tmp


def _smk(work, *args):
    proc = snakemake("--cores", "1", *args, "results/robustness.csv", cwd=work,
                     snakefile=work / "Snakefile")  # fmt: skip
    return proc.stdout + proc.stderr


def test_only_a_changed_source_of_the_step_reruns_it(tmp_path):
    work = _copy(tmp_path)
    _smk(work)
    record = work / "results" / "code" / "robustness.sha256"
    lines = record.read_text().splitlines()
    assert "src/quatspline/fit/free_links.py" in {line.split("  ")[1] for line in lines}
    assert all(len(line.split("  ")[0]) == 64 for line in lines)  # sha256sum's format
    assert "Nothing to be done" in _smk(work, "-n")
    # Touched, not changed: nothing to do (the record's text, hence its mtime, stays).
    (work / "src" / "quatspline" / "spline.py").touch()
    before = record.stat().st_mtime_ns
    assert "Nothing to be done" in _smk(work, "-n")
    assert record.stat().st_mtime_ns == before
    # A module the step does not import: nothing to do.
    with open(work / "src" / "quatspline" / "design" / "table.py", "a") as f:
        f.write("# edited\n")
    assert "Nothing to be done" in _smk(work, "-n")
    # One it imports: the step reruns, its record names the new hash.
    with open(work / "src" / "quatspline" / "fit" / "free_links.py", "a") as f:
        f.write("# edited\n")
    out = _smk(work, "-n")
    assert "rule robustness:" in out and "Nothing to be done" not in out
    assert record.read_text() != "\n".join(lines) + "\n"
