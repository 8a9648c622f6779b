"""The package's layout: imports go down the layers, no cycles, rooms of a readable size.

The layers are written here once; a new module must be placed in one (the
test names it). Imports are read from the source (quatspline.study.sources).
"""

import ast
import re
from pathlib import Path

import pytest

from quatspline.study.sources import PACKAGE_DIR, import_graph, step_sources

REPO = PACKAGE_DIR.parent.parent

# Bottom to top. A unit is a top-level module or subpackage of quatspline, or
# one of quatspline.study. A unit imports only units of its own layer or below.
LAYERS = [
    ["errors"],
    ["rotations", "metrics"],
    ["basis"],
    ["fit"],
    ["spline_file", "spline", "continuity", "surface", "__init__"],
    ["pose", "tables", "map_tables", "accuracy", "map_accuracy", "suspension", "design",
     "engines", "export", "dynamics"],
    ["cli", "__main__", "study/csv_output", "study/sources"],
    ["study/plotting", "study/job_log"],
    ["study/studies"],
    ["study/figures", "study/recordings"],
    ["study/report"],
    ["study/config", "study/regression", "study/steps", "study/__init__"],
]
LAYER = {unit: k for k, units in enumerate(LAYERS) for unit in units}
MAX_LINES = 450


def _unit(path: Path) -> str:
    parts = path.relative_to(PACKAGE_DIR).with_suffix("").parts
    if parts[0] == "study" and len(parts) > 1:
        return f"study/{parts[1]}"
    return parts[0]


@pytest.fixture(scope="module")
def graph():
    return import_graph()


def _rel(path):
    return path.relative_to(PACKAGE_DIR).as_posix()


def test_every_module_has_a_layer(graph):
    missing = sorted({_unit(p) for p in graph} - set(LAYER))
    assert not missing, f"units without a layer in tests/test_layout.py: {missing}"


def test_imports_go_down(graph):
    upward = [
        f"{_rel(a)} -> {_rel(b)}"
        for a, targets in graph.items()
        for b in targets
        if _unit(a) != _unit(b) and LAYER[_unit(a)] < LAYER[_unit(b)]
    ]
    assert not upward, "imports up the layers:\n" + "\n".join(upward)


def _cycles(edges: dict) -> list:
    """Strongly connected components of more than one node (Tarjan)."""
    index, low, stack, on, out, counter = {}, {}, [], set(), [], [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in edges.get(v, ()):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    for v in list(edges):
        if v not in index:
            visit(v)
    return out


def test_no_cycles_between_units_or_modules(graph):
    units: dict = {}
    for a, targets in graph.items():
        units.setdefault(_unit(a), set()).update(_unit(b) for b in targets if _unit(b) != _unit(a))
    assert _cycles(units) == []
    modules = {_rel(a): {_rel(b) for b in t} for a, t in graph.items()}
    assert _cycles(modules) == []


def test_cycle_detection_can_fail():
    assert _cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]


def test_lower_layers_do_not_import_the_package_face(graph):
    # rotations, basis and fit are imported by the curve; `from quatspline import X`
    # there would run quatspline/__init__.py (which imports the curve) first.
    face = PACKAGE_DIR / "__init__.py"
    offenders = [
        _rel(a) for a, t in graph.items() if LAYER[_unit(a)] <= LAYER["fit"] and face in t
    ]
    assert not offenders


def test_rooms_are_of_a_readable_size():
    # Over MAX_LINES lines a module says why in its docstring ("Its length: ...").
    long = []
    for path in sorted(PACKAGE_DIR.rglob("*.py")):
        text = path.read_text(encoding="utf-8")
        if text.count("\n") > MAX_LINES:
            doc = ast.get_docstring(ast.parse(text)) or ""
            if "Its length:" not in doc:
                long.append(_rel(path))
    assert not long, f"modules over {MAX_LINES} lines without a reason: {long}"


def test_every_package_says_what_it_holds():
    for init in sorted(PACKAGE_DIR.rglob("__init__.py")):
        doc = ast.get_docstring(ast.parse(init.read_text(encoding="utf-8")))
        assert doc and len(doc.splitlines()) >= 3, f"{_rel(init)}: no docstring on what it holds"


def test_public_names_stay_importable():
    from quatspline import ConvergenceError, CurveWarning, QuaternionBSpline  # noqa: F401

    for module in ("pose", "tables", "accuracy", "spline_file", "metrics", "design",
                   "suspension", "engines", "cli"):  # fmt: skip
        __import__(f"quatspline.{module}")


# The workflow's code inputs: every rule that runs a step lists the files it imports.
RULES = sorted((REPO / "workflow" / "rules").glob("*.smk"))


def test_lib_patterns_match_files():
    patterns = []
    for smk in RULES:
        for call in re.findall(r"\blib\(([^)]*)\)", smk.read_text()):
            patterns += re.findall(r'"([^"]+)"', call)[1:]  # the first: the record's name
        core = re.search(r"^CORE = \[(.*?)\]", smk.read_text(), re.S | re.M)
        if core:
            patterns += re.findall(r'"([^"]+)"', core.group(1))
    assert patterns
    for pattern in patterns:
        assert list(PACKAGE_DIR.glob(pattern)), f"lib pattern {pattern!r} matches no file"


def test_step_code_names_scripts_that_call_a_step():
    scripts = set()
    for smk in RULES:
        scripts.update(re.findall(r'step_code\("(\w+)"\)', smk.read_text()))
    assert len(scripts) > 15
    for script in sorted(scripts):
        text = (REPO / "workflow" / "scripts" / f"{script}.py").read_text()
        lines = re.findall(r"^from quatspline\.study\.steps import ([\w, ]+)$", text, re.M)
        steps = [name.strip() for line in lines for name in line.split(",")]
        assert steps, f"workflow/scripts/{script}.py calls no step"
        for step in steps:
            for rel in step_sources(step):
                assert (PACKAGE_DIR / rel).is_file(), rel


def test_scripts_use_only_the_steps_door():
    for script in sorted((REPO / "workflow" / "scripts").glob("*.py")):
        imports = re.findall(r"^from (quatspline[\w.]*) import", script.read_text(), re.M)
        assert set(imports) <= {"quatspline.study.steps", "quatspline.study.job_log"}, script.name


def test_step_sources_follow_lazy_imports():
    fit = step_sources("fit_case")
    assert "fit/newton.py" in fit and "basis/segment_table.py" in fit  # through spline.py
    assert "study/studies/case.py" in fit  # imported inside the step function
    assert "study/recordings/fit_case.py" not in fit  # another step's module
    figures = step_sources("geometry_figures")
    assert "study/quatspline.mplstyle" in figures
    assert "study/studies/robustness.py" not in figures
    with pytest.raises(ValueError, match="no step 'nope'"):
        step_sources("nope")
