"""Exudyn rebuild of a suspension corner: static pose solves at prescribed wheel travel.

The model is built from the same :class:`~quatspline.suspension.Geometry` as
the exact truth, in metres (Exudyn's units), and shares no code with it:

* ground; the upright a rigid body with its reference point at the design
  wheel centre (reference rotation: identity, so the node's rotation matrix is
  the upright rotation from the design pose);
* each arm a rigid body on a revolute joint to ground at its front pivot, axis
  rear -> front (``CreateRevoluteJoint``), with a spherical joint to the
  upright at its ball joint (``CreateSphericalJoint``);
* the tie rod a distance constraint between ``tie_rod_inner`` on ground and
  ``tie_rod_outer`` on the upright (``CreateDistanceConstraint``; a tie-rod
  *body* with two spherical joints would spin freely about its axis);
* MacPherson strut: the strut axis fixed in the upright passes through the
  chassis top mount, a generic joint between the upright and ground at
  ``strut_top`` whose two translations across the axis are locked
  (``CreateGenericJoint``, joint frame x along the design strut axis);
* the wheel-centre height prescribed by a coordinate constraint on the
  upright node's z displacement (``CreateCoordinateConstraint``, offset =
  travel in m).

``mbs.SolveStatic`` solves each pose by Newton's method with relative and
absolute tolerances of 1e-14 (the defaults give only ~1e-8 rad). Poses are
solved in order of increasing distance from the design pose on each side, each
starting from the solution at the nearest solved travel.

Conventions: travel in mm (positive = bump), wheel centre in mm, vehicle
frame (x forward, y left, z up); rotations are scipy ``Rotation`` of the
upright from its design pose.
"""

from __future__ import annotations

import contextlib
import io
from dataclasses import dataclass

import numpy as np
from scipy.spatial.transform import Rotation

from quatspline.errors import ConvergenceError
from quatspline.suspension.geometry import Geometry

__all__ = ["NEWTON_TOLERANCE", "EnginePoses", "ExudynCorner", "available", "version"]

#: Relative and absolute Newton tolerance of the static solver.
NEWTON_TOLERANCE = 1e-14
_MM = 1e-3  # m per mm


def available() -> bool:
    """True if the ``exudyn`` package can be imported."""
    try:
        _exudyn()
    except ImportError:
        return False
    return True


def version() -> str:
    """Installed Exudyn version (``ImportError`` if it is not installed)."""
    return _exudyn().__version__


def _quiet_dense(settings, exu) -> None:
    """Write no solution, restart or sensor files, print no timing, use the dense solver.

    The corner's systems are small; shared by the truth check and the dynamics model.
    """
    settings.solution.file.write = False  # no solution/ folder in the working directory
    settings.solution.restart.write = False
    settings.solution.sensors.active = False
    settings.show.computationTime = False
    settings.show.statistics = False
    settings.linearSolver.solverType = exu.LinearSolverType.EXUdense


def _exudyn():
    try:
        import exudyn
    except ImportError as exc:
        raise ImportError(
            "the Exudyn engine needs the 'exudyn' package: "
            'pip install -c constraints.txt -e ".[study]"'
        ) from exc
    return exudyn


@dataclass(frozen=True)
class EnginePoses:
    """Upright poses solved by the engine.

    Attributes
    ----------
    travel : ndarray, shape (n,)
        Prescribed travel in mm, in the order asked for.
    rotation : Rotation
        Upright rotation from the design pose, n rotations.
    wheel_center : ndarray, shape (n, 3)
        Wheel centre in mm, vehicle frame.
    iterations : ndarray, shape (n,)
        Newton iterations of each static solve.
    """

    travel: np.ndarray
    rotation: Rotation
    wheel_center: np.ndarray
    iterations: np.ndarray


