r"""Fixed-step integration of the corner, the per-run outputs, and comparisons of runs.

One scheme for every kinematics source, so that runs differ only by the
kinematics: classical fourth-order Runge-Kutta on ``(x, v)`` (m, m/s) with a
fixed step ``dt`` (s),

.. math:: k_1 = f(t_n, y_n),\ k_2 = f(t_n + h/2, y_n + h k_1 / 2),\
          k_3 = f(t_n + h/2, y_n + h k_2 / 2),\ k_4 = f(t_n + h, y_n + h k_3),
          \quad y_{n+1} = y_n + h (k_1 + 2 k_2 + 2 k_3 + k_4) / 6,

four kinematics queries per step. The outputs at ``t_n`` are those of the
first stage's evaluation (no extra query). The global error is ``O(h^4)``
where the right-hand side is smooth; the tyre's lift-off and the road's
kinks lower it locally. :func:`step_halving` measures it: the difference of
the runs with ``h`` and ``h/2`` (times ``16/15``, Richardson, for smooth
parts). Each run's own error cancels almost entirely from the difference
of two runs with the same scheme and step (a table's against exact):
:func:`effect_halving` measures how much that difference moves when the step
is halved, the integration error of the measured effect.

Angles between orientations: ``2 atan2(|v|, |w|)`` of the relative quaternion
(never ``arccos``).
"""

from __future__ import annotations

import time as _time
from dataclasses import dataclass

import numpy as np
from scipy.spatial.transform import Rotation

__all__ = ["Run", "compare", "effect_halving", "rotation_angle", "simulate", "step_halving"]


@dataclass(frozen=True)
class Run:
    """One simulated run.

    Attributes
    ----------
    kinematics : str
        The source's name (``exact``, ``table:NAME``, ...).
    dt : float
        Step, s.
    time : ndarray (N,)
        s.
    travel : ndarray (N,)
        Wheel travel, mm (positive = bump).
    velocity : ndarray (N,)
        Travel rate, mm/s.
    wheel_centre : ndarray (N, 3)
        mm, vehicle frame.
    quaternion : ndarray (N, 4)
        Upright orientation from the design pose, scalar-last.
    spring_force, damper_force, tyre_force : ndarray (N,)
        N: along the coil-over (compression positive), and the tyre's vertical force.
    road : ndarray (N,)
        Road height, mm.
    wall_time : float
        s of wall-clock time the integration took.
    """

    kinematics: str
    dt: float
    time: np.ndarray
    travel: np.ndarray
    velocity: np.ndarray
    wheel_centre: np.ndarray
    quaternion: np.ndarray
    spring_force: np.ndarray
    damper_force: np.ndarray
    tyre_force: np.ndarray
    road: np.ndarray
    wall_time: float

    @property
    def rotation(self) -> Rotation:
        """The orientations as a scipy Rotation."""
        return Rotation.from_quat(self.quaternion)

    @property
    def seconds_per_simulated_second(self) -> float:
        """Wall time over simulated time."""
        return self.wall_time / (self.time[-1] - self.time[0])


def simulate(corner, road, duration: float, dt: float, x0: float = 0.0, v0: float = 0.0) -> Run:
    """Integrate ``corner`` (:class:`~.corner.CornerDynamics`) over a road by RK4.

    Parameters
    ----------
    corner : CornerDynamics
        The equation with its kinematics source.
    road : callable
        Road height (m) of time (s), e.g. :data:`~.roads.ROADS` ``["bump"]``.
    duration, dt : float
        Run length and step, s (``round(duration / dt)`` steps).
    x0, v0 : float
        Initial travel (m) and rate (m/s); default the static equilibrium.

    Raises
    ------
    ValueError
        Where the travel leaves the kinematics' range, naming the time.
    """
    n = int(round(duration / dt))
    if n < 1 or not dt > 0.0:
        raise ValueError(f"duration {duration!r} s and dt {dt!r} s give no step")
    out = np.empty((n + 1, 15))
    x, v = float(x0), float(v0)
    h, half = float(dt), 0.5 * float(dt)
    terms = corner.terms
    start = _time.perf_counter()
    for i in range(n + 1):
        t = i * h
        r = road(t)
        k1 = terms(t, x, v, r)
        j = k1.jet
        out[i, :3] = j.wheel_centre
        out[i, 3:7] = j.quaternion
        out[i, 7:13] = (t, x, v, k1.spring, k1.damper, k1.tyre)
        out[i, 13] = r
        if i == n:
            break
        a1 = k1.acceleration
        rm = road(t + half)
        a2 = terms(t + half, x + half * v, v + half * a1, rm).acceleration
        v2 = v + half * a1
        v3 = v + half * a2
        a3 = terms(t + half, x + half * v2, v3, rm).acceleration
        v4 = v + h * a3
        a4 = terms(t + h, x + h * v3, v4, road(t + h)).acceleration
        x += h * (v + 2.0 * v2 + 2.0 * v3 + v4) / 6.0
        v += h * (a1 + 2.0 * a2 + 2.0 * a3 + a4) / 6.0
    wall = _time.perf_counter() - start
    q = out[:, 3:7]
    return Run(
        kinematics=corner.name,
        dt=h,
        time=out[:, 7],
        travel=1e3 * out[:, 8],
        velocity=1e3 * out[:, 9],
        wheel_centre=out[:, :3],
        quaternion=q * np.where(q[:, 3:] < 0.0, -1.0, 1.0),
        spring_force=out[:, 10],
        damper_force=out[:, 11],
        tyre_force=out[:, 12],
        road=1e3 * out[:, 13],
        wall_time=wall,
    )


