"""Docstrings of constants re-exported by a package: the ``#:`` comment where they are defined.

``quatspline.design.STRATEGIES`` is defined (with its ``#:`` comment) in
``quatspline.design.table``; autodoc looks for the comment in ``quatspline.design`` only and
falls back to the value's type (``tuple``: "Built-in immutable sequence."). For a
``quatspline`` constant this takes the comment of the module that defines it: the package's
submodule holding the same object under the same name with a ``#:`` comment.
"""

import sys

from sphinx.pycode import ModuleAnalyzer, PycodeError


def defining_comment(package: str, name: str, obj):
    """The ``#:`` comment lines of ``name`` in ``package`` or a submodule holding ``obj``."""
    for modname in sorted(m for m in list(sys.modules) if m == package or
                          m.startswith(package + ".")):  # fmt: skip
        module = sys.modules[modname]
        if getattr(module, name, None) is not obj:
            continue
        try:
            docs = ModuleAnalyzer.for_module(modname).find_attr_docs()
        except PycodeError:
            continue
        lines = docs.get(("", name))
        if lines:
            return [line for line in lines]
    return None


def _process(app, what, name, obj, options, lines):
    if what not in ("data", "attribute") or not name.startswith("quatspline."):
        return
    package, attr = name.rsplit(".", 1)
    comment = defining_comment(package, attr, obj)
    if comment is not None:
        lines[:] = comment


def setup(app):
    """Register the docstring hook."""
    app.connect("autodoc-process-docstring", _process)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
