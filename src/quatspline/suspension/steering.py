r"""Steered corners: the chain at a rack travel, and its exact partial derivatives.

A front corner has two inputs, the wheel travel ``s`` (mm, vertical
wheel-centre displacement from design) and the rack travel ``r`` (mm,
``tie_rod_inner`` moved by ``r * rack_axis``). The closed-form chains
(:mod:`.closed_form`, :mod:`.macpherson`) are driven by the lower-arm angle
``theta`` and the rack ``rho = r``; their derivatives along a straight line
``(d_theta, d_rack)`` in that plane come from the implicit function theorem on
the sphere constraints. This module

* solves ``S(theta, rho) = s`` for ``theta`` at a given rack (Newton from the
  un-steered solution; ``S`` is the chain's wheel-centre height over design);
* recovers the mixed second derivatives by polarisation: along the directions
  ``(1, 0)``, ``(0, 1)`` and ``(1, 1)`` a point's second derivatives are
  ``p_tt``, ``p_rr`` and ``p_tt + 2 p_tr + p_rr``;
* turns the ``(theta, rho)`` derivatives into ``(s, r)`` ones
  (``theta_s = 1/S_theta``, ``theta_r = -S_rho/S_theta``, and their second
  derivatives from differentiating ``S(theta(s, r), r) = s`` again).

Angular velocities: ``w_t`` per mm of travel at fixed rack, ``w_r`` per mm of
rack at fixed travel, space frame ``dR/dx = [w_x]x R`` or body frame
``dR/dx = R [w_x]x``. Their derivatives do not commute: in the space frame
``d w_t/dr - d w_r/dt = -w_t x w_r``, in the body frame ``+w_t x w_r``. For
each frame the returned second derivatives are ``d w_t/dt``, ``d w_t/dr``
(the derivative of the travel rate along the rack) and ``d w_r/dr``; the
other mixed one follows from the identity. Units: rad/mm, rad/mm^2; points mm.
"""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np

from quatspline.suspension.closed_form import WORKING_DTYPE
from quatspline.suspension.travel_map import ChainGather, order0_stops

__all__ = ["partials", "solve_theta"]

_X = WORKING_DTYPE
_EPS = np.finfo(_X).eps
_MAX_ITER = 60


def solve_theta(chain, travel_map, travel, rack, state: bool = False, fields=None):
    """Lower-arm angles (working precision) where ``S(theta, rack) = travel``.

    ``travel``, ``rack`` (n,) mm. Where every rack is 0 this is the
    un-steered solve of :meth:`.travel_map.TravelMap.theta` (the same numbers);
    else Newton steps from it with the exact ``dS/dtheta`` at that rack, until
    a step is below ``4 eps max(1, |theta|)`` (the angle returned is the
    iterate evaluated last, within working precision of the root).
    ``state=True`` returns ``(theta, chain state)``: the chain's order-1 state
    at those angles and racks, gathered from the iterations (only ``fields``,
    names, if given).

    Raises
    ------
    ValueError
        Where a point does not assemble or Newton does not converge (the
        travel is not reachable at that rack); the message names the first.
    """
    travel = np.asarray(travel, dtype=float)
    rack = np.asarray(rack, dtype=float)
    if not np.any(rack):
        return travel_map.theta(travel, chain=state, fields=fields)
    gather = None
    if state:  # the un-steered points keep their state from the un-steered solve
        th, flat = travel_map.theta(travel, chain=True, fields=fields)
        gather = ChainGather(th.size, fields)
        gather.put(np.arange(th.size), np.ones(th.size, dtype=bool), flat)
    else:
        th = travel_map.theta(travel)
    target = travel.astype(_X)
    active = np.flatnonzero(rack != 0.0)
    # As in the un-steered solve: points done whatever the exact derivative stop
    # after an order-0 evaluation (travel_map.order0_stops; the derivative's sign
    # was checked at the last iterate, 1e-9 rad away).
    last_fp = np.full(th.size, np.nan, dtype=_X)
    last_x = np.full(th.size, np.nan, dtype=_X)
    may_skip = not state or fields is not None
    for _ in range(_MAX_ITER):
        if active.size == 0:
            return (th, gather.state()) if state else th
        x = th[active]
        if may_skip and np.any(np.isfinite(last_fp[active])):
            c0 = chain.evaluate(x, order=0, rack=rack[active])
            f0 = c0.travel - target[active]
            ok0 = _assembles(c0)
            active, may_skip = order0_stops(c0, f0, x, active, last_fp, last_x, gather, ok0)
            if active.size == 0:
                continue
            x = th[active]
        c = chain.evaluate(x, order=1, rack=rack[active])
        last_fp[active], last_x[active] = c.d_travel, x
        ok = _assembles(c) & (c.d_travel * travel_map.ds0 > 0)
        if not np.all(ok):
            k = active[np.flatnonzero(~ok)[0]]
            raise _unreachable(chain, travel[k], rack[k])
        step = (c.travel - target[active]) / c.d_travel
        done = np.abs(step) <= 4.0 * _EPS * np.maximum(1.0, np.abs(x))
        th[active] = np.where(done, x, x - step)
        if gather is not None:
            gather.put(active, done, c)
        active = active[~done]
    raise _unreachable(chain, travel[active[0]], rack[active[0]], "Newton did not converge")


