"""The dynamics study ("What the table buys") in the pipeline: the config check, one tiny job
and its summary, figures and report table."""

import pandas as pd
import pytest
import yaml
from conftest import REPO, make_workdir, snakemake

from quatspline.study.config import apply_defaults, check_config, check_schema

pytestmark = pytest.mark.pipeline

SCHEMA = REPO / "workflow" / "schemas" / "config.schema.yaml"
DEFAULT = yaml.safe_load((REPO / "configs" / "config.yaml").read_text())
# One geometry, the bump's first 20 ms (the wheel starts to rise), a 13-point table and
# Exudyn at two arm masses: the whole chain in ~15 s.
TINY = {
    **DEFAULT["dynamics"],
    "geometries": ["hmmwv_front"],
    "roads": ["bump"],
    "durations_s": {"bump": 0.03},
    "tables": [{"name": "paper-n13", "points": "constant-angle", "n": 13, "boundary": "paper"}],
}
SUMMARY = ["geometry", "road", "kinematics", "max_travel_err_mm", "max_angle_err_rad",
           "max_spring_force_err_N", "seconds_per_simulated_second", "note"]  # fmt: skip


def _config(**dynamics):
    cfg = yaml.safe_load((REPO / "configs" / "config.yaml").read_text())
    cfg["dynamics"].update(dynamics)
    return cfg


@pytest.mark.parametrize(
    "edit,message",
    [
        ({"foo": 1}, "config key 'dynamics.foo' is unknown; allowed keys: dt_s, durations_s,"),
        ({"durations_s": {"bump": -0.2}}, "config key 'dynamics.durations_s.bump': -0.2 is"),
        ({"roads": ["cobbles"]}, "config key 'dynamics.roads[0]': 'cobbles' is not one of"),
        ({"tables": [{"name": "t", "points": "design", "boundary": "natural", "n": 3}]},
         "config key 'dynamics.tables[0].n': 3 is less than the minimum of 4"),
    ],
)  # fmt: skip
def test_a_bad_dynamics_key_is_one_line_naming_it(edit, message):
    with pytest.raises(ValueError) as err:
        check_schema(_config(**edit), SCHEMA)
    text = str(err.value)
    assert text.startswith(message), text
    assert len(text.splitlines()) == 1 and len(text) < 400


@pytest.mark.parametrize(
    "edit,message",
    [
        ({"geometries": ["nope"]}, "config key 'dynamics.geometries': 'nope' has no parameter"),
        ({"durations_s": {"bump": 0.2}}, "config key 'dynamics.durations_s': no value for road "
         "'sweep'"),
        ({"exudyn_dt_s": 3e-4}, "config key 'dynamics.exudyn_dt_s': 0.0003 s does not divide"),
        ({"tables": [{"name": "a", "points": "constant-angle", "boundary": "paper"}]},
         "config key 'dynamics.tables[0]' (a): points 'constant-angle' needs n"),
        ({"tables": [{"name": "a", "points": "design", "strategy": "uniform",
                      "boundary": "natural"}]},
         "config key 'dynamics.tables[0]' (a): the design study (config key 'design') has no "
         "uniform table with boundary 'natural'"),
    ],
)  # fmt: skip
def test_a_dynamics_block_that_cannot_run_is_named(edit, message):
    cfg = _config(**edit)
    check_schema(cfg, SCHEMA)
    apply_defaults(cfg)
    with pytest.raises(ValueError) as err:
        check_config(cfg, REPO)
    assert str(err.value).startswith(message), str(err.value)
    assert len(str(err.value).splitlines()) == 1


def test_without_dynamics_jobs_the_tables_need_no_design():
    # tests/slurm/small.yaml: no dynamics geometries, and a design grid without the default's
    # clamped equidistributed table
    cfg = _config(geometries=[])
    cfg["design"]["boundaries"] = ["paper", "not-a-knot"]
    check_schema(cfg, SCHEMA)
    apply_defaults(cfg)
    check_config(cfg, REPO)
    cfg["dynamics"]["geometries"] = ["hmmwv_front"]
    with pytest.raises(ValueError, match=r"dynamics.tables\[1\]' \(design-1e-7\): the design"):
        check_config(cfg, REPO)


