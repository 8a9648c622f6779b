r"""How accurate is a look-up table's interpolation: measured, or estimated from the table.

* :func:`measure_error`: against a dense truth table, the angle between the
  fitted orientation and the truth at each truth sample inside the table's
  travel range (and the wheel-centre distance in mm when both have it).
* :func:`estimate_error`: without a truth. The table is refitted on about
  every second and every fourth point (both ends kept; indices
  ``round(linspace(0, n - 1, m))``), the fits are compared on a dense grid,
  and the differences are extrapolated with the observed order
  (Richardson). With ``e(h) = C h^p`` and mean spacings ``h_1 < h_2 < h_4``
  (ratios ``r_1 = h_2/h_1``, ``r_2 = h_4/h_2``):

  .. math:: d_1 = \max|S_2 - S_1| \approx C h_1^p (r_1^p - 1), \qquad
            d_2 = \max|S_4 - S_2| \approx C h_1^p r_1^p (r_2^p - 1),

  ``p`` solves ``d_2/d_1 = r_1^p (r_2^p - 1)/(r_1^p - 1)`` (``2^p`` for
  ``r_1 = r_2 = 2``) and the error of the full table is
  ``d_1 / (r_1^p - 1)``. The worst interval is the data interval where
  ``|S_2 - S_1|`` peaks. The observed order is clipped to
  :data:`ORDER_RANGE`, so a table whose coarse refits are not yet converging
  (or converge erratically) gets a cautious estimate rather than none.

Angles in rad (``2 atan2(|v|, |w|)`` of the relative quaternion), travel and
wheel centre in mm.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np

from quatspline.metrics import angle_between
from quatspline.pose import PoseSpline

__all__ = ["ORDER_RANGE", "ErrorReport", "coarse_indices", "estimate_error", "measure_error"]

#: Observed orders outside this range are clipped (cubic curves: 2 at the ends to 4 inside).
ORDER_RANGE = (1.0, 6.0)
#: Evaluation points per data interval for the estimate (interval ends included).
SAMPLES_PER_INTERVAL = 16
#: Coarsening factors of the refits.
FACTORS = (2, 4)


@dataclass(frozen=True)
class ErrorReport:
    """The interpolation error of one table.

    ``method`` is ``"truth"`` (measured) or ``"estimate"``; ``max_error_rad``
    is the measured or estimated max angle; ``worst_interval`` the data
    interval ``(index, travel_lo, travel_hi)`` where it occurs;
    ``worst_travel_mm`` the sample there; ``order`` the observed convergence
    order (estimate only); ``max_wheel_centre_error_mm`` the wheel-centre
    counterpart (None without wheel-centre columns); ``interval_errors`` the
    max error per data interval.
    """

    method: str
    n_points: int
    boundary: str
    max_error_rad: float
    worst_interval: tuple[int, float, float]
    worst_travel_mm: float
    interval_errors: np.ndarray
    order: float | None = None
    wheel_centre_order: float | None = None
    max_wheel_centre_error_mm: float | None = None
    worst_wheel_centre_travel_mm: float | None = None

    def as_dict(self) -> dict:
        """JSON-ready dict: ``max_error_rad`` (truth) or ``estimated_max_error_rad`` first."""
        d = asdict(self)
        prefix = "estimated_" if self.method == "estimate" else ""
        k, lo, hi = self.worst_interval
        head = {
            f"{prefix}max_error_rad": d.pop("max_error_rad"),
            f"{prefix}max_wheel_centre_error_mm": d.pop("max_wheel_centre_error_mm"),
            "worst_interval": {"index": int(k), "travel_lo_mm": lo, "travel_hi_mm": hi},
        }
        d.pop("worst_interval")
        d["interval_errors"] = [float(v) for v in self.interval_errors]
        return {**head, **d}

    def summary_line(self) -> str:
        """One human-readable line: the error and the worst interval."""
        k, lo, hi = self.worst_interval
        what = "estimated max error" if self.method == "estimate" else "max error"
        line = (
            f"{what} {self.max_error_rad:.3g} rad ({np.degrees(self.max_error_rad):.3g} deg) "
            f"at travel {self.worst_travel_mm:.6g} mm, worst interval {k} "
            f"[{lo:.6g}, {hi:.6g}] mm"
        )
        if self.order is not None:
            line += f", observed order {self.order:.2f}"
        if self.max_wheel_centre_error_mm is not None:
            line += f"; wheel centre {self.max_wheel_centre_error_mm:.3g} mm"
        return line


def coarse_indices(n: int, factor: int) -> np.ndarray:
    """About every ``factor``-th of ``n`` indices, both ends kept, near-uniform in index.

    Parameters
    ----------
    n : int
        Number of indices (table rows).
    factor : int
        Coarsening factor (2 or 4 in the estimate).

    Returns
    -------
    ndarray of int
        Increasing indices, ``0`` and ``n - 1`` included.
    """
    m = int(np.ceil((n - 1) / factor)) + 1
    return np.unique(np.round(np.linspace(0.0, n - 1, m)).astype(int))


def _grid(times: np.ndarray, per: int = SAMPLES_PER_INTERVAL) -> tuple[np.ndarray, np.ndarray]:
    u = np.linspace(0.0, 1.0, per)
    h = np.diff(times)
    x = (times[:-1, None] + h[:, None] * u[None, :]).ravel()
    x[-1] = times[-1]
    seg = np.repeat(np.arange(h.size), per)
    return x, seg


def _per_interval(values, seg, nseg):
    out = np.zeros(nseg)
    np.maximum.at(out, seg, values)
    return out


def _worst(times, x, seg, err):
    k = int(np.argmax(err))
    i = int(seg[k])
    return (i, float(times[i]), float(times[i + 1])), float(x[k])


def measure_error(pose: PoseSpline, truth) -> ErrorReport:
    """The error of ``pose`` against a dense truth table (:class:`quatspline.tables.Table`).

    Truth samples outside the pose's travel range are left out; at least one
    must lie inside.

    Parameters
    ----------
    pose : quatspline.pose.PoseSpline
        The fitted table.
    truth : quatspline.tables.Table
        Dense exact samples (orientation, optionally the wheel centre).

    Returns
    -------
    ErrorReport
        ``method="truth"``.
    """
    t = pose.times
    inside = (truth.travel >= t[0]) & (truth.travel <= t[-1])
    if not np.any(inside):
        raise ValueError(
            f"{truth.path}: no truth sample inside the table's travel range "
            f"[{t[0]:g}, {t[-1]:g}] mm"
        )
    x = truth.travel[inside]
    err = angle_between(truth.rotation[inside], pose(x))
    seg = np.clip(np.searchsorted(t, x, side="right") - 1, 0, t.size - 2)
    worst, at = _worst(t, x, seg, err)
    wc = wc_at = None
    if pose.has_position and truth.wheel_centre is not None:
        dist = np.linalg.norm(pose.wheel_centre(x) - truth.wheel_centre[inside], axis=1)
        wc, wc_at = float(dist.max()), float(x[int(np.argmax(dist))])
    return ErrorReport(
        "truth",
        len(pose),
        pose.orientation.boundary,
        float(err.max()),
        worst,
        at,
        _per_interval(err, seg, t.size - 1),
        max_wheel_centre_error_mm=wc,
        worst_wheel_centre_travel_mm=wc_at,
    )


def _order(d1: float, d2: float, r1: float, r2: float) -> float:
    lo, hi = ORDER_RANGE
    if not (d1 > 0.0 and np.isfinite(d2)):
        return hi

    def f(p):
        return p * np.log(r1) + np.log(r2**p - 1.0) - np.log(r1**p - 1.0) - np.log(d2 / d1)

    flo, fhi = f(lo), f(hi)
    if flo >= 0.0:
        return lo
    if fhi <= 0.0:
        return hi
    from scipy.optimize import brentq  # here: scipy.optimize takes ~0.5 s to import

    return float(brentq(f, lo, hi, xtol=1e-12))


def _richardson(d1, d2, r1, r2):
    p = _order(float(d1.max()), float(d2.max()), r1, r2)
    return p, d1 / (r1**p - 1.0)


def estimate_error(
    table, boundary: str = "paper", solver: str = "newton", **options
) -> ErrorReport:
    """Estimate the max interpolation error of ``table`` without a truth (module docstring).

    The coarsest refit needs enough points for ``boundary`` (4 for not-a-knot),
    so the table needs at least 13 rows (``4 * 3 + 1``).

    Parameters
    ----------
    table : quatspline.tables.Table
        The look-up table.
    boundary : str, optional
        End conditions of the fit whose error is estimated.
    solver : str, optional
        Its solver.
    **options
        Further keyword arguments of its fit (:class:`quatspline.QuaternionBSpline`).

    Returns
    -------
    ErrorReport
        ``method="estimate"``, with the observed order.
    """
    n = len(table)
    need = 4 * 3 + 1
    if n < need:
        raise ValueError(
            f"{table.path}: {n} rows; the error estimate refits every fourth point and needs "
            f"at least {need}"
        )
    fits = [PoseSpline.from_table(table, boundary, solver, **options)]
    idx = [coarse_indices(n, k) for k in FACTORS]
    fits += [PoseSpline.from_table(table.subset(i), boundary, solver, **options) for i in idx]
    t = fits[0].times
    x, seg = _grid(t)
    r1 = (n - 1) / (idx[0].size - 1)
    r2 = (idx[0].size - 1) / (idx[1].size - 1)
    rot = [f(x) for f in fits]
    d1, d2 = angle_between(rot[0], rot[1]), angle_between(rot[1], rot[2])
    p, est = _richardson(d1, d2, r1, r2)
    worst, at = _worst(t, x, seg, est)
    wc = wc_at = wc_order = None
    if fits[0].has_position:
        pos = [f.wheel_centre(x) for f in fits]
        e1 = np.linalg.norm(pos[0] - pos[1], axis=1)
        e2 = np.linalg.norm(pos[1] - pos[2], axis=1)
        wc_order, wc_est = _richardson(e1, e2, r1, r2)
        wc, wc_at = float(wc_est.max()), float(x[int(np.argmax(wc_est))])
    return ErrorReport(
        "estimate",
        n,
        boundary,
        float(est.max()),
        worst,
        at,
        _per_interval(est, seg, t.size - 1),
        order=p,
        wheel_centre_order=wc_order,
        max_wheel_centre_error_mm=wc,
        worst_wheel_centre_travel_mm=wc_at,
    )
