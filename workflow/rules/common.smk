# Shared names and helpers of the workflow (no rules here).
import functools
import hashlib
import os
import re
from pathlib import Path

from quatspline.study.config import geometry_label, geometry_path
from quatspline.study.sources import step_sources

# `--config run=NAME` writes to results/NAME/ and logs/NAME/, beside the full grid's results/.
RUN = str(config.get("run") or "")
RESULTS = f"results/{RUN}" if RUN else "results"
LOGS = f"logs/{RUN}" if RUN else "logs"
GEOMETRIES = list(config["geometries"])
NS = [int(n) for n in config["n_points"]]
SAMPLINGS = ["constant-angle", "uniform"]
PAPER_GEOMETRY = config["paper_geometry"]
PEER_N = 33 if 33 in NS else NS[0]
FIGURES = [
    "fig2_spacing",
    "fig3_error",
    "fig4_error_zoom",
    "boundary_conditions",
    "knots",
    "solver_convergence",
] + (["peers"] if config["peers"] else [])
FIGURE_FILES = ["png", "pdf", "csv"]
CASE_TABLES = ["summary", "errors", "controls", "diagnostics", "curve"]


# The maps study (workflow/rules/maps.smk), when the config has a `maps:` block.
MAPS = config.get("maps") or {}
# Its geometries not in `geometries` are skipped (--config geometries=[sedan] alone).
MAP_GEOMETRIES = [g for g in MAPS.get("geometries", []) if g in GEOMETRIES]
MAP_GRIDS = [f"{int(a)}x{int(b)}" for a, b in MAPS.get("grids", [])]
MAP_TABLES = ["summary", "errors", "nodes", "diagnostics", "toe"]
MAP_FIGURE_GRID = MAP_GRIDS[len(MAP_GRIDS) // 2] if MAP_GRIDS else None  # the middle grid


# What the table buys (workflow/rules/dynamics.smk), when the config has a `dynamics:` block.
DYNAMICS = config.get("dynamics") or {}
DYNAMICS_DIR = DYNAMICS.get("parameter_dir", "configs/dynamics")
# Its geometries not in `geometries` are skipped (--config geometries=[sedan] alone).
DYNAMICS_CASES = [[g, r] for g in DYNAMICS.get("geometries", []) if g in GEOMETRIES
                  for r in DYNAMICS.get("roads", [])]
DYNAMICS_DESIGN = any(t["points"] == "design" for t in DYNAMICS.get("tables", []))
DYNAMICS_FIGURES = [f"{k}_{g}_{r}" for g, r in DYNAMICS_CASES for k in ("response", "error")] + (
    ["cost"] if DYNAMICS_CASES else []
)
DYNAMICS_OUTPUTS = (
    [f"{RESULTS}/dynamics/{g}/{r}{s}.csv" for g, r in DYNAMICS_CASES for s in ("", "_summary")]
    + [f"{RESULTS}/dynamics/{t}.csv" for t in ("summary", "speedup")]
    + [f"{RESULTS}/figures/dynamics/{k}.{e}" for k in DYNAMICS_FIGURES for e in FIGURE_FILES]
    if DYNAMICS_CASES
    else []
)


wildcard_constraints:
    geometry="|".join(GEOMETRIES),
    road="bump|sweep",
    grid=r"\d+x\d+",
    n=r"\d+",
    sampling="constant-angle|uniform",


# The library's sources in this checkout (absolute: runs with -d DIR elsewhere find them too).
SOURCES = Path(workflow.basedir) / "src" / "quatspline"


def lib(name, *patterns):
    """The code record ``name`` of the library sources matching glob patterns (no step)."""
    files = set()
    for pattern in patterns:
        found = [p.relative_to(SOURCES).as_posix() for p in SOURCES.glob(pattern)]
        if not found:
            raise ValueError(f"lib({pattern!r}): no file of src/quatspline matches")
        files.update(found)
    return code_record(name, files)


def step_code(script):
    """The code record of the library sources the step of workflow/scripts/{script}.py runs.

    The sources come from the step's imports (quatspline.study.sources.step_sources); a
    change of one reruns exactly the jobs that import it (code_record).
    """
    text = (Path(workflow.basedir) / "workflow" / "scripts" / f"{script}.py").read_text()
    lines = re.findall(r"^from quatspline\.study\.steps import ([\w, ]+)$", text, re.M)
    steps = [name.strip() for line in lines for name in line.split(",")]
    if not steps:
        raise ValueError(f"workflow/scripts/{script}.py calls no quatspline.study.steps function")
    return code_record(script, {p for step in steps for p in step_sources(step)})


@functools.cache
def _sha256(rel):
    return hashlib.sha256((SOURCES / rel).read_bytes()).hexdigest()


def code_record(name, rel_files):
    """RESULTS/code/{name}.sha256: the sources' SHA-256 (sha256sum's format), one input.

    One input file per job instead of its few dozen sources: Snakemake stats every input
    of every ready job at each scheduling round. Rewritten (atomically) only when its
    text changes, so its mtime moves, and the jobs that read it rerun, exactly when one
    of the sources changes or the step imports another (touching a file reruns nothing).
    """
    text = "".join(f"{_sha256(rel)}  src/quatspline/{rel}\n" for rel in sorted(rel_files))
    path = Path(RESULTS) / "code" / f"{name}.sha256"
    if not path.is_file() or path.read_text() != text:
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_name(f".{path.name}.{os.getpid()}")
        tmp.write_text(text)
        os.replace(tmp, path)
    return str(path)


CORE = ["__init__.py", "errors.py", "metrics.py", "rotations/*.py", "basis/*.py", "fit/*.py",
        "spline.py", "continuity.py", "spline_file.py"]


def bench(rule, *wildcards):
    """The rule's Snakemake benchmark file: RESULTS/benchmarks/rules/RULE/w1=..,w2=...tsv."""
    name = ",".join(f"{w}={{{w}}}" for w in wildcards) or "job"
    return f"{RESULTS}/benchmarks/rules/{rule}/{name}.tsv"


def case_table(name):
    return f"{RESULTS}/fits/{{geometry}}/n{{n}}/{name}.csv"


def datapoints(geometry, samplings=SAMPLINGS, ns=NS):
    return [f"{RESULTS}/datapoints/{geometry}/{s}_n{n}.csv" for s in samplings for n in ns]


def paper_sampling():
    return "uniform" if config["paper_method"]["variant"] == "uniform-travel" else "constant-angle"


def all_outputs():
    out = [f"{RESULTS}/summary.csv", f"{RESULTS}/report.md", f"{RESULTS}/claims.csv",
           f"{RESULTS}/environment.json", f"{RESULTS}/config.yaml"]
    out += [f"{RESULTS}/truth/{g}.csv" for g in GEOMETRIES]
    out += [f"{RESULTS}/figures/{g}/{f}.{e}" for g in GEOMETRIES for f in FIGURES
            for e in FIGURE_FILES]
    out += [f"{RESULTS}/figures/{f}.{e}" for f in FIGURES + ["geometries"] for e in FIGURE_FILES]
    out += [f"{RESULTS}/rerun/{g}_n{n}.rrd" for g in GEOMETRIES for n in NS]
    out += [f"{RESULTS}/figures/{g}/corner.{e}" for g in GEOMETRIES for e in FIGURE_FILES]
    out += [f"{RESULTS}/report/landing.rst"]
    out += [f"{RESULTS}/report/tables/{t}.html" for t in REPORT_TABLES]
    out += STUDY_OUTPUTS
    out += [f"{RESULTS}/truth_check.csv"]
    out += DESIGN_OUTPUTS
    out += table_outputs()
    out += MAP_OUTPUTS
    out += DYNAMICS_OUTPUTS
    return out + [f"{RESULTS}/benchmarks/rules.csv"]


STUDY_OUTPUTS = [
    f"{RESULTS}/convergence.csv",
    f"{RESULTS}/convergence_orders.csv",
    f"{RESULTS}/robustness.csv",
    f"{RESULTS}/solver_study.csv",
] + [f"{RESULTS}/figures/{f}.{e}" for f in ("convergence", "robustness") for e in FIGURE_FILES]

MAP_OUTPUTS = (
    [f"{RESULTS}/maps/{g}/{f}.csv" for g in MAP_GEOMETRIES for f in ("truth", "truth_check")]
    + [f"{RESULTS}/maps/{g}/{grid}/{t}.csv" for g in MAP_GEOMETRIES for grid in MAP_GRIDS
       for t in MAP_TABLES]
    + [f"{RESULTS}/maps/summary.csv"]
    + [f"{RESULTS}/figures/map_convergence.{e}" for e in FIGURE_FILES]
    # Per geometry in figures/maps/: their data (every truth sample) are not baselines.
    + [f"{RESULTS}/figures/maps/{k}_{g}.{e}" for g in MAP_GEOMETRIES
       for k in ("map_error", "bump_steer") for e in FIGURE_FILES]
    + [f"{RESULTS}/rerun/maps/{g}.rrd" for g in MAP_GEOMETRIES]
    + ([f"{RESULTS}/maps/{g}/design.csv" for g in MAP_GEOMETRIES]
       + [f"{RESULTS}/figures/map_design.{e}" for e in FIGURE_FILES]
       if MAPS.get("tolerances") else [])
)

# Look-up table design (workflow/rules/design.smk), when the config has a `design:` block.
DESIGN_OUTPUTS = (
    [f"{RESULTS}/design/{g}{s}.csv" for g in GEOMETRIES for s in ("", "_tables", "_errors")]
    + [f"{RESULTS}/rerun/design/{g}.rrd" for g in GEOMETRIES]
    + [f"{RESULTS}/figures/{f}.{e}" for f in ("design_points_vs_tolerance", "design_errors")
       for e in FIGURE_FILES]
    if config.get("design")
    else []
)

# The HTML report (`snakemake --report`): one category per geometry, one subcategory per kind
# of figure; a figure not listed here goes to "Other figures" under its file name.
FIGURE_KINDS = {
    "corner": ("The corner", "hardpoints of the geometry file"),
    "fig2_spacing": ("The paper's figures", "Fig. 2: spacing of the data points"),
    "fig3_error": ("The paper's figures", "Fig. 3: interpolation error"),
    "fig4_error_zoom": ("The paper's figures", "Fig. 4: error zoomed to the interior"),
    "boundary_conditions": ("End conditions and knots", "end conditions"),
    "knots": ("End conditions and knots", "knot vectors"),
    "solver_convergence": ("Solvers", "fixed point vs Newton"),
    "peers": ("Peer methods", "the paper's method beside the peers"),
}
# Tables shown as pages in the report's "Tables" category: name in RESULTS -> title.
REPORT_TABLES = {
    "claims": "The paper's claims: measured values and verdicts",
    "summary": "Every fit of the grid",
    "solver_study": "Solver study: fixed point vs Newton",
    "convergence_orders": "Convergence orders",
    "robustness": "Solver robustness, per case",
}
if DYNAMICS_CASES:
    REPORT_TABLES["dynamics/speedup"] = "What the table buys: trajectory errors and speed-ups"
# The landing page's headline figures (RESULTS/figures/), captions from workflow/report/.
HEADLINE_FIGURES = ["fig3_error", "fig4_error_zoom", "peers", "geometries"] + (
    ["design_points_vs_tolerance"] if config.get("design") else []
) + (["map_convergence"] if MAP_GEOMETRIES else []) + (
    ["dynamics/cost"] if DYNAMICS_CASES else []  # what the table buys
)


def geometry_category(wildcards):
    label = geometry_label(config, wildcards.geometry)
    return f"{label}: the paper's stand-in" if wildcards.geometry == PAPER_GEOMETRY else label


def figure_report(path, figure):
    """``path`` (a PNG of geometry {geometry}) marked for the report with its kind and caption."""
    kind, title = FIGURE_KINDS.get(figure, ("Other figures", figure))
    return report(path, category=geometry_category, subcategory=kind,
                  caption=f"../report/{figure}.rst", labels={"figure": title})


def study_report(path, subcategory, title, caption):
    return report(path, category="Studies", subcategory=subcategory, caption=caption,
                  labels={"figure": title})


def table_intro(table):
    """The caption text of a table page: workflow/report/{table}.rst, if there is one."""
    path = Path(workflow.basedir) / "workflow" / "report" / f"{table}.rst"
    return " ".join(path.read_text().split()) if path.is_file() else ""

# Users' look-up tables (config key `tables`; rules in tables.smk).
TABLES = {t["name"]: t for t in config.get("tables") or []}
TRUTH_TABLES = [name for name, t in TABLES.items() if t.get("truth")]
TABLE_NAMES = "|".join(TABLES) or "(?!)"  # "(?!)" never matches: no tables
TRUTH_TABLE_NAMES = "|".join(TRUTH_TABLES) or "(?!)"
TABLE_CASE_TABLES = ["summary", "errors", "controls", "diagnostics", "check"]
TABLE_FIGURES = ["check", "solver_convergence"]
TABLE_ERROR_FIGURES = ["fig3_error", "boundary_conditions", "knots"] + (
    ["peers"] if config["peers"] else []
)


def table_outputs():
    if not TABLES:
        return []
    out = [f"{RESULTS}/tables.csv"]
    out += [f"{RESULTS}/tables/{t}/{k}.csv" for t in TABLES for k in TABLE_CASE_TABLES]
    out += [f"{RESULTS}/figures/tables/{t}/{f}.{e}" for t in TABLES for f in TABLE_FIGURES
            for e in FIGURE_FILES]
    out += [f"{RESULTS}/figures/tables/{t}/{f}.{e}" for t in TRUTH_TABLES
            for f in TABLE_ERROR_FIGURES for e in FIGURE_FILES]
    return out


# The report's own jobs run after the cost table and cannot be in it.
REPORT_RULES = ["report", "report_tables", "report_landing", "readme", "rule_costs",
                "run_benchmarks", "benchmarks"]
RULE_COSTS = f"{RESULTS}/benchmarks/rules.csv"


def costed_outputs():
    """Every output of the study but the report's: the jobs whose costs the table sums."""
    report_only = {f"{RESULTS}/report.md", f"{RESULTS}/claims.csv", f"{RESULTS}/report/landing.rst"}
    report_only |= {f"{RESULTS}/report/tables/{t}.html" for t in REPORT_TABLES} | {RULE_COSTS}
    return [p for p in all_outputs() if p not in report_only]


def costed_jobs():
    """``rule/stem`` of the benchmark file of every job that makes a costed output or a fit.

    What rules.csv keeps: a reused results/ also holds the files of jobs a config change
    dropped. The fits are intermediate (summary.csv gathers them): listed here by name.
    Mapped to each job's log ("" for a rule without one), whose last line has its CPU time.
    """
    paths = costed_outputs() + [f"{RESULTS}/fits/{g}/n{NS[0]}/summary.csv" for g in GEOMETRIES]
    rules = [r for r in workflow.rules if r.benchmark is not None and r.name not in REPORT_RULES]
    jobs = {}
    for path in paths:
        for r in rules:
            if r.is_producer(path):
                wildcards = r.get_wildcards(path)
                stem = Path(r.benchmark.apply_wildcards(wildcards)).stem
                log = r.log[0].apply_wildcards(wildcards) if r.log else ""
                jobs[f"{r.name}/{stem}"] = str(log)
    return dict(sorted(jobs.items()))
