"""Links to the few external names the docstrings use, by URL (no intersphinx: no network).

A ``py`` cross-reference that Sphinx cannot resolve and whose target is a key of
:data:`URLS` (or ends with ``.`` and a key's last part) becomes a link to that URL;
a ``quatspline`` name given by its defining module's path links to the page of the same
object under its public name; anything else is left to ``nitpicky``.
"""

import importlib

from docutils import nodes
from sphinx.util.nodes import make_refnode

SCIPY = "https://docs.scipy.org/doc/scipy/reference/generated/"
NUMPY = "https://numpy.org/doc/stable/reference/generated/"
PYTHON = "https://docs.python.org/3/library/"

URLS = {
    "scipy.spatial.transform.Rotation": SCIPY + "scipy.spatial.transform.Rotation.html",
    "scipy.spatial.transform.RotationSpline": SCIPY
    + "scipy.spatial.transform.RotationSpline.html",
    "scipy.interpolate.CubicSpline": SCIPY + "scipy.interpolate.CubicSpline.html",
    "scipy.interpolate.make_interp_spline": SCIPY
    + "scipy.interpolate.make_interp_spline.html",
    "numpy.ndarray": NUMPY + "numpy.ndarray.html",
    "numpy.random.Generator": "https://numpy.org/doc/stable/reference/random/generator.html",
    "pathlib.Path": PYTHON + "pathlib.html#pathlib.Path",
    "argparse.ArgumentParser": PYTHON + "argparse.html#argparse.ArgumentParser",
    "float": PYTHON + "functions.html#float",
    "int": PYTHON + "functions.html#int",
    "str": PYTHON + "stdtypes.html#str",
    "bool": PYTHON + "functions.html#bool",
    "dict": PYTHON + "stdtypes.html#dict",
    "list": PYTHON + "stdtypes.html#list",
    "tuple": PYTHON + "stdtypes.html#tuple",
    "ValueError": PYTHON + "exceptions.html#ValueError",
    "RuntimeError": PYTHON + "exceptions.html#RuntimeError",
    "UserWarning": PYTHON + "exceptions.html#UserWarning",
}
SHORT = {
    "Rotation": "scipy.spatial.transform.Rotation",
    "RotationSpline": "scipy.spatial.transform.RotationSpline",
    "CubicSpline": "scipy.interpolate.CubicSpline",
    "ndarray": "numpy.ndarray",
    "np.ndarray": "numpy.ndarray",
    "Path": "pathlib.Path",
}


def _resolve(dotted):
    """The Python object at ``dotted`` (module, then attributes), or None."""
    parts = dotted.split(".")
    for i in range(len(parts), 0, -1):
        try:
            obj = importlib.import_module(".".join(parts[:i]))
        except ImportError:
            continue
        try:
            for attr in parts[i:]:
                obj = getattr(obj, attr)
        except AttributeError:
            return None
        return obj
    return None


def _public_name(env, target):
    """The documented name of the object that ``target`` (a defining module's path) is.

    A docstring may name ``quatspline.suspension.geometry.load_geometry``, which the API
    reference documents as ``quatspline.suspension.load_geometry``: the same object.
    """
    obj = _resolve(target)
    if obj is None:
        return None
    objects = env.get_domain("py").objects
    for name in objects:
        if name.rsplit(".", 1)[-1] == target.rsplit(".", 1)[-1] and _resolve(name) is obj:
            return name
    return None


def _project_reference(app, env, node, contnode, target):
    """A link for a ``quatspline`` name that exists but has no entry of its own.

    Public objects named by their defining module's path link to their page; a name
    inside an internal module (only the module's docstring is documented, on the
    internals page) links to the nearest documented parent. A name that does not exist
    stays unresolved, and nitpicky reports it.
    """
    domain = env.get_domain("py")
    name = _public_name(env, target)
    if name is not None:
        entry = domain.objects[name]
        return make_refnode(app.builder, node["refdoc"], entry.docname, entry.node_id,
                            contnode, name)
    if _resolve(target) is None:
        return None
    parts = target.split(".")
    for i in range(len(parts) - 1, 0, -1):
        parent = ".".join(parts[:i])
        entry = domain.objects.get(parent)
        if entry is not None:
            return make_refnode(app.builder, node["refdoc"], entry.docname, entry.node_id,
                                contnode, f"{target} (in {parent})")
    return None


def _missing_reference(app, env, node, contnode):
    if node.get("refdomain") != "py":
        return None
    target = node.get("reftarget", "")
    if target.startswith("quatspline."):
        return _project_reference(app, env, node, contnode, target)
    key = target if target in URLS else SHORT.get(target)
    if key is None:
        return None
    ref = nodes.reference("", "", internal=False, refuri=URLS[key], reftitle=key)
    ref += contnode
    return ref


def setup(app):
    """Register the missing-reference handler."""
    app.connect("missing-reference", _missing_reference)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