def _assembles(state) -> np.ndarray:
    """Where the chain state assembles: both ball joints reached, the upright's frame defined."""
    return (state.h2_u > 0) & (state.h2_t > 0) & (state.sin_ab > 0)


def _unreachable(chain, travel, rack, why="the linkage does not assemble there"):
    return ValueError(
        f"geometry {chain.geometry.name!r}: travel {float(travel):g} mm at rack {float(rack):g} "
        f"mm is not reachable ({why})"
    )


def partials(chain, theta, rack) -> SimpleNamespace:
    """Chain state and every first and second partial in ``(s, r)`` at ``(theta, rack)``.

    Returns the chain state at order 0 (``matrix``, ``quat``, points) plus,
    as working-precision arrays: ``w_t, w_r`` (n, 3) space-frame rates;
    ``a_tt, a_tr, a_rr`` (n, 3) space-frame ``d w_t/dt``, ``d w_t/dr``,
    ``d w_r/dr``; ``c_t, c_r, c_tt, c_tr, c_rr`` (n, 3) wheel-centre partials.
    ``rack`` None or all zero: the rack partials still come from the chain
    at the design rack position.
    """
    r = None if rack is None or not np.any(rack) else rack
    along_t = chain.evaluate(theta, order=2, rack=r)
    along_r = chain.evaluate(theta, order=2, rack=r, direction=(0.0, 1.0))
    both = chain.evaluate(theta, order=2, rack=r, direction=(1.0, 1.0))
    w_th, w_rh = along_t.omega, along_r.omega
    # Polarisation: the symmetric part of the mixed derivative; the antisymmetric
    # part from the space-frame identity d w_th/d rho - d w_rho/d th = -w_th x w_rho.
    sym = both.alpha - along_t.alpha - along_r.alpha
    anti = -np.cross(w_th, w_rh)
    a_th_rh = 0.5 * (sym + anti)  # d w_theta / d rho
    a_rh_th = 0.5 * (sym - anti)  # d w_rho / d theta
    a_th_th, a_rh_rh = along_t.alpha, along_r.alpha
    c_th, c_rh = along_t.d_wheel_center, along_r.d_wheel_center
    c_th_th, c_rh_rh = along_t.dd_wheel_center, along_r.dd_wheel_center
    c_th_rh = 0.5 * (both.dd_wheel_center - c_th_th - c_rh_rh)
    s_th, s_rh = c_th[:, 2], c_rh[:, 2]
    s_th_th, s_th_rh, s_rh_rh = c_th_th[:, 2], c_th_rh[:, 2], c_rh_rh[:, 2]
    # theta(s, r) from S(theta(s, r), r) = s.
    th_s = 1.0 / s_th
    th_r = -s_rh * th_s
    th_ss = -s_th_th * th_s**3
    th_sr = -(s_th_th * th_r + s_th_rh) * th_s**2
    th_rr = -(s_th_th * th_r**2 + 2.0 * s_th_rh * th_r + s_rh_rh) * th_s

    def col(v):
        return v[:, None]

    out = along_t
    out.w_t = w_th * col(th_s)
    out.w_r = w_th * col(th_r) + w_rh
    out.a_tt = a_th_th * col(th_s**2) + w_th * col(th_ss)
    out.a_tr = w_th * col(th_sr) + col(th_s) * (a_th_th * col(th_r) + a_th_rh)
    out.a_rr = (
        w_th * col(th_rr)
        + col(th_r) * (a_th_th * col(th_r) + a_th_rh)
        + col(th_r) * a_rh_th
        + a_rh_rh
    )
    out.c_t = c_th * col(th_s)
    out.c_r = c_th * col(th_r) + c_rh
    out.c_tt = c_th_th * col(th_s**2) + c_th * col(th_ss)
    out.c_tr = c_th_th * col(th_s * th_r) + c_th_rh * col(th_s) + c_th * col(th_sr)
    out.c_rr = c_th_th * col(th_r**2) + 2.0 * c_th_rh * col(th_r) + c_rh_rh + c_th * col(th_rr)
    return out


def to_body(matrix, w_t, w_r, a_tt, a_tr, a_rr):
    """Body-frame rates and their derivatives from the space-frame ones.

    ``w_b = R^T w``; ``d(R^T w_a)/db = R^T (d w_a/db + w_a x w_b)``.
    """
    mt = np.swapaxes(matrix, -1, -2)

    def body(v):
        return (mt @ v[..., None])[..., 0]

    return (
        body(w_t),
        body(w_r),
        body(a_tt),  # w_t x w_t = 0
        body(a_tr + np.cross(w_t, w_r)),
        body(a_rr),
    )
