"""Sphinx configuration of the quatspline documentation.

Build (warnings are errors): ``sphinx-build -W --keep-going -b html docs docs/_build/html``.
No network: no intersphinx; the few external names the docstrings use link by URL
(``docs/_ext/external_links.py``).
"""

import os
import sys
from pathlib import Path

DOCS = Path(__file__).resolve().parent
sys.path.insert(0, str(DOCS / "_ext"))

import quatspline  # noqa: E402

project = "quatspline"
author = "the quatspline developers"
copyright = "2026, the quatspline developers"
version = release = quatspline.__version__

extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.mathjax",
    "numpydoc",
    "myst_parser",
    "sphinxarg.ext",
    "external_links",
    "config_keys",
    "constant_docs",
]

# No "smart" dashes and quotes: option names such as --truth in the command's texts stay
# as typed.
smartquotes = False
# Literal blocks without a language (the command's examples, formulas in docstrings) as
# plain text; Markdown code fences name theirs.
highlight_language = "text"

source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
root_doc = "index"
# docs/readme/claims.md is included by reproduction.md (the pipeline's `readme` rule writes
# it); it is not a page of its own.
exclude_patterns = ["_build", "readme/claims.md", "**/.ipynb_checkpoints"]
templates_path = ["_templates"]

myst_enable_extensions = ["colon_fence", "dollarmath", "amsmath", "deflist"]
myst_heading_anchors = 3

# API reference: one page per public name, from the docstrings.
autosummary_generate = True
autosummary_imported_members = True
autodoc_default_options = {"member-order": "bysource"}
autodoc_typehints = "none"
# The page tables of contents name members without their class ("save()", not
# "QuaternionBSpline.save()"): the right sidebar stays narrow.
toc_object_entries_show_parents = "hide"
numpydoc_show_class_members = False
numpydoc_class_members_toctree = False
numpydoc_xref_param_type = True
numpydoc_xref_aliases = {
    name: f"quatspline.{name}"
    for name in ("QuaternionBSpline", "QuaternionSurface", "ConvergenceError", "CurveWarning")
} | {
    "PoseSpline": "quatspline.pose.PoseSpline",
    "PoseSurface": "quatspline.pose.PoseSurface",
    "Table": "quatspline.tables.Table",
    "Geometry": "quatspline.suspension.Geometry",
    "Rotation": "scipy.spatial.transform.Rotation",
    # numpydoc's defaults point into numpy's and Python's inventories (none here): plain words
    # (in numpydoc_xref_ignore) or the URLs of docs/_ext/external_links.py.
    "array_like": "array_like", "array-like": "array_like", "sequence": "sequence",
    "iterable": "iterable", "generator": "generator", "scalar": "scalar",
    "bool": "bool", "boolean": "bool", "callable": "callable", "None": "None",
    "True": "True", "False": "False", "float": "float", "int": "int", "str": "str",
    "string": "str", "list": "list", "dict": "dict", "tuple": "tuple",
}
numpydoc_xref_ignore = {
    "optional", "or", "of", "shape", "default", "array_like", "array-like", "n", "m", "k",
    "sequence", "callable", "mapping", "path-like", "file-like", "iterable", "None", "generator",
    "scalar", "True", "False",
}

# Every reference to a quatspline name must resolve; numpydoc's type phrases and the names
# of other projects (numpy, scipy, Python) without an URL in external_links are let through.
nitpicky = True
nitpick_ignore_regex = [(r"py:.*", r"(?!quatspline\b).*")]

# Maths renders in the browser with MathJax 3 from its CDN, as on the scientific-Python sites.
# Offline (a machine without network, the docs test's screenshots): QUATSPLINE_DOCS_MATHJAX=
# /usr/share/javascript/mathjax/MathJax.js (Debian's libjs-mathjax, MathJax 2) for a local copy.
if os.environ.get("QUATSPLINE_DOCS_MATHJAX"):
    mathjax_path = Path(os.environ["QUATSPLINE_DOCS_MATHJAX"]).as_uri() + "?config=TeX-AMS_CHTML"
    mathjax3_config = None
    mathjax2_config = {"tex2jax": {"processClass": "math", "ignoreClass": "tex2jax_ignore"}}

html_theme = "pydata_sphinx_theme"
html_title = "quatspline"
html_static_path = ["_static"]
html_css_files = ["custom.css"]
html_theme_options = {
    "navbar_align": "left",
    "show_toc_level": 2,
    "navigation_with_keys": False,
    "secondary_sidebar_items": ["page-toc"],
    "footer_start": ["copyright"],
    "footer_end": ["sphinx-version"],
}
html_sidebars = {"index": [], "getting_started": [], "method": [], "reproduction": [],
                 "benchmarks": []}
html_show_sourcelink = False
