"""Exudyn full dynamics of a corner on a fixed chassis: the check of the reduced model.

The bodies and joints of :class:`~quatspline.engines.exudyn.ExudynCorner`
(the truth check's rebuild) without its prescribed travel, in metres:

* the upright and wheel one rigid body, reference point at the design wheel
  centre, mass, centre of mass and inertia of the corner's parameters
  (:mod:`quatspline.dynamics.parameters`);
* each arm a rigid body of mass ``arm_mass`` (centre of mass at the centroid
  of its two pivots and its ball joint, the inertia of a sphere of 0.1 m
  radius, so that the arm's whole inertia scales with ``arm_mass``) on a
  revolute joint to ground, with a spherical joint to the upright; gravity on
  every body;
* the tie rod a distance constraint (a tie-rod body on two spherical joints
  is singular: it spins freely about its axis); the strut's two locked
  translations across its axis at the top mount (``CreateGenericJoint``);
* the coil-over a ``CreateSpringDamper`` between the chassis point and the
  upright point, free length as the reduced model's
  (``free_length`` of :class:`~quatspline.dynamics.CornerDynamics`);
* the tyre a coordinate spring on the upright node's z displacement (the
  travel) with a user function, ``-k_t max(0, d_0 + r(t) - u_z)`` (Exudyn's
  connector force acts against the displacement).

Solved by Exudyn's generalized-alpha integrator (``SolveDynamic``, index-3
constraints, spectral radius 0.9 against the constraints' high-frequency
noise) with Newton tolerances of 1e-10 (relative and absolute, per step) at
a fixed step. The reduced model of :mod:`quatspline.dynamics` is the limit
``arm_mass -> 0``; their difference shrinks with the arm mass.

Outputs: a :class:`quatspline.dynamics.Run` (``kinematics = "exudyn"``), the
state of each step read before it and after the last.
"""

from __future__ import annotations

import contextlib
import io
import time as _time

import numpy as np
from scipy.spatial.transform import Rotation

from quatspline.dynamics.simulate import Run
from quatspline.engines.exudyn import _exudyn, _quiet_dense

__all__ = ["ExudynCornerDynamics", "massless_limit"]

_MM = 1e-3