def test_without_the_key_every_geometry_with_parameters_runs():
    cfg = _config()
    assert cfg["dynamics"]["geometries"] == ["hmmwv_front", "bmw_e90_front"]
    del cfg["dynamics"]["geometries"]
    apply_defaults(cfg)
    assert cfg["dynamics"]["geometries"] == ["hmmwv_front", "sedan", "generic", "bmw_e90_front"]
    one = {**_config(), "geometries": ["hmmwv_front", "mycar"]}
    del one["dynamics"]["geometries"]
    apply_defaults(one)
    assert one["dynamics"]["geometries"] == ["hmmwv_front"]  # mycar has no parameter file


def test_a_geometry_outside_the_grid_is_skipped(tmp_path):
    # `--config geometries=[sedan]` runs the rest of the study without the dynamics jobs.
    work = make_workdir(tmp_path, geometries=["sedan"], run="one")
    proc = snakemake("--cores", "1", "-n", cwd=work)
    assert "rule dynamics:" not in proc.stdout and "results/one/summary.csv" in proc.stdout


def test_an_invalid_block_stops_before_any_job(tmp_path):
    work = make_workdir(tmp_path, dynamics={**TINY, "roads": ["cobbles"]})
    proc = snakemake("--cores", "1", "-n", cwd=work, check=False)
    assert proc.returncode != 0
    lines = [x for x in (proc.stdout + proc.stderr).splitlines() if "dynamics.roads" in x]
    assert lines and "config key 'dynamics.roads[0]': 'cobbles' is not one of" in lines[0]
    assert not (work / "results").exists()


def test_a_tiny_dynamics_run(tmp_path):
    work = make_workdir(tmp_path, dynamics=TINY, run="tiny")
    snakemake("--cores", "2", "results/tiny/dynamics/summary.csv", cwd=work)
    res = work / "results" / "tiny"
    s = pd.read_csv(res / "dynamics" / "summary.csv")
    assert list(s.columns) == SUMMARY
    kinds = ["exact", "table:paper-n13"] + (["exudyn"] if len(s) == 3 else [])
    assert list(s.kinematics) == kinds and set(s.geometry) == {"hmmwv_front"}
    exact, table = s.iloc[0], s.iloc[1]
    assert (exact[SUMMARY[3:6]] == 0).all()
    assert 0 < table.max_travel_err_mm < 1e-2 and 0 < table.max_angle_err_rad < 1e-5
    assert (s.seconds_per_simulated_second > 0).all()
    assert "effect moves" in table.note  # the step-halving check
    if "exudyn" in kinds:
        assert "massless limit" in s.note.iloc[2]
    series = pd.read_csv(res / "dynamics" / "hmmwv_front" / "bump.csv")
    assert list(series.columns[:4]) == ["kinematics", "time_s", "travel_mm", "wc_x_mm"]
    assert {"qx", "qy", "qz", "qw", "spring_force_N", "tyre_force_N"} <= set(series.columns)
    assert (series.groupby("kinematics", sort=False).size() == 151).all()  # 0.03 s / 2e-4 s
    assert series.travel_mm.max() > 1.0  # the bump has started
    fig = res / "figures" / "dynamics"
    for stem in ("response_hmmwv_front_bump", "error_hmmwv_front_bump", "cost"):
        for ext in ("png", "pdf", "csv"):
            assert (fig / f"{stem}.{ext}").stat().st_size > 0, (stem, ext)
    err = pd.read_csv(fig / "error_hmmwv_front_bump.csv")
    assert list(err.columns) == ["kinematics", "time_s", "travel_err_mm", "angle_err_rad",
                                 "spring_force_err_N"]  # fmt: skip
    worst = err.groupby("kinematics").travel_err_mm.max()
    assert worst["table:paper-n13"] == pytest.approx(table.max_travel_err_mm, rel=1e-12)
    cost = pd.read_csv(fig / "cost.csv")
    assert list(cost.kinematics) == kinds
    speed = pd.read_csv(res / "dynamics" / "speedup.csv")
    assert speed.speed_up_over_exact.iloc[0] == 1.0
