from pathlib import Path

import pytest
import yaml

from quatspline.study.config import (
    apply_defaults,
    check_run,
    check_schema,
    coerce_config,
    config_differences,
    geometry_label,
)

REPO = Path(__file__).resolve().parents[2]
SCHEMA = REPO / "workflow" / "schemas" / "config.schema.yaml"


@pytest.fixture
def config():
    return yaml.safe_load((REPO / "configs" / "config.yaml").read_text())


def test_command_line_strings_become_the_numbers_the_schema_wants(config):
    # snakemake --config n_points=[33] travel_range=[-50,50.5] passes strings
    config.update(n_points=["33", "49"], travel_range=["-50", "50.5"], truth_samples="120")
    config["robustness"]["steps_deg"] = ["5", "17.5"]
    coerce_config(config, SCHEMA)
    assert config["n_points"] == [33, 49] and all(type(n) is int for n in config["n_points"])
    assert config["travel_range"] == [-50, 50.5] and config["truth_samples"] == 120
    assert config["robustness"]["steps_deg"] == [5, 17.5]
    check_schema(config, SCHEMA)
    with pytest.raises(ValueError, match=r"config key 'n_points\[0\]': '3.5' is not an integer"):
        coerce_config({**config, "n_points": ["3.5"]}, SCHEMA)


@pytest.mark.parametrize("spelled,value", [("true", True), ("False", False), (" TRUE ", True)])
def test_command_line_booleans_become_booleans(config, spelled, value):
    # snakemake --config compiled_solves=true passes the string 'true'
    config["compiled_solves"] = spelled
    coerce_config(config, SCHEMA)
    assert config["compiled_solves"] is value
    check_schema(config, SCHEMA)


def test_a_boolean_key_refuses_other_strings(config):
    with pytest.raises(ValueError, match=r"config key 'compiled_solves': 'yes please' is not a b"):
        coerce_config({**config, "compiled_solves": "yes please"}, SCHEMA)


@pytest.mark.parametrize(
    "edit,message",
    [
        ({"foo": 1}, "config key 'foo' is unknown; allowed keys: benchmarks, boundaries, claims,"),
        (
            {"boundaries": ["paper", "periodic"]},
            "config key 'boundaries[1]': 'periodic' is not one of ['paper', 'natural', "
            "'clamped', 'not-a-knot']",
        ),
        ({"n_points": [1]}, "config key 'n_points[0]': 1 is less than the minimum of 2"),
        (
            {"paper_method": {"variant": "nonuniform", "boundary": "paper", "solver": "x"}},
            "config key 'paper_method.solver': 'x' is not one of",
        ),
    ],
)
def test_a_config_error_is_one_short_line_naming_the_key(config, edit, message):
    config.update(edit)
    with pytest.raises(ValueError) as err:
        check_schema(config, SCHEMA)
    text = str(err.value)
    assert text.startswith(message), text
    assert len(text.splitlines()) == 1 and len(text) < 400  # not the whole schema


def test_one_setting_runs_one_geometry(config):
    config["geometries"] = ["sedan"]
    apply_defaults(config)
    assert config["paper_geometry"] == "sedan" and config["convergence"]["geometry"] == "sedan"
    explicit = {
        "geometries": ["sedan", "generic"],
        "paper_geometry": "generic",
        "convergence": {"geometry": "sedan"},
    }
    apply_defaults(explicit)
    assert explicit["paper_geometry"] == "generic"
    assert explicit["convergence"]["geometry"] == "sedan"


def test_a_differing_config_needs_a_run_name(config):
    default = {**config, "convergence": dict(config["convergence"])}
    apply_defaults(default)
    changed = {
        **default,
        "n_points": [33],
        "convergence": {**default["convergence"], "samples": 10},
    }
    assert config_differences(changed, default) == {"convergence.samples": 10, "n_points": [33]}
    with pytest.raises(
        ValueError,
        match=r"config keys convergence.samples, n_points differ .*"
        r"--config run=NAME",
    ):
        check_run(changed, default)
    assert check_run({**changed, "run": "small"}, default) == {
        "convergence.samples": 10,
        "n_points": [33],
    }
    assert check_run(default, default) == {}


def test_geometry_labels(config):
    assert geometry_label(config, "hmmwv_front") == "HMMWV front (Chrono)"
    assert geometry_label(config, "no_such_file") == "no_such_file"
