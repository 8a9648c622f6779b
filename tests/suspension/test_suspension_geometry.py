"""Geometry files: published numbers, units, source, and clear errors for bad input."""

import copy
from pathlib import Path

import numpy as np
import pytest
import yaml

from quatspline.suspension import HARDPOINTS, Geometry, load_geometry
from quatspline.suspension.geometry import geometry_from_mapping

CONFIG_DIR = Path(__file__).resolve().parents[2] / "configs" / "suspension"
GEOMETRIES = ("hmmwv_front", "sedan", "generic")


def _raw(name="hmmwv_front"):
    with (CONFIG_DIR / f"{name}.yaml").open() as fh:
        return yaml.safe_load(fh)


@pytest.mark.parametrize("name", GEOMETRIES)
def test_configs_load_with_source_and_units(name):
    g = load_geometry(CONFIG_DIR / f"{name}.yaml")
    assert g.name == name
    assert "Chrono" in g.source and "BSD-3" in g.source
    assert set(g.hardpoints) == set(HARDPOINTS)
    raw = _raw(name)
    scale = {"in": 25.4, "m": 1000.0}[raw["units"]]
    assert g.units_published == raw["units"]
    for k in HARDPOINTS:
        # conversion is one multiplication by an exact factor: bit-identical
        assert np.array_equal(g[k], np.array(raw["hardpoints"][k], dtype=float) * scale)
    np.testing.assert_array_equal(g.spin_axis, [0.0, 1.0, 0.0])


def test_hmmwv_numbers_as_published():
    # Chrono HMMWV_DoubleWishboneFront::getLocation, inches (spot checks of the issue text)
    raw = _raw()["hardpoints"]
    assert raw["wheel_center"] == [-1.59, 35.815, -1.035]
    assert raw["upper_arm_rear"] == [-10.5596, 18.8085, 7.6992]
    assert raw["tie_rod_outer"] == [-6.922, 32.327, -0.643]
    g = load_geometry(CONFIG_DIR / "hmmwv_front.yaml")
    np.testing.assert_allclose(g["wheel_center"], [-40.386, 909.701, -26.289], rtol=1e-15)


def test_geometry_is_read_only():
    g = load_geometry(CONFIG_DIR / "sedan.yaml")
    with pytest.raises(ValueError):
        g.hardpoints["wheel_center"][0] = 1.0
    g["wheel_center"][0] = 1.0  # a copy: the geometry is unchanged
    assert g.hardpoints["wheel_center"][0] == 0.0
    with pytest.raises(TypeError):
        g.hardpoints["wheel_center"] = np.zeros(3)


def _mutated(edit):
    data = copy.deepcopy(_raw())
    edit(data)
    return data


@pytest.mark.parametrize(
    ("edit", "match"),
    [
        (lambda d: d.pop("units"), r"missing required key\(s\) \['units'\]"),
        (lambda d: d.pop("source"), r"missing required key\(s\) \['source'\]"),
        (
            lambda d: d["hardpoints"].pop("tie_rod_inner"),
            r"missing hardpoint\(s\) \['tie_rod_inner'\]",
        ),
        (lambda d: d["hardpoints"].update(shock=[0, 0, 0]), r"unknown hardpoint\(s\) \['shock'\]"),
        (lambda d: d.update(units="furlong"), r"unknown units 'furlong'"),
        (lambda d: d.update(units=25.4), r"key 'units' must be a non-empty string"),
        (lambda d: d.update(name=""), r"key 'name' must be a non-empty string"),
        (lambda d: d.update(hardpoints=[1, 2, 3]), r"key 'hardpoints' must be a mapping"),
        (
            lambda d: d["hardpoints"].update(wheel_center=[1, 2]),
            r"hardpoint 'wheel_center' must be a list of 3",
        ),
        (
            lambda d: d["hardpoints"].update(wheel_center="1 2 3"),
            r"hardpoint 'wheel_center' must be a list of 3",
        ),
        (
            lambda d: d["hardpoints"].update(wheel_center=[1, "2", 3]),
            r"hardpoint 'wheel_center' must be a list of 3",
        ),
        (
            lambda d: d["hardpoints"].update(wheel_center=[1, True, 3]),
            r"hardpoint 'wheel_center' must be a list of 3",
        ),
        (
            lambda d: d.update(spin_axis=[0, 0, 0]),
            r"spin_axis must be 3 finite numbers, not all zero",
        ),
    ],
)
def test_bad_mapping_raises_named_value_error(edit, match):
    with pytest.raises(ValueError, match=match):
        geometry_from_mapping(_mutated(edit), origin="test.yaml")


def test_bad_files(tmp_path):
    p = tmp_path / "broken.yaml"
    p.write_text("name: [unclosed\n")
    with pytest.raises(ValueError, match=r"broken.yaml: not valid YAML"):
        load_geometry(p)
    p.write_text("- just\n- a list\n")
    with pytest.raises(ValueError, match=r"top level must be a mapping"):
        load_geometry(p)
    with pytest.raises(FileNotFoundError):
        load_geometry(tmp_path / "absent.yaml")


def test_non_finite_point_rejected():
    pts = {k: np.zeros(3) + i for i, k in enumerate(HARDPOINTS)}
    pts["upper_ball_joint"] = np.array([0.0, np.nan, 0.0])
    with pytest.raises(ValueError, match=r"hardpoint 'upper_ball_joint' must be 3 finite numbers"):
        Geometry(name="x", source="s", units_published="mm", hardpoints=pts)
