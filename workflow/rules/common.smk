# Shared names and helpers of the workflow (no rules here).
from pathlib import Path

from quatspline.study.config import geometry_path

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


wildcard_constraints:
    geometry="|".join(GEOMETRIES),
    n=r"\d+",
    sampling="constant-angle|uniform",


def lib(*patterns):
    """Library sources a rule depends on (a code change reruns what it affects)."""
    files = set()
    for pattern in patterns:
        files.update(str(p) for p in Path("src/quatspline").glob(pattern))
    return sorted(files)


CORE = ["__init__.py", "_*.py", "basis.py", "boundary.py", "solvers.py", "spline.py",
        "metrics.py", "errors.py", "continuity.py", "spline_file.py"]


def case_table(name):
    return f"results/fits/{{geometry}}/n{{n}}/{name}.csv"


def datapoints(geometry, samplings=SAMPLINGS, ns=NS):
    return [f"results/datapoints/{geometry}/{s}_n{n}.csv" for s in samplings for n in ns]


def paper_sampling():
    return "uniform" if config["paper_method"]["variant"] == "uniform-travel" else "constant-angle"


def all_outputs():
    out = ["results/summary.csv", "results/report.md", "results/claims.csv",
           "results/environment.json"]
    out += [f"results/truth/{g}.csv" for g in GEOMETRIES]
    out += [f"results/figures/{g}/{f}.{e}" for g in GEOMETRIES for f in FIGURES
            for e in FIGURE_FILES]
    out += [f"results/figures/{f}.{e}" for f in FIGURES + ["geometries"] for e in FIGURE_FILES]
    out += [f"results/rerun/{g}_n{n}.rrd" for g in GEOMETRIES for n in NS]
    out += STUDY_OUTPUTS
    return out


STUDY_OUTPUTS = [
    "results/convergence.csv",
    "results/convergence_orders.csv",
    "results/robustness.csv",
    "results/solver_study.csv",
] + [f"results/figures/{f}.{e}" for f in ("convergence", "robustness") for e in FIGURE_FILES]