def rotation_angle(q1: np.ndarray, q2: np.ndarray) -> np.ndarray:
    """Angle (rad) between rotations given as scalar-last quaternion rows.

    ``2 atan2(|v|, |w|)`` of ``q1^-1 q2``.
    """
    rel = (Rotation.from_quat(q1).inv() * Rotation.from_quat(q2)).as_quat()
    return 2.0 * np.arctan2(np.linalg.norm(rel[:, :3], axis=1), np.abs(rel[:, 3]))


def compare(run: Run, reference: Run) -> dict:
    """Largest differences of ``run`` from ``reference`` on the same time grid.

    Parameters
    ----------
    run, reference : Run
        Two runs of the same road, duration and step.

    Returns
    -------
    dict
        ``max_travel_err_mm``, ``max_angle_err_rad`` (the angle of the relative
        rotation, :func:`~quatspline.metrics.rotation_angle`) and
        ``max_spring_force_err_N``.

    Raises
    ------
    ValueError
        If the time grids differ.
    """
    if run.time.shape != reference.time.shape or not np.allclose(run.time, reference.time):
        raise ValueError("runs on different time grids: compare runs with the same dt and length")
    return {
        "max_travel_err_mm": float(np.max(np.abs(run.travel - reference.travel))),
        "max_angle_err_rad": float(np.max(rotation_angle(run.quaternion, reference.quaternion))),
        "max_spring_force_err_N": float(np.max(np.abs(run.spring_force - reference.spring_force))),
    }


def step_halving(corner, road, duration: float, dt: float) -> dict:
    """The integration error of ``dt`` estimated by a run with ``dt / 2``.

    Parameters
    ----------
    corner : CornerDynamics
        The model.
    road : callable
        Road height (m) against time (s), e.g. ``ROADS["bump"]``.
    duration, dt : float
        Simulated time and the coarse step (s).

    Returns
    -------
    dict
        The :func:`compare` of the ``dt`` run against the ``dt / 2`` run on
        the ``dt`` grid (every second point of the finer run), and both runs
        (``"coarse"``, ``"fine"``). For a fourth-order scheme the error of the
        coarse run is about ``16/15`` of the difference.
    """
    coarse = simulate(corner, road, duration, dt)
    fine = simulate(corner, road, duration, 0.5 * dt)
    sub = Run(
        fine.kinematics, dt, *(a[::2] for a in (
            fine.time, fine.travel, fine.velocity, fine.wheel_centre, fine.quaternion,
            fine.spring_force, fine.damper_force, fine.tyre_force, fine.road,
        )), fine.wall_time,
    )  # fmt: skip
    return compare(coarse, sub) | {"coarse": coarse, "fine": fine}


def _differences(run: Run, reference: Run, every: int = 1) -> np.ndarray:
    """Columns: travel (mm), relative rotation vector (rad, 3), spring force (N)."""
    rel = Rotation.from_quat(reference.quaternion[::every]).inv() * Rotation.from_quat(
        run.quaternion[::every]
    )
    return np.column_stack([
        run.travel[::every] - reference.travel[::every],
        rel.as_rotvec(),
        run.spring_force[::every] - reference.spring_force[::every],
    ])  # fmt: skip


def effect_halving(corner, reference, road, duration: float, dt: float) -> dict:
    """The integration error of the difference between two corners' runs, by step halving.

    Parameters
    ----------
    corner, reference : CornerDynamics
        Two models of one corner, e.g. a table's and the exact one (with the
        same free length).
    road : callable
        Road height (m) against time (s).
    duration, dt : float
        Simulated time and the coarse step (s).

    Returns
    -------
    dict
        ``effect``: the :func:`compare` of the two ``dt`` runs; ``change``: the
        largest change of their difference between the steps on the ``dt``
        grid, under the same keys (travel in mm, the relative rotation vector's
        change in rad, spring force in N); and the four runs (``"runs"``:
        corner and reference at ``dt``, then at ``dt / 2``).
    """
    runs = [simulate(c, road, duration, h) for h in (dt, 0.5 * dt) for c in (corner, reference)]
    coarse = _differences(runs[0], runs[1])
    fine = _differences(runs[2], runs[3], every=2)
    delta = np.abs(coarse - fine)
    change = {
        "max_travel_err_mm": float(delta[:, 0].max()),
        "max_angle_err_rad": float(np.linalg.norm(coarse[:, 1:4] - fine[:, 1:4], axis=1).max()),
        "max_spring_force_err_N": float(delta[:, 4].max()),
    }
    return {"effect": compare(runs[0], runs[1]), "change": change, "runs": runs}
