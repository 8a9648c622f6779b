"""The wheel-centre position of each spline variant: a C2 cubic on the variant's knots.

The pipeline fits the data points' wheel centres (``wc_x, wc_y, wc_z``, mm)
with :class:`scipy.interpolate.CubicSpline` on the same knots as the
orientation and with the end condition :data:`quatspline.pose.POSITION_BC`
maps the orientation's boundary to (``paper`` -> natural, as the paper's
eq. 17/19 stand in for the natural spline's eq. 16). ``uniform-index``
fits in point index and is queried through the piecewise-linear
travel -> index map, as its orientation is; ``clamped`` takes the exact end
velocities ``wc_vx, wc_vy, wc_vz`` (mm/mm, times d travel / d index for the
index knots). Peers interpolate orientations only: no position.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
from scipy.interpolate import CubicSpline

from quatspline.pose import POSITION_BC

__all__ = ["WHEEL_CENTRE", "position_fit", "wheel_centre_error"]

WHEEL_CENTRE = ["wc_x", "wc_y", "wc_z"]
_VELOCITY = ["wc_vx", "wc_vy", "wc_vz"]


def position_fit(spec, datapoints: pd.DataFrame):
    """``travel (mm) -> wheel centre (mm), shape (N, 3)`` for a spline variant, or None.

    None for peers and for tables without wheel-centre columns (or, with
    ``clamped``, without their end velocities).
    """
    if spec.is_peer or not set(WHEEL_CENTRE) <= set(datapoints.columns):
        return None
    travel = datapoints["travel_mm"].to_numpy()
    p = datapoints[WHEEL_CENTRE].to_numpy()
    index = spec.variant == "uniform-index"
    knots = np.arange(travel.size, dtype=float) if index else travel
    bc = POSITION_BC[spec.boundary]
    if bc == "clamped":
        if not set(_VELOCITY) <= set(datapoints.columns):
            return None
        v = datapoints[_VELOCITY].to_numpy()
        dt0, dt1 = np.diff(travel)[[0, -1]] if index else (1.0, 1.0)
        bc = ((1, v[0] * dt0), (1, v[-1] * dt1))
    elif bc == "not-a-knot" and travel.size < 4:
        bc = "natural"
    cs = CubicSpline(knots, p, bc_type=bc, extrapolate=False)
    if index:
        return lambda x: cs(np.interp(x, travel, knots))
    return cs


def wheel_centre_error(spec, datapoints: pd.DataFrame, truth: pd.DataFrame) -> np.ndarray | None:
    """Distance (mm) between the fitted and the exact wheel centre at each truth sample.

    None when there is no position fit or the truth has no wheel-centre columns.
    """
    fit = position_fit(spec, datapoints)
    if fit is None or not set(WHEEL_CENTRE) <= set(truth.columns):
        return None
    exact = truth[WHEEL_CENTRE].to_numpy()
    return np.linalg.norm(fit(truth["travel_mm"].to_numpy()) - exact, axis=1)
