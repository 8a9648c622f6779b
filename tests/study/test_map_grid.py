"""The maps study's grids: uniform, or constant-angle in travel on the line rack = 0."""

from pathlib import Path

import numpy as np
import pytest

from quatspline import angle_between
from quatspline.study.studies.maps import grid_label, map_grid, method_label
from quatspline.suspension import load_model

REPO = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def model():
    return load_model(REPO / "configs/suspension/bmw_e90_front.yaml")


def test_constant_angle_travel_on_the_line_rack_zero(model):
    t, r = map_grid(model, 17, 9, {"travel": "constant-angle", "rack": "uniform"},
                    (-80, 80), (-60, 60))  # fmt: skip
    assert (t[0], t[-1]) == (-80, 80) and np.array_equal(r, np.linspace(-60, 60, 9))
    steps = angle_between(model.pose(t[:-1], 0.0).rotation, model.pose(t[1:], 0.0).rotation)
    assert np.ptp(steps) / steps.mean() < 1e-9
    assert np.ptp(np.diff(t)) > 1.0  # not uniform in travel: the angle is what is equal
    u, _ = map_grid(model, 17, 9, {"travel": "uniform", "rack": "uniform"}, (-80, 80), (-60, 60))
    assert np.array_equal(u, np.linspace(-80, 80, 17))


def test_labels():
    assert grid_label(33, 17) == "33x17"
    assert method_label("bilinear-slerp", "-") == "bilinear-slerp"
    assert method_label("quaternion-surface", "paper/paper") == "quaternion-surface paper/paper"
