"""Which geometries the maps study runs on: the config's `maps.geometries`, those not in
`geometries` skipped (as the dynamics study's), an unknown name stopped before any job."""

import pytest
import yaml
from conftest import REPO, make_workdir, snakemake

from quatspline.study.config import apply_defaults, check_config, check_schema

pytestmark = pytest.mark.pipeline

SCHEMA = REPO / "workflow" / "schemas" / "config.schema.yaml"


def _config(**top):
    cfg = yaml.safe_load((REPO / "configs" / "config.yaml").read_text())
    cfg.update(top)
    check_schema(cfg, SCHEMA)
    apply_defaults(cfg)
    return cfg


def test_the_default_runs_two_corners_and_the_overlay_all_four():
    assert _config()["maps"]["geometries"] == ["hmmwv_front", "bmw_e90_front"]
    full = yaml.safe_load((REPO / "configs/runs/maps-full.yaml").read_text())
    cfg = _config(maps=full["maps"])  # the overlay replaces the block whole
    assert cfg["maps"]["geometries"] == cfg["geometries"]
    assert len(cfg["geometries"]) == 4


def test_a_map_geometry_outside_geometries_is_skipped_but_an_unknown_one_stops():
    cfg = _config(geometries=["sedan"], paper_geometry="sedan")
    check_config(cfg, REPO)  # hmmwv_front and bmw_e90_front: not in `geometries`, skipped
    cfg["maps"]["geometries"] = ["sedan", "nope"]
    with pytest.raises(ValueError) as err:
        check_config(cfg, REPO)
    assert str(err.value).startswith(
        "config key 'maps.geometries': 'nope' is neither one of 'geometries' ['sedan'] nor a "
        "geometry file"
    )
    assert len(str(err.value).splitlines()) == 1


def test_only_the_map_geometries_in_geometries_get_jobs(tmp_path):
    work = make_workdir(tmp_path, geometries=["hmmwv_front", "sedan"], run="two")
    proc = snakemake("--cores", "1", "-n", cwd=work)
    out = proc.stdout
    assert "results/two/maps/hmmwv_front/33x17/summary.csv" in out
    assert "results/two/maps/sedan/" not in out and "bmw_e90_front" not in out
    alone = make_workdir(tmp_path / "one", geometries=["sedan"], run="one")
    proc = snakemake("--cores", "1", "-n", cwd=alone)
    assert "rule map_fit:" not in proc.stdout and "results/one/summary.csv" in proc.stdout


def test_a_cluster_jobs_own_process_does_not_check_again():
    # The Snakefile passes check=not workflow.remote_exec: the main process checked the config.
    from quatspline.study.config import prepare_config

    def bad():
        cfg = yaml.safe_load((REPO / "configs" / "config.yaml").read_text())
        cfg["run"] = "x"
        cfg["maps"]["geometries"] = ["hmmwv_front", "nope"]
        return cfg

    default = REPO / "configs" / "config.yaml"
    with pytest.raises(ValueError, match="'nope' is neither one of 'geometries'"):
        prepare_config(bad(), SCHEMA, default)
    assert "maps.geometries" in prepare_config(bad(), SCHEMA, default, check=False)
