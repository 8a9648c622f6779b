"""The grid of interpolation variants and how each one is fitted.

Variants of the paper's method (:class:`~quatspline.QuaternionBSpline`):

* ``nonuniform``: constant-angle data points, knots = travel (the paper);
* ``uniform-travel``: uniformly spaced data points, knots = travel;
* ``uniform-index``: constant-angle data points, knots = point index, queried
  through the piecewise-linear map travel -> index (what ignoring the
  non-uniformity costs).

Each runs with every boundary condition and the Newton solver, and with the
fixed-point solver (eq. 14) where it applies (boundary ``paper``). Peer methods
(:mod:`quatspline.study.studies.peers`) are further variants, with boundary and solver
``none``. Travel in mm, rates in rad/mm (body frame).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np
import pandas as pd
from scipy.spatial.transform import Rotation

from quatspline.errors import ConvergenceError
from quatspline.spline import QuaternionBSpline
from quatspline.study.studies.methods import QUATSPLINE, fit_method

__all__ = ["SAMPLING", "Variant", "Fit", "variant_grid", "fit_variant", "rotations_of"]

#: Data-point sampling each spline variant uses (peers use constant-angle points).
SAMPLING = {
    "nonuniform": "constant-angle",
    "uniform-travel": "uniform",
    "uniform-index": "constant-angle",
}
NONE = "none"


@dataclass(frozen=True)
class Variant:
    """One interpolation method of the grid."""

    variant: str
    boundary: str = NONE
    solver: str = NONE

    @property
    def is_peer(self) -> bool:
        """True for the peer methods (not the paper's curve)."""
        return self.variant not in SAMPLING

    @property
    def sampling(self) -> str:
        """``constant-angle`` or ``uniform``."""
        return SAMPLING.get(self.variant, "constant-angle")

    @property
    def key(self) -> tuple[str, str, str]:
        """(variant, boundary, solver)."""
        return self.variant, self.boundary, self.solver


@dataclass
class Fit:
    """A fitted variant: the interpolant (travel mm -> Rotation) and diagnostics."""

    spec: Variant
    interpolant: object = None
    spline: QuaternionBSpline | None = None
    iterations: int = 0
    history: list = field(default_factory=list)
    residual: float = float("nan")
    converged: bool = True
    fit_seconds: float = float("nan")
    message: str = ""


def variant_grid(variants, boundaries, solvers, peers=()) -> list[Variant]:
    """All (variant, boundary, solver) combinations the study runs, in a fixed order."""
    grid = []
    for v in variants:
        for b in boundaries:
            for s in solvers:
                if s == "fixed-point" and b != "paper":
                    continue  # eq. (14) is defined with the paper's end conditions only
                grid.append(Variant(v, b, s))
    grid += [Variant(p) for p in peers]
    return grid


def rotations_of(df: pd.DataFrame) -> Rotation:
    """Rotations from the scalar-last quaternion columns ``qx, qy, qz, qw``."""
    return Rotation.from_quat(df[["qx", "qy", "qz", "qw"]].to_numpy())


class _IndexMapped:
    """A spline in point index queried by travel through the piecewise-linear map."""

    def __init__(self, spline: QuaternionBSpline, travel: np.ndarray):
        self.spline, self.travel = spline, travel
        self.index = np.arange(travel.size, dtype=float)

    def __call__(self, x):
        return self.spline(np.interp(x, self.travel, self.index))


def fit_variant(spec: Variant, datapoints: pd.DataFrame, tol: float, max_iter: dict) -> Fit:
    """Fit ``spec`` to a data-point table (columns of ``datapoints_table``).

    A solver that does not converge gives ``converged=False`` with its
    iterations, residual and message instead of raising, so one variant cannot
    stop the study; its interpolant is then None.
    """
    travel = datapoints["travel_mm"].to_numpy()
    rot = rotations_of(datapoints)
    if spec.is_peer:
        t0 = time.perf_counter()
        interp = fit_method(spec.variant, travel, rot)
        return Fit(spec, interp, fit_seconds=time.perf_counter() - t0, residual=float("nan"))
    knots = travel if spec.variant != "uniform-index" else np.arange(travel.size, dtype=float)
    rates = {}
    if spec.boundary == "clamped":
        w = datapoints[["wx_body", "wy_body", "wz_body"]].to_numpy()  # rad/mm
        # d(angle)/d(knot) = omega * d(travel)/d(knot); the index map is linear per segment.
        dt0, dt1 = (1.0, 1.0) if spec.variant != "uniform-index" else np.diff(travel)[[0, -1]]
        rates = {"start_rate": w[0] * dt0, "end_rate": w[-1] * dt1}
    t0 = time.perf_counter()
    try:
        s = fit_method(
            QUATSPLINE,
            knots,
            rot,
            boundary=spec.boundary,
            solver=spec.solver,
            tol=tol,
            max_iter=max_iter[spec.solver],
            **rates,
        ).impl
    except ConvergenceError as exc:
        return Fit(
            spec,
            None,
            None,
            exc.iterations or 0,
            exc.history,
            float("nan") if exc.residual is None else exc.residual,
            False,
            time.perf_counter() - t0,
            str(exc),
        )
    dt = time.perf_counter() - t0
    interp = s if spec.variant != "uniform-index" else _IndexMapped(s, travel)
    return Fit(spec, interp, s, s.iterations, s.residual_history, s.residual, True, dt)
