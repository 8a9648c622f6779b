"""The documentation site (docs/, Sphinx) builds without a warning, and has content.

The build is the README's command, ``sphinx-build -W --keep-going -b html docs OUT``, into
a temporary directory (autosummary writes its stubs to the git-ignored docs/api/generated).
Any Sphinx warning fails it, and so does a docutils message that sphinx-argparse lets
through into the HTML. Each page the site promises has content; each API entry has a
summary line and, where it takes parameters, a Parameters section; the CLI reference
names every subcommand and option of the parser; the config keys are every key of the
schema. With chromium installed, the home page and the QuaternionBSpline page are
screenshotted (kept in pytest's temporary directory) and must show text.
"""

import dataclasses
import importlib
import importlib.util
import inspect
import os
import re
import resource
import shutil
import subprocess
import sys
import time
from pathlib import Path

import pytest

for _mod in ("sphinx", "numpydoc", "myst_parser", "pydata_sphinx_theme", "sphinxarg"):
    pytest.importorskip(_mod, reason="the docs extra is not installed (pip install -e '.[docs]')")

# One build for the module: with pytest-xdist (--dist loadgroup) its tests share a worker, so
# two builds never write docs/api/generated at once.
pytestmark = [pytest.mark.xdist_group("docs")] if importlib.util.find_spec("xdist") else []

REPO = Path(__file__).resolve().parents[2]
DOCS = REPO / "docs"
LOCAL_MATHJAX = Path("/usr/share/javascript/mathjax/MathJax.js")  # Debian's libjs-mathjax
BUILD_CPU_BUDGET_S = 60.0
# The pages the site promises (issue 26), with the words each must at least have.
PAGES = {
    "index": 150,
    "getting_started": 300,
    "guide/curve": 800,
    "guide/design": 400,
    "guide/tables": 500,
    "guide/cli": 800,
    "guide/suspension": 700,
    "guide/maps": 900,
    "guide/export": 300,
    "guide/dynamics": 400,
    "guide/pipeline": 2000,
    "method": 800,
    "reproduction": 400,
    "api/index": 40,
    "benchmarks": 600,
    "fit_rates": 300,
}
# The modules of the API reference: every name of their __all__ has an entry.
API_MODULES = [
    "quatspline", "quatspline.pose", "quatspline.tables", "quatspline.accuracy",
    "quatspline.design", "quatspline.suspension", "quatspline.dynamics",
    "quatspline.engines.exudyn", "quatspline.engines.exudyn_dynamics",
    "quatspline.engines.truth_check", "quatspline.export", "quatspline.metrics",
    "quatspline.cli",
]  # fmt: skip


@pytest.fixture(scope="module")
def site(tmp_path_factory):
    """(html dir, the build's stderr, wall s, CPU s) of one full build."""
    out = tmp_path_factory.mktemp("docs")
    env = dict(os.environ)
    if LOCAL_MATHJAX.is_file():  # maths rendered in the offline screenshots too
        env["QUATSPLINE_DOCS_MATHJAX"] = str(LOCAL_MATHJAX)
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    proc = subprocess.run(
        [sys.executable, "-m", "sphinx", "-W", "--keep-going", "-b", "html",
         "-d", str(out / "doctrees"), str(DOCS), str(out / "html")],
        cwd=REPO, env=env, capture_output=True, text=True, timeout=900,
    )  # fmt: skip
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-6000:]
    return out / "html", proc.stderr, wall, cpu


def _text(html_file):
    """The words of a page's main content (no navigation, no scripts)."""
    html = html_file.read_text(encoding="utf-8")
    main = re.search(r'<article class="bd-article">(.*?)</article>', html, re.S)
    body = main.group(1) if main else html
    body = re.sub(r"<(script|style)\b.*?</\1>", " ", body, flags=re.S)
    return re.sub(r"\s+", " ", re.sub(r"<[^>]+>", " ", body)).strip()