class ExudynCornerDynamics:
    """A corner's full multibody dynamics in Exudyn (arms with mass).

    Parameters
    ----------
    parameters : CornerParameters
        The corner (:func:`quatspline.dynamics.load_parameters`).
    free_length : float
        Spring free length, m (the reduced model's, for the same set-up).
    arm_mass : float
        Mass of each arm, kg (> 0).

    Raises
    ------
    ImportError
        Without exudyn.
    ValueError
        For a non-positive arm mass.
    """

    def __init__(self, parameters, free_length: float, arm_mass: float):
        if not (np.isfinite(arm_mass) and arm_mass > 0.0):
            raise ValueError(f"arm_mass must be a positive number of kg, got {arm_mass!r}")
        self.parameters, self.free_length, self.arm_mass = parameters, free_length, arm_mass
        self._exu = _exudyn()
        self.model = parameters.model()
        self.geometry = self.model.geometry

    def _build(self, road):
        exu = self._exu
        import exudyn.utilities as eu

        p, geo = self.parameters, self.geometry
        g = {k: np.asarray(v, dtype=float) * _MM for k, v in geo.hardpoints.items()}
        wc = g["wheel_center"]
        sc = exu.SystemContainer()
        mbs = sc.AddSystem()
        grav = [0.0, 0.0, -p.gravity]
        com = np.zeros(3) if p.centre_of_mass is None else p.centre_of_mass * _MM - wc
        inertia = eu.RigidBodyInertia(
            mass=p.mass, inertiaTensor=p.inertia, com=com, inertiaTensorAtCOM=True
        )
        ground = mbs.CreateGround(referencePosition=[0.0, 0.0, 0.0])
        upright = mbs.CreateRigidBody(
            referencePosition=list(wc), referenceRotationMatrix=np.eye(3), inertia=inertia,
            gravity=grav, show=False,
        )  # fmt: skip
        arms = ("lower", "upper") if geo.mechanism == "double-wishbone" else ("lower",)
        for arm in arms:
            front, rear = g[f"{arm}_arm_front"], g[f"{arm}_arm_rear"]
            ball = g[f"{arm}_ball_joint"]
            body = mbs.CreateRigidBody(
                referencePosition=list((front + rear + ball) / 3.0),
                referenceRotationMatrix=np.eye(3),
                inertia=eu.InertiaSphere(mass=self.arm_mass, radius=0.1),
                gravity=grav, show=False,
            )  # fmt: skip
            axis = (front - rear) / np.linalg.norm(front - rear)
            mbs.CreateRevoluteJoint(
                itemNumbers=[ground, body], position=list(front), axis=list(axis), show=False
            )
            mbs.CreateSphericalJoint(itemNumbers=[body, upright], position=list(ball), show=False)
        mbs.CreateDistanceConstraint(
            itemNumbers=[ground, upright], localPosition0=list(g["tie_rod_inner"]),
            localPosition1=list(g["tie_rod_outer"] - wc), show=False,
        )  # fmt: skip
        if geo.mechanism == "macpherson":
            d = g["strut_top"] - g["strut_lower"]
            d = d / np.linalg.norm(d)
            e2 = np.cross(d, [1.0, 0.0, 0.0] if abs(d[0]) < 0.9 else [0.0, 1.0, 0.0])
            e2 /= np.linalg.norm(e2)
            mbs.CreateGenericJoint(
                itemNumbers=[upright, ground], position=list(g["strut_top"]),
                rotationMatrixAxes=np.column_stack([d, e2, np.cross(d, e2)]),
                constrainedAxes=[0, 1, 1, 0, 0, 0], show=False,
            )  # fmt: skip
        r_spring = p.upright_point(self.model) * _MM - wc
        chassis = p.spring_chassis * _MM
        mbs.CreateSpringDamper(
            itemNumbers=[ground, upright], localPosition0=list(chassis),
            localPosition1=list(r_spring), referenceLength=self.free_length,
            stiffness=p.spring_rate, damping=p.damping, show=False,
        )  # fmt: skip
        node = mbs.GetObject(upright)["nodeNumber"]
        ground_node = mbs.AddNode(eu.NodePointGround(referenceCoordinates=[0.0, 0.0, 0.0]))
        d0, kt = p.static_tyre_load / p.tyre_rate, p.tyre_rate

        def tyre(mbs_, t, item, u, v, k, d, offset):
            return -kt * max(0.0, d0 + road(t) - u)

        m0 = mbs.AddMarker(eu.MarkerNodeCoordinate(nodeNumber=ground_node, coordinate=2))
        m1 = mbs.AddMarker(eu.MarkerNodeCoordinate(nodeNumber=node, coordinate=2))
        mbs.AddObject(
            eu.CoordinateSpringDamper(
                markerNumbers=[m0, m1], stiffness=kt, springForceUserFunction=tyre,
                visualization=eu.VCoordinateSpringDamper(show=False),
            )
        )  # fmt: skip
        mbs.Assemble()
        return mbs, node, r_spring, chassis, d0, wc

    def simulate(self, road, duration: float, dt: float) -> Run:
        """Run over ``road`` (m against s) for ``duration`` s at the fixed step ``dt`` s.

        Raises
        ------
        RuntimeError
            If Exudyn's solver fails.
        """
        exu = self._exu
        mbs, node, r_spring, chassis, d0, wc = self._build(road)
        p = self.parameters
        n = int(round(duration / dt))
        rows = []
        out = exu.OutputVariableType

        def record(t):
            pos = np.asarray(mbs.GetNodeOutput(node, out.Position))
            vel = np.asarray(mbs.GetNodeOutput(node, out.Velocity))
            omega = np.asarray(mbs.GetNodeOutput(node, out.AngularVelocity))
            mat = np.asarray(mbs.GetNodeOutput(node, out.RotationMatrix)).reshape(3, 3)
            rows.append((t, pos, vel, omega, mat))

        def pre_step(mbs_, t):  # called with the step's end time, before the step
            record(t - dt)
            return True

        mbs.SetPreStepUserFunction(pre_step)
        s = exu.SimulationSettings()
        ti = s.timeIntegration
        ti.numberOfSteps, ti.endTime = n, n * dt
        ti.newton.relativeTolerance = ti.newton.absoluteTolerance = 1e-10
        ti.newton.useModifiedNewton = False
        ti.newton.maxIterations = 30
        ti.generalizedAlpha.spectralRadius = 0.9
        ti.generalizedAlpha.useIndex2Constraints = False
        ti.generalizedAlpha.computeInitialAccelerations = True
        ti.verboseMode = 0
        ti.adaptiveStep = False
        _quiet_dense(s, exu)
        start = _time.perf_counter()
        with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
            ok = mbs.SolveDynamic(s, solverType=exu.DynamicSolverType.GeneralizedAlpha)
        if not ok:
            raise RuntimeError(f"Exudyn's dynamic solve of {self.geometry.name!r} failed")
        record(n * dt)
        wall = _time.perf_counter() - start
        if len(rows) != n + 1:
            raise RuntimeError(f"Exudyn took {len(rows) - 1} steps, not {n}")
        t = dt * np.arange(n + 1)
        pos = np.array([r[1] for r in rows])
        mats = np.array([r[4] for r in rows])
        arm = mats @ r_spring
        d = pos + arm - chassis
        length = np.linalg.norm(d, axis=1)
        v_p = np.array([r[2] for r in rows]) + np.cross([r[3] for r in rows], arm)
        rate = np.einsum("ij,ij->i", d, v_p) / length
        travel = pos[:, 2] - wc[2]
        quat = Rotation.from_matrix(mats).as_quat()
        road_m = np.array([road(x) for x in t])
        return Run(
            kinematics="exudyn",
            dt=dt,
            time=t,
            travel=travel / _MM,
            velocity=np.array([r[2][2] for r in rows]) / _MM,
            wheel_centre=pos / _MM,
            quaternion=quat * np.where(quat[:, 3:] < 0.0, -1.0, 1.0),
            spring_force=p.spring_rate * (self.free_length - length),
            damper_force=-p.damping * rate,
            tyre_force=p.tyre_rate * np.maximum(0.0, d0 + road_m - travel),
            road=road_m / _MM,
            wall_time=wall,
        )


def massless_limit(masses, differences) -> float:
    """The difference at zero arm mass, extrapolated linearly from two arm masses.

    ``d(m) = d(0) + beta m`` through ``(masses[k], differences[k])``, k = 0, 1
    (kg, and any difference measure, e.g. the largest travel difference in
    mm): ``d(0) = d_1 - m_1 (d_0 - d_1) / (m_0 - m_1)``. What is left at zero
    arm mass is the engines' own discretisation (and the reduced model's
    integration) error, not the reduction's.

    Parameters
    ----------
    masses : (float, float)
        Two different arm masses (kg).
    differences : (float, float)
        The difference measured at each.

    Returns
    -------
    float
        ``d(0)``.
    """
    (m0, m1), (d0, d1) = masses, differences
    return float(d1 - m1 * (d0 - d1) / (m0 - m1))
