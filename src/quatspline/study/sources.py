"""The package's own source files a pipeline step depends on, from its imports.

A rule lists the library files its job runs as inputs, so that a change of a
module reruns exactly the jobs that use it. The list is derived, not kept by
hand: :func:`step_sources` takes the imports of one step function of
:mod:`quatspline.study.steps` (those at the top of ``steps.py`` and those inside
the function) and follows every ``quatspline`` import from there, at any depth
and inside functions too (a lazily imported module is still run), adding each
package's ``__init__.py`` on the way and the style sheet next to
:mod:`quatspline.study.plotting`. :func:`import_graph` gives the same edges
for the whole package (the import-layer test reads them).

Imports are read from the source text (``ast``); nothing is imported or run.
Paths are relative to the package directory (``fit/newton.py``).
"""

from __future__ import annotations

import ast
import functools
from pathlib import Path

__all__ = ["PACKAGE_DIR", "import_graph", "module_path", "step_sources"]

#: The package directory (``src/quatspline`` of a checkout).
PACKAGE_DIR = Path(__file__).resolve().parent.parent
#: Files a module needs that are not imported (path relative to PACKAGE_DIR).
_DATA = {"study/plotting.py": ["study/quatspline.mplstyle"]}


def module_path(module: str) -> Path | None:
    """The file of a ``quatspline`` module (package: its ``__init__.py``), or None."""
    parts = module.split(".")
    if parts[0] != "quatspline":
        return None
    base = PACKAGE_DIR.joinpath(*parts[1:])
    for path in (base.with_suffix(".py"), base / "__init__.py"):
        if path.is_file():
            return path
    return None


def _module_name(path: Path) -> str:
    rel = path.relative_to(PACKAGE_DIR.parent).with_suffix("")
    parts = list(rel.parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def _imported(node, package: str) -> list[str]:
    """Modules named by one import statement (``from a import b`` may name module ``a.b``)."""
    if isinstance(node, ast.Import):
        return [a.name for a in node.names]
    if node.level:  # relative import
        base = package.rsplit(".", node.level - 1)[0] if node.level > 1 else package
        module = f"{base}.{node.module}" if node.module else base
    else:
        module = node.module or ""
    # ``from a import b``: module a.b where b is one, else (a name defined in) a.
    subs = [f"{module}.{a.name}" for a in node.names]
    named = [m for m in subs if module_path(m) is not None]
    return named + ([module] if len(named) < len(subs) else [])


def _targets(names, parents=True) -> set[Path]:
    out = set()
    for name in names:
        path = module_path(name)
        if path is not None:
            out.add(path)
            if not parents:
                continue
            # Importing a.b.c runs a/__init__.py and a/b/__init__.py first.
            parts = name.split(".")
            for k in range(1, len(parts)):
                init = module_path(".".join(parts[:k]))
                if init is not None:
                    out.add(init)
    return out


@functools.cache
def _parse(path: Path) -> ast.Module:
    return ast.parse(path.read_text(encoding="utf-8"), filename=str(path))


def _package_of(path: Path) -> str:
    name = _module_name(path)
    return name if path.name == "__init__.py" else name.rsplit(".", 1)[0]


def imports_of(path: Path, nodes=None, parents=True) -> set[Path]:
    """Package files a module imports (every import statement, at any depth).

    ``parents``: also the ``__init__.py`` of every package on the way, which
    Python runs first; False gives only the modules named.
    """
    if nodes is None:
        return set(_imports_of_file(path, parents))
    package = _package_of(path)
    names = []
    for node in nodes:
        if isinstance(node, ast.Import | ast.ImportFrom):
            names += _imported(node, package)
    return _targets(names, parents) - {path}


@functools.cache
def _imports_of_file(path: Path, parents: bool) -> frozenset[Path]:
    """:func:`imports_of` a whole file (cached: the workflow asks for many steps)."""
    return frozenset(imports_of(path, ast.walk(_parse(path)), parents))


def import_graph() -> dict[Path, set[Path]]:
    """Every module of the package and the modules it names in its imports (no parents)."""
    return {p: imports_of(p, parents=False) for p in sorted(PACKAGE_DIR.rglob("*.py"))}


def _closure(start: set[Path], stop: Path) -> set[Path]:
    """``start`` and all it imports; ``stop`` is kept but not followed."""
    seen, todo = set(), list(start)
    while todo:
        path = todo.pop()
        if path in seen:
            continue
        seen.add(path)
        if path != stop:
            todo.extend(imports_of(path) - seen)
    return seen


def step_sources(step: str) -> list[str]:
    """Source files (package-relative, sorted) that ``quatspline.study.steps.<step>`` runs.

    Raises ValueError if ``steps.py`` has no such function.
    """
    steps = PACKAGE_DIR / "study" / "steps.py"
    tree = _parse(steps)
    funcs = {n.name: n for n in tree.body if isinstance(n, ast.FunctionDef)}
    if step not in funcs:
        raise ValueError(f"quatspline.study.steps has no step {step!r}")
    top = [n for n in tree.body if isinstance(n, ast.Import | ast.ImportFrom)]
    # The step and the steps it calls (e.g. fit_cases -> fit_case), with their imports.
    called, todo = set(), [step]
    while todo:
        name = todo.pop()
        called.add(name)
        for node in ast.walk(funcs[name]):
            if isinstance(node, ast.Name) and node.id in funcs and node.id not in called:
                todo.append(node.id)
    start = imports_of(steps, top) | {steps}
    for name in called:
        start |= imports_of(steps, ast.walk(funcs[name]))
    start |= _targets(["quatspline.study.steps"])
    files = _closure(start, stop=steps)
    for path in list(files):
        for extra in _DATA.get(path.relative_to(PACKAGE_DIR).as_posix(), []):
            files.add(PACKAGE_DIR / extra)
    return sorted(p.relative_to(PACKAGE_DIR).as_posix() for p in files)