def test_the_build_has_no_warning(site):
    html, stderr, wall, cpu = site
    assert "WARNING" not in stderr and "ERROR" not in stderr, stderr[-6000:]
    # docutils messages that reach the HTML without a Sphinx warning (sphinx-argparse)
    bad = [
        p.relative_to(html).as_posix()
        for p in html.rglob("*.html")
        if 'class="system-message"' in (t := p.read_text(encoding="utf-8"))
        or 'class="problematic"' in t
    ]
    assert not bad, bad


def test_the_build_takes_under_a_minute_of_cpu(site):
    _, _, wall, cpu = site
    print(f"docs build: {wall:.1f} s wall, {cpu:.1f} s CPU")
    assert cpu < BUILD_CPU_BUDGET_S, f"{cpu:.1f} s CPU ({wall:.1f} s wall)"


@pytest.mark.parametrize("page", sorted(PAGES))
def test_every_promised_page_has_content(site, page):
    html, *_ = site
    words = len(_text(html / f"{page}.html").split())
    assert words >= PAGES[page], f"{page}: {words} words"


def test_the_reproduction_page_shows_the_pipelines_copies(site):
    html, *_ = site
    text = _text(html / "reproduction.html")
    claims = (DOCS / "readme" / "claims.md").read_text(encoding="utf-8")
    for row in claims.splitlines()[2:]:
        verdict = row.rsplit("|", 2)[-2].strip().strip("*")
        measured = row.split("|")[2].strip().split(" (")[0]
        assert verdict in text and measured[:40] in text, row[:80]
    page = (html / "reproduction.html").read_text(encoding="utf-8")
    assert "fig3_error.png" in page and "corner.png" in page


def _autosummary_entries():
    """(module, name) of every autosummary entry of docs/api/*.rst."""
    out = []
    for rst in sorted((DOCS / "api").glob("*.rst")):
        text = rst.read_text(encoding="utf-8")
        module = re.search(r"^\.\. currentmodule:: (\S+)", text, re.M)
        if module is None:
            continue
        blocks = re.findall(r"^\.\. autosummary::\n(?:   :.*\n)*\n((?:   \S.*\n)+)", text, re.M)
        out += [(module.group(1), line.strip()) for b in blocks for line in b.splitlines()]
    return out


def test_every_public_name_has_an_api_page(site):
    html, *_ = site
    entries = set(_autosummary_entries())
    for module in API_MODULES:
        for name in importlib.import_module(module).__all__:
            assert (module, name) in entries, f"{module}.{name} is not in docs/api/"
            assert (html / "api" / "generated" / f"{module}.{name}.html").is_file(), name


def _parameters(obj):
    """The names a user passes to ``obj`` (a class: to its own ``__init__``, if it has one)."""
    if inspect.isclass(obj):
        init = next(c.__dict__["__init__"] for c in obj.__mro__ if "__init__" in c.__dict__)
        if not getattr(init, "__module__", "").startswith("quatspline"):
            return []  # Exception's or object's constructor: nothing of the project's
        return list(inspect.signature(init).parameters)[1:]
    return list(inspect.signature(obj).parameters)


@pytest.mark.parametrize("entry", _autosummary_entries(), ids=lambda e: f"{e[0]}.{e[1]}")
def test_api_entry_has_summary_and_parameters(entry):
    from numpydoc.docscrape import ClassDoc, FunctionDoc

    module, name = entry
    obj = getattr(importlib.import_module(module), name)
    if not (inspect.isclass(obj) or inspect.isfunction(obj)):
        # a constant: its summary is the #: comment where it is defined (not its type's doc)
        sys.path.insert(0, str(DOCS / "_ext"))
        from constant_docs import defining_comment

        comment = defining_comment(module, name, obj)
        assert comment and comment[0].strip(), f"{module}.{name}: no #: comment"
        return
    doc = inspect.getdoc(obj) or ""
    assert doc.strip() and doc.strip().splitlines()[0].strip(), f"{module}.{name}: no summary"
    params = _parameters(obj)
    parsed = ClassDoc(obj) if inspect.isclass(obj) else FunctionDoc(obj)
    if dataclasses.is_dataclass(obj):  # a record: its fields are documented as Attributes
        assert parsed["Attributes"] or parsed["Parameters"], f"{module}.{name}: no Attributes"
    elif params:
        assert parsed["Parameters"], f"{module}.{name}{inspect.signature(obj)}: no Parameters"


