"""Every command of README.md and of the docs' pages works, run as a newcomer would.

Each ```sh block of README.md and of the documentation's Markdown pages (docs/**/*.md,
README first, then the pages in path order, then configs/suspension/README.md) is split
into commands (backslash continuations joined) and run in order with bash in one
temporary copy of the repository's tracked files; each ```python block is run with this
interpreter. A command added to the README or to a page is picked up without touching
this file (blocks meant to be read, not run, are ```text). The few commands
exercised differently are listed in ELSEWHERE (with the reason) and DRY_RUN
(run with `-n`, with the reason); a skip always says why.

The full grid's results/ (and Snakemake's metadata, for the report) are copied
into the clone when they exist and come from the committed config, as after
the README's pipeline line (`.ci/run` runs it first); commands that need them
are skipped otherwise.
"""

import importlib.util
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from quatspline.study.regression import config_mismatch

pytestmark = pytest.mark.pipeline

REPO = Path(__file__).resolve().parents[2]
README = REPO / "README.md"
# The documentation's pages (docs/_build is the build output).
DOC_PAGES = sorted(p for p in (REPO / "docs").rglob("*.md") if "_build" not in p.parts)
# The geometry files' own README (the docs' suspension page includes it).
GEOMETRY_README = REPO / "configs" / "suspension" / "README.md"
BASELINE = REPO / "tests" / "regression" / "baseline"

# (pattern, reason): commands that are not run here.
ELSEWHERE = [
    (r"^python3 -m venv \.venv", "a set-up line: .ci/run runs it verbatim on a clean clone"),
    (r"workflow/profiles/slurm|\[study,slurm\]", "the cluster commands: run by the Slurm CI test"),
    (r"^rerun ", "opens the rerun viewer, a GUI; tests/regression reads the recordings"),
    (
        r"^pytest tests/benchmarks",
        "timings take minutes; `snakemake benchmarks` runs them (-n here)",
    ),
    (r"^pytest$", "the test line itself"),
    (
        r"sphinx-build ",
        "the docs build (and `pip install -e` would re-point the running venv at the "
        "temporary clone): tests/docs/test_docs.py builds the site, warnings as errors",
    ),
    (
        r"^apt-get install",
        "a one-time system set-up (apt, and `pip install -e` would re-point the running venv "
        "at the temporary clone); the screenshot command after it is run when chromium is there",
    ),
]
# (pattern, reason): commands run as a dry run (`-n`).
DRY_RUN = [
    (r"benchmarks$", "timings take minutes of both cores and are not reproducible"),
    (r"geometries=\[sedan\]", "the whole study on one geometry; the quick overlay runs its rules"),
    (r"geometries=\[mycar\]", "the whole study on a copied corner; the dry run checks its config"),
]
# Commands that need the full grid's results/.
NEEDS_FULL_GRID = re.compile(
    r"--report results/report\.html|results/report\.html|^python -m "
    r"quatspline\.study\.regression results "
)


def readme_blocks(path=README):
    """(language, text) of every fenced code block of a Markdown file, in order."""
    return re.findall(r"^```(\w+)\n(.*?)^```", path.read_text(encoding="utf-8"), re.M | re.S)


def readme_commands():
    """(file, language, text): every command of the sh blocks (continuations joined) and
    every python block of README.md, then of the docs' pages, then of the geometry files'
    README (configs/suspension/README.md)."""
    out = []
    for path in (README, *DOC_PAGES, GEOMETRY_README):
        name = path.relative_to(REPO).as_posix()
        for lang, text in readme_blocks(path):
            if lang == "sh":
                joined = re.sub(r"\\\n\s*", " ", text)
                out += [(name, "sh", line.strip()) for line in joined.splitlines() if line.strip()]
            elif lang == "python":
                out.append((name, "python", text))
    return out


def _id(cmd):
    name, lang, text = cmd
    first = text.strip().splitlines()[0]
    return f"{name}: {lang}: {first[:70]}"


def _match(table, text):
    command = re.sub(r"\s+#.*$", "", text)  # without its trailing comment
    return next((why for pattern, why in table if re.search(pattern, command)), None)


