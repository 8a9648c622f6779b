"""Where the table points go, for a given number of points ``n``.

Every placement returns ``n`` strictly increasing travels (mm) with both ends
of the range included. Spacing "in angle" uses the cumulative rotation angle
``S(t)`` of the source (sum of successive angles ``2 atan2(|v|, |w|)`` on a
fine uniform sampling), which the paper's constant-angle points divide evenly.

* :func:`uniform` -- equal steps in travel;
* :func:`constant_angle` -- equal angle between successive orientations (the
  paper's choice, Fig. 2), solved by Newton's method on the chord angles;
* :func:`end_refined` -- equal angle steps in the interior, the first and last
  ``k`` steps graded geometrically towards the ends (the paper's suggestion of
  more points near the ends);
* :func:`equidistribute` -- de Boor's equidistribution from measured
  per-interval errors (one step; :mod:`quatspline.design.table` iterates it);
* :class:`AdaptiveSampler` -- python-adaptive's ``Learner1D`` with its
  curvature loss, sampling the source's rotation vector.
"""

from __future__ import annotations

import numpy as np

from quatspline.metrics import rotation_angle
from quatspline.rotations.quaternion import cross3
from quatspline.suspension.sampling import equal_angle_step

__all__ = [
    "AdaptiveSampler",
    "AngleCoordinate",
    "constant_angle",
    "end_refined",
    "equidistribute",
    "uniform",
]


def _relative(qa: np.ndarray, qb: np.ndarray) -> np.ndarray:
    """Scalar-last quaternions ``conj(a) * b``."""
    w = np.sum(qa * qb, axis=-1)
    v = qa[..., 3:4] * qb[..., :3] - qb[..., 3:4] * qa[..., :3] - cross3(qa[..., :3], qb[..., :3])
    return np.concatenate([v, w[..., None]], axis=-1)


def chord_angles(q: np.ndarray) -> np.ndarray:
    """Angles (rad) between successive scalar-last quaternions."""
    return rotation_angle(_relative(q[:-1], q[1:]))


class AngleCoordinate:
    """Cumulative rotation angle ``S(t)`` of a source on a fine uniform grid.

    ``S`` is made strictly increasing by adding ``1e-9`` of the total angle
    spread uniformly in travel, so a source that stands still somewhere still
    gets distinct points there.
    """

    def __init__(self, source, n_fine: int = 4001):
        self.travel = np.linspace(source.t0, source.t1, n_fine)
        steps = chord_angles(source.quat(self.travel))
        total = float(steps.sum())
        if not total > 0.0:
            raise ValueError(
                "the source does not rotate on the travel range; angle-based point "
                "placement is undefined (use strategy='uniform')"
            )
        steps = steps + 1e-9 * total / steps.size
        self.angle = np.concatenate([[0.0], np.cumsum(steps)])

    @property
    def total(self) -> float:
        """Total angle (rad) over the range."""
        return float(self.angle[-1])

    def travel_at(self, fraction: np.ndarray) -> np.ndarray:
        """Travels (mm) at fractions in [0, 1] of the total angle; exact ends."""
        t = np.interp(np.asarray(fraction) * self.total, self.angle, self.travel)
        t[0], t[-1] = self.travel[0], self.travel[-1]
        return t


def uniform(source, n: int) -> np.ndarray:
    """``n`` travels equally spaced on the range."""
    return np.linspace(source.t0, source.t1, n)


def _body_rates(source, t: np.ndarray, rate) -> np.ndarray:
    if rate is not None:
        return np.asarray(rate(t), dtype=float)
    # central differences (one-sided at the ends), accurate enough for Newton steps
    d = 1e-5 * (source.t1 - source.t0)
    lo = np.maximum(t - d, source.t0)
    hi = np.minimum(t + d, source.t1)
    q = source.quat(np.concatenate([lo, hi]))
    rel = _relative(q[: t.size], q[t.size :])
    ang = rotation_angle(rel)
    vn = np.linalg.norm(rel[:, :3], axis=1)
    axis = np.divide(rel[:, :3], vn[:, None], out=np.zeros_like(rel[:, :3]), where=vn[:, None] > 0)
    sign = np.where(rel[:, 3] < 0.0, -1.0, 1.0)[:, None]
    return sign * axis * ang[:, None] / (hi - lo)[:, None]


