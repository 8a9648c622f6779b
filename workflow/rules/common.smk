# Shared names and helpers of the workflow (no rules here).
from pathlib import Path

from quatspline.study.config import geometry_path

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
        "metrics.py", "errors.py", "continuity.py"]


def case_table(name):
    return f"{RESULTS}/fits/{{geometry}}/n{{n}}/{name}.csv"


def datapoints(geometry, samplings=SAMPLINGS, ns=NS):
    return [f"{RESULTS}/datapoints/{geometry}/{s}_n{n}.csv" for s in samplings for n in ns]


def paper_sampling():
    return "uniform" if config["paper_method"]["variant"] == "uniform-travel" else "constant-angle"


def all_outputs():
    out = [f"{RESULTS}/summary.csv", f"{RESULTS}/report.md", f"{RESULTS}/claims.csv",
           f"{RESULTS}/environment.json"]
    out += [f"{RESULTS}/truth/{g}.csv" for g in GEOMETRIES]
    out += [f"{RESULTS}/figures/{g}/{f}.{e}" for g in GEOMETRIES for f in FIGURES
            for e in FIGURE_FILES]
    out += [f"{RESULTS}/figures/{f}.{e}" for f in FIGURES + ["geometries"] for e in FIGURE_FILES]
    out += [f"{RESULTS}/rerun/{g}_n{n}.rrd" for g in GEOMETRIES for n in NS]
    out += STUDY_OUTPUTS
    out += table_outputs()
    return out


STUDY_OUTPUTS = [
    f"{RESULTS}/convergence.csv",
    f"{RESULTS}/convergence_orders.csv",
    f"{RESULTS}/robustness.csv",
    f"{RESULTS}/solver_study.csv",
] + [f"{RESULTS}/figures/{f}.{e}" for f in ("convergence", "robustness") for e in FIGURE_FILES]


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
TABLE_CODE = lib(*CORE, "tables.py", "pose.py", "accuracy.py", "study/user_tables.py",
                 "study/case.py", "study/variants.py", "study/errors.py", "study/peers.py",
                 "study/methods.py", "study/wheel_centre.py")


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