def test_the_cli_page_has_every_subcommand_and_option(site):
    import argparse

    from quatspline.cli import build_parser

    html, *_ = site
    page = (html / "guide" / "cli.html").read_text(encoding="utf-8")
    sub = next(a for a in build_parser()._actions if isinstance(a, argparse._SubParsersAction))
    for name, parser in sub.choices.items():
        assert f"quatspline {name}" in page, name
        for action in parser._actions:
            for option in set(action.option_strings) - {"-h", "--help"}:
                assert option in page, f"{name} {option}"


def test_the_config_keys_are_every_key_of_the_schema(site):
    import yaml

    html, *_ = site
    page = (html / "guide" / "pipeline.html").read_text(encoding="utf-8")
    table = re.search(r'<table class="[^"]*config-keys[^"]*">(.*?)</table>', page, re.S)
    assert table, "no config-keys table on guide/pipeline"
    text = re.sub(r"<[^>]+>", " ", table.group(1))
    assert text.count("<tr") == 0 and table.group(1).count("<tr") > 60
    schema = yaml.safe_load((REPO / "workflow/schemas/config.schema.yaml").read_text())
    for key, spec in schema["properties"].items():
        assert key in text, key
        for sub in spec.get("properties", {}):
            assert f"{key}.{sub}" in text, f"{key}.{sub}"


def test_nitpicky_reports_a_missing_project_name(tmp_path):
    # The site's reference rules on a two-line project: a quatspline name given by its
    # defining module resolves, a name of another project passes, a missing one is reported.
    (tmp_path / "conf.py").write_text(
        f"import sys; sys.path.insert(0, {str(DOCS / '_ext')!r})\n"
        "extensions = ['sphinx.ext.autodoc', 'external_links']\n"
        "nitpicky = True\n"
        "nitpick_ignore_regex = [(r'py:.*', r'(?!quatspline\\b).*')]\n"
    )
    (tmp_path / "index.rst").write_text(
        "T\n=\n\n.. autofunction:: quatspline.rotation_angle\n\n"
        ":func:`quatspline.metrics.rotation_angle`, :class:`numpy.ndarray`, "
        ":class:`scipy.spatial.transform.Rotation`, :func:`quatspline.no_such_name`\n"
    )
    proc = subprocess.run(
        [sys.executable, "-m", "sphinx", "-q", "-b", "html", str(tmp_path), str(tmp_path / "o")],
        capture_output=True, text=True, timeout=300,
    )  # fmt: skip
    warnings = [line for line in proc.stderr.splitlines() if "WARNING" in line]
    assert len(warnings) == 1 and "quatspline.no_such_name" in warnings[0], proc.stderr
    page = (tmp_path / "o" / "index.html").read_text(encoding="utf-8")
    assert "docs.scipy.org" in page and "#quatspline.rotation_angle" in page


@pytest.mark.skipif(shutil.which("chromium") is None, reason="chromium is not installed")
@pytest.mark.parametrize("page", ["index", "api/generated/quatspline.QuaternionBSpline"])
def test_screenshot_shows_the_page(site, page, tmp_path):
    import matplotlib.image as mpimg

    html, *_ = site
    png = tmp_path / (page.replace("/", "_") + ".png")
    subprocess.run(
        ["chromium", "--headless", "--no-sandbox", "--disable-gpu", f"--screenshot={png}",
         "--window-size=1400,1000", "--virtual-time-budget=10000",
         (html / f"{page}.html").as_uri()],
        capture_output=True, timeout=120, check=True,
    )  # fmt: skip
    img = mpimg.imread(png)[:, :, :3]
    print(f"screenshot: {png}")
    # the page's text: a few per cent dark pixels in the content column; the navbar on top
    content = img[100:, 350:1000].mean(axis=2)
    assert float((content < 0.4).mean()) > 0.02
    navbar = img[:60].mean(axis=2)
    assert float((navbar < 0.6).mean()) > 0.005  # the theme's navigation bar has its links