def constant_angle(
    source, n: int, coordinate: AngleCoordinate, rate=None, rtol: float = 1e-10, max_iter: int = 8
) -> np.ndarray:
    """Travels with equal angle between successive orientations (the paper's points).

    Newton's method on ``angle(R(t_i), R(t_{i+1})) = h`` for the ``n - 2``
    interior travels and the common angle ``h`` (as
    :func:`quatspline.suspension.constant_angle_travel`, with
    ``d angle / d t_{i+1} = u_i . w_b(t_{i+1})``), from equal steps of the
    cumulative angle. ``rate`` gives the body rates, else central differences
    of the source. Stops at a relative spread ``rtol`` of the angles or after
    ``max_iter`` steps (returning the most even travels found: the spread is
    then already far below what matters for the error).
    """
    t = coordinate.travel_at(np.linspace(0.0, 1.0, n))
    if n <= 2:
        return t
    best, best_spread = t, np.inf
    for _ in range(max_iter):
        q = source.quat(t)
        rel = _relative(q[:-1], q[1:])
        phi = rotation_angle(rel)
        h = float(np.mean(phi))
        spread = float(np.max(np.abs(phi - h)) / h)
        if spread < best_spread:
            best, best_spread = t, spread
        if spread <= rtol:
            break
        w = _body_rates(source, t, rate)
        u = rel[:, :3] * np.where(rel[:, 3:] < 0.0, -1.0, 1.0)
        u = u / np.linalg.norm(u, axis=1)[:, None]
        t = equal_angle_step(t, phi, u, w)
    return best


def end_refined(
    source, n: int, coordinate: AngleCoordinate, k: int = 4, ratio: float = 0.5
) -> np.ndarray:
    """Equal angle steps, the first and last ``k`` graded by ``ratio`` towards the ends.

    In angle, step ``j`` of the first ``k`` (``j = 0`` at the end) is
    ``ratio**(k - j)`` times the interior step, mirrored at the other end; the
    interior step follows from the total angle. ``k`` shrinks when ``n`` is too
    small to leave an interior step.
    """
    steps = n - 1
    k = max(0, min(k, (steps - 1) // 2))
    grade = ratio ** np.arange(k, 0, -1)  # smallest at the end
    widths = np.concatenate([grade, np.ones(steps - 2 * k), grade[::-1]])
    frac = np.concatenate([[0.0], np.cumsum(widths)]) / widths.sum()
    return coordinate.travel_at(frac)


def equidistribute(travel: np.ndarray, interval_error: np.ndarray, order: float = 4.0, n=None):
    """One equidistribution step: ``n`` travels with about equal error per interval.

    With interval errors ``e_i ~ C(t) h_i**order``, the density
    ``rho_i = e_i**(1/order) / h_i`` estimates ``C**(1/order)``; the new points
    divide its integral into equal parts (de Boor). Densities are floored at
    1e-3 of their mean (intervals with round-off-level errors keep points).
    ``n`` defaults to ``travel.size``; another ``n`` carries a measured density
    over to a table of a different size.
    """
    h = np.diff(travel)
    rho = np.maximum(interval_error, 0.0) ** (1.0 / order) / h
    rho = np.maximum(rho, 1e-3 * float(np.mean(rho)) if np.any(rho > 0) else 1.0)
    cum = np.concatenate([[0.0], np.cumsum(rho * h)])
    size = travel.size if n is None else int(n)
    new = np.interp(np.linspace(0.0, cum[-1], size), cum, travel)
    new[0], new[-1] = travel[0], travel[-1]
    return new


def _require_adaptive():
    try:
        import adaptive
        from adaptive.learner.learner1D import curvature_loss_function
    except ImportError as exc:  # pragma: no cover - depends on the environment
        raise ImportError(
            "strategy 'adaptive' needs python-adaptive: pip install adaptive "
            "(or the quatspline[study] extra)"
        ) from exc
    return adaptive, curvature_loss_function


class AdaptiveSampler:
    """Points chosen by python-adaptive's ``Learner1D`` (curvature loss).

    The learner samples the rotation vector ``log(R(t0)^-1 R(t))`` (three
    components) of the source on the range, asking batches of about 1/8 of
    its points at a time, evaluated in one vectorised source call. The table
    of ``n`` points is the first ``n`` points it sampled (always including
    both ends), so tables of growing ``n`` come from one deterministic run.
    """

    def __init__(self, source):
        adaptive, loss = _require_adaptive()
        self._source = source
        self._q0 = source.quat(np.array([source.t0]))[0]
        self._learner = adaptive.Learner1D(None, (source.t0, source.t1), loss_per_interval=loss())
        self._order: list[float] = []

    def _values(self, t: np.ndarray) -> np.ndarray:
        rel = _relative(self._q0[None, :], self._source.quat(t))
        vn = np.linalg.norm(rel[:, :3], axis=1)
        ang = rotation_angle(rel) * np.where(rel[:, 3] < 0.0, -1.0, 1.0)
        scale = np.divide(ang, vn, out=np.full_like(vn, 2.0), where=vn > 0)
        return rel[:, :3] * scale[:, None]

    def __call__(self, n: int) -> np.ndarray:
        """The first ``n`` travels sampled, sorted."""
        while len(self._order) < n:
            batch = max(1, len(self._order) // 8)
            pts, _ = self._learner.ask(batch)
            pts = np.asarray(pts, dtype=float)
            vals = self._values(pts)
            self._learner.tell_many(pts, list(vals))
            self._order.extend(pts.tolist())
        return np.sort(np.asarray(self._order[:n]))
