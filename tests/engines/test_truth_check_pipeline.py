"""The pipeline's truth check end to end: passed with exudyn, skipped without, a failure stops."""

import shutil
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest
import yaml

pytestmark = pytest.mark.pipeline
REPO = Path(__file__).resolve().parents[2]
GRID = dict(geometries=["hmmwv_front", "bmw_e90_front"], n_points=[9], truth_samples=40)


def _run(tmp: Path, env_extra=None, **overrides):
    shutil.copytree(REPO / "configs", tmp / "configs")
    shutil.copytree(REPO / "paper", tmp / "paper")
    cfg = yaml.safe_load((REPO / "configs" / "config.yaml").read_text())
    cfg.update(GRID, convergence={**cfg["convergence"], "geometry": "hmmwv_front"}, **overrides)
    (tmp / "configs" / "config.yaml").write_text(yaml.safe_dump(cfg, sort_keys=False))
    env = None
    if env_extra:
        import os

        env = {**os.environ, **env_extra}
    cmd = [sys.executable, "-m", "snakemake", "-s", str(REPO / "Snakefile"), "-d", str(tmp)]
    cmd += ["--cores", "1", "results/truth_check.csv"]
    return subprocess.run(cmd, capture_output=True, text=True, cwd=tmp, env=env)


def test_pipeline_with_exudyn(tmp_path):
    pytest.importorskip("exudyn")
    proc = _run(tmp_path)
    assert proc.returncode == 0, proc.stderr[-3000:]
    table = pd.read_csv(tmp_path / "results" / "truth_check.csv")
    assert list(table.geometry) == GRID["geometries"]
    assert (table.status == "passed").all() and (table.travels_checked == 40).all()
    assert table.max_angle_diff_rad.max() <= 1e-12
    assert table.max_wheel_center_diff_mm.max() <= 1e-9
    assert not (tmp_path / "solution").exists()


def test_pipeline_without_exudyn(tmp_path):
    # a package named exudyn first on the path whose import fails, as without the extra
    fake = tmp_path / "no_exudyn" / "exudyn"
    fake.mkdir(parents=True)
    (fake / "__init__.py").write_text("raise ImportError('exudyn hidden for the test')\n")
    work = tmp_path / "work"
    work.mkdir()
    proc = _run(work, {"PYTHONPATH": str(fake.parent)})
    assert proc.returncode == 0, proc.stderr[-3000:]
    table = pd.read_csv(work / "results" / "truth_check.csv")
    assert list(table.status) == ["skipped", "skipped"]
    assert (table.travels_checked == 0).all() and table.max_angle_diff_rad.isna().all()


def test_failed_check_stops_the_pipeline(tmp_path):
    pytest.importorskip("exudyn")
    # a target no double-precision engine meets: the round-off differences fail it
    proc = _run(tmp_path, truth_check={"angle_tol_rad": 1e-30, "wheel_center_tol_mm": 1e-30})
    assert proc.returncode != 0
    assert not (tmp_path / "results" / "truth_check.csv").exists()
    logs = "".join(p.read_text() for p in (tmp_path / "logs" / "reference").glob("*.log"))
    assert "TruthCheckError" in logs and "disagree" in logs and "max angle difference" in logs
