"""Dynamics of a corner on a fixed chassis, driven by exact or tabulated kinematics.

A one-degree-of-freedom quarter-car rig: the wheel travel ``s`` (mm) is the
coordinate, the upright and wheel one rigid body on massless links, a
coil-over spring and damper, a unilateral linear tyre spring on a road
profile, integrated by classical RK4 with a fixed step.

Modules: :mod:`.parameters` (YAML per geometry in ``configs/dynamics/``, SI
inside), :mod:`.sources` (the kinematics behind one interface: exact, its
vectorised reference, and a table's :class:`~quatspline.pose.PoseSpline`),
:mod:`.corner` (mass, its derivative and the generalised forces: Lagrange's
equation), :mod:`.roads` (the half-sine bump and the swept sine) and
:mod:`.simulate` (RK4, the per-run outputs, step halving and the errors
between runs).

>>> from quatspline.dynamics import load_parameters, ExactKinematics, CornerDynamics
>>> from quatspline.dynamics import ROADS, simulate
>>> p = load_parameters("configs/dynamics/hmmwv_front.yaml")  # doctest: +SKIP
>>> corner = CornerDynamics(p, ExactKinematics(p.model()))  # doctest: +SKIP
>>> run = simulate(corner, ROADS["bump"], duration=0.3, dt=1e-4)  # doctest: +SKIP
"""

from quatspline.dynamics.corner import CornerDynamics
from quatspline.dynamics.parameters import (
    CornerParameters,
    load_parameters,
    parameters_from_mapping,
)
from quatspline.dynamics.roads import ROADS, HalfSineBump, SweptSine
from quatspline.dynamics.simulate import Run, compare, effect_halving, simulate, step_halving
from quatspline.dynamics.sources import ExactKinematics, ReferenceKinematics, TableKinematics

__all__ = [
    "ROADS",
    "CornerDynamics",
    "CornerParameters",
    "ExactKinematics",
    "HalfSineBump",
    "ReferenceKinematics",
    "Run",
    "SweptSine",
    "TableKinematics",
    "compare",
    "effect_halving",
    "load_parameters",
    "parameters_from_mapping",
    "simulate",
    "step_halving",
]
