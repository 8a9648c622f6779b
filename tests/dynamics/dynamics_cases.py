"""Shared objects of the dynamics tests (a uniquely named helper, not a conftest)."""

import functools
from pathlib import Path

import numpy as np

from quatspline.dynamics import CornerDynamics, ExactKinematics, TableKinematics, load_parameters
from quatspline.pose import PoseSpline

REPO = Path(__file__).resolve().parents[2]
GEOMETRIES = ("hmmwv_front", "bmw_e90_front")


@functools.cache
def parameters(geometry):
    return load_parameters(REPO / "configs" / "dynamics" / f"{geometry}.yaml")


@functools.cache
def exact(geometry):
    return ExactKinematics(parameters(geometry).model())


@functools.cache
def table(geometry, n=33, lo=-100.0, hi=100.0):
    """A pose spline through ``n`` exact poses, uniform in travel on ``[lo, hi]`` mm."""
    model = exact(geometry).model
    s = np.linspace(lo, hi, n)
    pose = model.pose(s)
    return TableKinematics(PoseSpline(s, pose.rotation, pose.wheel_center), f"uniform-n{n}")


def corner(geometry, source=None, **kw):
    """The corner with ``source`` (default exact), the exact source's spring free length."""
    p = parameters(geometry)
    free = CornerDynamics(p, exact(geometry)).free_length
    return CornerDynamics(p, exact(geometry) if source is None else source, free, **kw)
