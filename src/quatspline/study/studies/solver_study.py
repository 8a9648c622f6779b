r"""Solver diagnostics: the measured contraction factor of an iteration.

A linearly convergent iteration (the paper's fixed-point sweeps, eq. 14)
has residuals :math:`r_{k+1} \approx \rho\, r_k`; :func:`contraction_factor`
measures :math:`\rho` per sweep from a residual history (rad), e.g.
``QuaternionBSpline.residual_history`` or ``ConvergenceError.history``.
:math:`\rho < 1` converges, :math:`\rho \approx 1` stalls, :math:`\rho > 1`
diverges.
"""

from __future__ import annotations

import numpy as np

__all__ = ["contraction_factor"]


def _geometric_mean_ratio(r: np.ndarray, keep: np.ndarray) -> float:
    pair = keep[:-1] & keep[1:]
    if not pair.any():
        return np.nan
    return float(np.exp(np.mean(np.log(r[1:][pair] / r[:-1][pair]))))


def contraction_factor(
    history, tol: float = 1e-14, transient: float = 1e-3, floor: float = 1e3
) -> float:
    r"""Geometric mean of :math:`r_{k+1} / r_k` over the linear phase.

    The linear phase is the set of residuals with
    ``floor * tol <= r_k <= transient * r_0``: past the initial transient
    (the residual has dropped by ``transient``, default 1e-3, from the
    initial guess) and above the round-off tail (``floor * tol``, default
    1e3 tol). The mean is taken over successive pairs ``(r_k, r_{k+1})``
    both in that phase. If there is no such pair (fast convergence, or an
    iteration that never gets below ``transient * r_0``, e.g. divergence or
    a stall), the pairs with both residuals ``>= floor * tol`` are used
    instead, so a diverging history gives a factor > 1.

    Parameters
    ----------
    history : sequence of float
        Residuals (rad) after each iteration, index 0 the initial guess.
    tol : float
        The solver tolerance (rad).
    transient, floor : float
        Bounds of the linear phase as described above.

    Returns
    -------
    float
        The factor per iteration; NaN if fewer than two finite positive
        residuals lie above ``floor * tol`` (e.g. converged in one sweep).
    """
    r = np.asarray(history, dtype=float)
    if r.ndim != 1 or r.size < 2:
        return np.nan
    ok = np.isfinite(r) & (r > 0.0) & (r >= floor * tol)
    if not ok[0]:
        return np.nan
    linear = ok & (r <= transient * r[0])
    rho = _geometric_mean_ratio(r, linear)
    return rho if np.isfinite(rho) else _geometric_mean_ratio(r, ok)