@pytest.fixture(scope="module")
def clone(tmp_path_factory):
    """A copy of the tracked files (mtimes kept), with the full grid's results if there are."""
    work = tmp_path_factory.mktemp("clone")
    files = subprocess.run(
        ["git", "ls-files", "-z"], cwd=REPO, capture_output=True, text=True, check=True
    ).stdout.split("\0")
    for rel in filter(None, files):
        src = REPO / rel
        if src.is_file():
            (work / rel).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(src, work / rel)
    full = (REPO / "results" / "summary.csv").is_file() and not config_mismatch(
        REPO / "results", BASELINE
    )
    if full:
        shutil.copytree(
            REPO / "results",
            work / "results",
            copy_function=shutil.copy2,
            ignore=shutil.ignore_patterns("*-failed-diff.png", "report.html"),
        )
        # Snakemake's records of the outputs: `--report` leaves out files without them.
        meta = REPO / ".snakemake" / "metadata"
        if meta.is_dir():
            shutil.copytree(meta, work / ".snakemake" / "metadata", copy_function=shutil.copy2)
    return work, full


def test_readme_has_commands():
    cmds = readme_commands()
    assert len([c for c in cmds if c[1] == "sh"]) >= 8
    assert any("--configfile" in t for *_, t in cmds) and any("--config " in t for *_, t in cmds)
    # every page of the user guide and the getting-started page show code that runs
    pages = {name for name, *_ in cmds}
    assert "README.md" in pages and "docs/getting_started.md" in pages
    assert "configs/suspension/README.md" in pages
    for page in ("curve", "design", "tables", "suspension", "maps", "export", "dynamics",
                 "pipeline"):
        assert f"docs/guide/{page}.md" in pages, page


@pytest.mark.parametrize("cmd", readme_commands(), ids=_id)
def test_readme_command(clone, cmd):
    work, full = clone
    _, lang, text = cmd
    if lang == "python":
        proc = subprocess.run(
            [sys.executable, "-c", text], cwd=work, capture_output=True, text=True, timeout=600
        )
        assert proc.returncode == 0, proc.stderr[-3000:]
        return
    why = _match(ELSEWHERE, text)
    if why:
        pytest.skip(why)
    if (text.startswith("chromium") or "screenshot_rrd.py" in text) and shutil.which(
        "chromium"
    ) is None:
        pytest.skip("chromium is not installed (apt-get install chromium)")
    if "screenshot_rrd.py" in text and importlib.util.find_spec("websocket") is None:
        pytest.skip("websocket-client is not installed (the `screenshots` extra)")
    if NEEDS_FULL_GRID.search(text) and not full:
        pytest.skip(
            "needs the full grid's results/ from the committed config: run "
            "`snakemake --cores 2` first (.ci/run does)"
        )
    dry = _match(DRY_RUN, text)
    if dry:
        text = re.sub(r"^snakemake ", "snakemake -n ", text)
    env = dict(os.environ, PATH=f"{Path(sys.executable).parent}{os.pathsep}{os.environ['PATH']}")
    env.pop("QUATSPLINE_REQUIRE_RESULTS", None)
    proc = subprocess.run(
        ["bash", "-euo", "pipefail", "-c", text],
        cwd=work,
        env=env,
        capture_output=True,
        text=True,
        timeout=900,
    )
    assert proc.returncode == 0, f"{text}\n{proc.stdout[-3000:]}\n{proc.stderr[-3000:]}"


def test_readme_claims_table_is_the_committed_copy():
    # The README's table between its markers is docs/readme/claims.md (rule readme writes
    # both; the regression tests check that they are the current results).
    from quatspline.study.report.markdown import readme_block

    text = README.read_text(encoding="utf-8")
    table = (REPO / "docs" / "readme" / "claims.md").read_text(encoding="utf-8").rstrip("\n")
    assert readme_block(text, table) == text and table.count("\n") >= 4
    assert "![theta_e vs travel" in text and (REPO / "docs/readme/fig3_error.png").is_file()