class ExudynCorner:
    """A corner rebuilt in Exudyn from its geometry (double wishbone or MacPherson strut).

    Parameters
    ----------
    geometry : Geometry
        Hardpoints in mm; ``geometry.mechanism`` selects the model.
    tolerance : float
        Relative and absolute Newton tolerance of ``SolveStatic``.
    max_iterations : int
        Newton iterations per pose.

    Raises
    ------
    ImportError
        If exudyn is not installed.
    ValueError
        For an unknown mechanism type or a non-positive tolerance.
    """

    def __init__(
        self, geometry: Geometry, tolerance: float = NEWTON_TOLERANCE, max_iterations: int = 50
    ):
        if not (np.isfinite(tolerance) and tolerance > 0.0):
            raise ValueError(f"tolerance must be a positive number, got {tolerance!r}")
        exu = _exudyn()
        import exudyn.utilities as eu

        self.geometry = geometry
        self.tolerance = float(tolerance)
        self._exu = exu
        self._sc = exu.SystemContainer()
        mbs = self._sc.AddSystem()
        self._mbs = mbs
        g = {k: np.asarray(v, dtype=float) * _MM for k, v in geometry.hardpoints.items()}
        self._wheel0 = g["wheel_center"]
        inertia = eu.InertiaSphere(mass=1.0, radius=0.05)
        ground = mbs.CreateGround(referencePosition=[0.0, 0.0, 0.0])
        upright = mbs.CreateRigidBody(
            referencePosition=list(g["wheel_center"]),
            referenceRotationMatrix=np.eye(3),
            inertia=inertia,
        )
        arms = {
            "double-wishbone": ("lower", "upper"),
            "macpherson": ("lower",),
        }.get(geometry.mechanism)
        if arms is None:
            raise ValueError(
                f"geometry {geometry.name!r}: no Exudyn model for type {geometry.mechanism!r}"
            )
        for arm in arms:
            front, rear, ball = (
                g[f"{arm}_arm_front"],
                g[f"{arm}_arm_rear"],
                g[f"{arm}_ball_joint"],
            )
            body = mbs.CreateRigidBody(
                referencePosition=list(ball), referenceRotationMatrix=np.eye(3), inertia=inertia
            )
            axis = (front - rear) / np.linalg.norm(front - rear)
            mbs.CreateRevoluteJoint(
                itemNumbers=[ground, body], position=list(front), axis=list(axis), show=False
            )
            mbs.CreateSphericalJoint(itemNumbers=[body, upright], position=list(ball), show=False)
        tie_rod = mbs.CreateDistanceConstraint(
            itemNumbers=[ground, upright],
            localPosition0=list(g["tie_rod_inner"]),
            localPosition1=list(g["tie_rod_outer"] - g["wheel_center"]),
            show=False,
        )
        # The rack moves the tie rod's ground point: the marker of that constraint.
        self._tie_rod_marker = mbs.GetObject(tie_rod)["markerNumbers"][0]
        self._tie_rod_inner = g["tie_rod_inner"]
        self._rack_axis = np.asarray(geometry.rack_axis, dtype=float)
        if geometry.mechanism == "macpherson":
            d = g["strut_top"] - g["strut_lower"]
            d = d / np.linalg.norm(d)
            # joint frame: x along the strut axis, y and z across it (locked)
            e2 = np.cross(d, [1.0, 0.0, 0.0] if abs(d[0]) < 0.9 else [0.0, 1.0, 0.0])
            e2 /= np.linalg.norm(e2)
            axes = np.column_stack([d, e2, np.cross(d, e2)])
            mbs.CreateGenericJoint(
                itemNumbers=[upright, ground],
                position=list(g["strut_top"]),
                rotationMatrixAxes=axes,
                constrainedAxes=[0, 1, 1, 0, 0, 0],
                show=False,
            )
        self._node = mbs.GetObject(upright)["nodeNumber"]
        self._drive = mbs.CreateCoordinateConstraint(
            itemNumbers=[None, self._node], coordinates=[None, 2], offset=0.0, show=False
        )
        mbs.Assemble()
        s = exu.SimulationSettings()
        st = s.staticSolver
        st.newton.relativeTolerance = tolerance
        st.newton.absoluteTolerance = tolerance
        st.newton.maxIterations = int(max_iterations)
        st.newton.useModifiedNewton = False
        st.numberOfLoadSteps = 1
        st.adaptiveStep = False
        st.verboseMode = 0
        _quiet_dense(s, exu)
        self._settings = s
        self._design = self._coordinates()

    def __repr__(self) -> str:
        return f"ExudynCorner({self.geometry.name!r}, {self.geometry.mechanism})"

    def _coordinates(self) -> np.ndarray:
        cfg = self._exu.ConfigurationType.Current
        return np.array(self._mbs.systemData.GetODE2Coordinates(configuration=cfg))

    def _solve_one(self, travel_mm: float, start: np.ndarray, rack_mm: float = 0.0) -> int:
        mbs, exu = self._mbs, self._exu
        mbs.systemData.SetODE2Coordinates(
            coordinates=list(start), configuration=exu.ConfigurationType.Initial
        )
        mbs.SetObjectParameter(self._drive, "offset", float(travel_mm) * _MM)
        inner = self._tie_rod_inner + float(rack_mm) * _MM * self._rack_axis
        mbs.SetMarkerParameter(self._tie_rod_marker, "localPosition", list(inner))
        with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
            try:
                ok = mbs.SolveStatic(self._settings)
            except exu.SolverError:  # e.g. a singular Jacobian beyond the reach limit
                ok = False
        steps = int(mbs.sys["staticSolver"].it.newtonStepsCount)
        if not ok:
            raise ConvergenceError(
                f"Exudyn static solve of geometry {self.geometry.name!r} did not converge at "
                f"travel {travel_mm:g} mm, rack {rack_mm:g} mm (Newton tolerance "
                f"{self.tolerance:g})",
                iterations=steps,
                residual=float("nan"),
            )
        return steps

    def solve(self, travel, rack=None) -> EnginePoses:
        """Static poses at ``travel`` (mm, 1-D) and ``rack`` (mm, same length; None: 0).

        Each pose continues from the nearest one already solved (in travel and
        rack, both in mm), starting from the design pose.

        Raises
        ------
        ValueError
            For non-finite or non-1-D travel or rack, or mismatched lengths.
        ConvergenceError
            If a static solve does not converge (e.g. beyond the reach limit).
        """
        t = np.asarray(travel, dtype=float)
        if t.ndim != 1 or not np.all(np.isfinite(t)):
            raise ValueError(f"travel must be a 1-D array of finite mm values, got {travel!r}")
        r = np.zeros_like(t) if rack is None else np.asarray(rack, dtype=float)
        if r.shape != t.shape or not np.all(np.isfinite(r)):
            raise ValueError(
                f"rack must be a 1-D array of finite mm values of the length of travel "
                f"({t.size}), got {rack!r}"
            )
        n = t.size
        quat = np.empty((n, 4))
        wheel = np.empty((n, 3))
        iters = np.zeros(n, dtype=int)
        exu = self._exu
        # From the design pose outwards; a pose starts from its nearest solved neighbour.
        order = np.lexsort((np.abs(r), np.abs(t)))
        done_pts, done_coords = [np.zeros(2)], [self._design]
        for i in order:
            here = np.array([t[i], r[i]])
            near = int(np.argmin([np.sum((here - p) ** 2) for p in done_pts]))
            iters[i] = self._solve_one(t[i], done_coords[near], r[i])
            done_pts.append(here)
            done_coords.append(self._coordinates())
            mat = np.array(
                self._mbs.GetNodeOutput(self._node, exu.OutputVariableType.RotationMatrix)
            ).reshape(3, 3)
            quat[i] = Rotation.from_matrix(mat).as_quat()
            pos = self._mbs.GetNodeOutput(self._node, exu.OutputVariableType.Position)
            wheel[i] = np.asarray(pos) / _MM
        return EnginePoses(
            travel=t.copy(), rotation=Rotation.from_quat(quat), wheel_center=wheel, iterations=iters
        )
