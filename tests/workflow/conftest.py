import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

REPO = Path(__file__).resolve().parents[2]


def snakemake(*args, cwd, check=True, snakefile=REPO / "Snakefile"):
    """Run the Snakefile (the repository's by default) in ``cwd``; returns the CompletedProcess."""
    cmd = [sys.executable, "-m", "snakemake", "-s", str(snakefile), "-d", str(cwd), *args]
    proc = subprocess.run(cmd, capture_output=True, text=True, cwd=cwd)
    if check and proc.returncode != 0:
        raise AssertionError(
            f"{' '.join(cmd)} failed:\n{proc.stdout[-3000:]}\n{proc.stderr[-3000:]}"
        )
    return proc


def make_workdir(tmp: Path, **overrides) -> Path:
    """A working directory with the configs and claims, and a config with overrides."""
    shutil.copytree(REPO / "configs", tmp / "configs")
    shutil.copytree(REPO / "paper", tmp / "paper")
    cfg = yaml.safe_load((REPO / "configs" / "config.yaml").read_text())
    cfg.update(overrides)
    (tmp / "configs" / "config.yaml").write_text(yaml.safe_dump(cfg, sort_keys=False))
    return tmp


SMALL = dict(
    geometries=["hmmwv_front", "sedan"],
    n_points=[13, 33],
    truth_samples=120,
    convergence={"geometry": "hmmwv_front", "n_points": [9, 17, 33], "samples": 400},
    robustness={"steps_deg": [10, 170], "spacing_ratios": [1, 10], "n": 8, "seeds": [0]},
    design={
        "tolerances": [1e-5, 1e-7],
        "strategies": ["constant-angle", "equidistributed"],
        "boundaries": ["paper", "clamped"],
        "skip": [],
        "figure_tol": 1e-7,
        "max_n": 2000,
        "error_samples": 200,
    },
    maps={
        "geometries": ["hmmwv_front"],
        "travel_range": [-80.0, 80.0],
        "rack_range": [-60.0, 60.0],
        "truth_grid": [41, 25],
        "grids": [[9, 5]],
        "placements": {"travel": "uniform", "rack": "uniform"},
        "boundaries": [["not-a-knot", "not-a-knot"], ["paper", "paper"]],
        "peers": ["bilinear-slerp", "bicubic-quat", "bicubic-rotvec", "nested-rotationspline"],
        "tolerances": [],
    },
    # No dynamics study: its wall times (the cost figure, the report's speed-ups) would break
    # the byte-identity of two runs; tests/workflow/test_dynamics_pipeline.py runs a tiny one.
    dynamics={
        **yaml.safe_load((REPO / "configs" / "config.yaml").read_text())["dynamics"],
        "geometries": [],
    },
)


@pytest.fixture(scope="session")
def small_run(tmp_path_factory):
    """The workflow run once on a small grid (two geometries, n = 13 and 33)."""
    work = make_workdir(tmp_path_factory.mktemp("small"), **SMALL)
    snakemake("--cores", "2", cwd=work)
    return work
