"""One entry point for every interpolation method of the study.

``fit_method("quatspline", ...)`` fits the paper's curve
(:class:`~quatspline.QuaternionBSpline`); any name of
:data:`~quatspline.study.studies.peers.PEERS` fits that peer. Both return an
:class:`~quatspline.study.studies.peers.Interpolant` (``f(travel) -> Rotation`` with
``name`` and ``boundary``), so studies loop over methods uniformly.
Travel in mm, rotations as :class:`~scipy.spatial.transform.Rotation`
(arrays: scalar-last quaternions), rates in rad/mm in the body frame.
"""

from __future__ import annotations

from quatspline.fit.end_conditions import BOUNDARIES
from quatspline.spline import QuaternionBSpline
from quatspline.study.studies.peers import PEERS, Interpolant, fit_peer

__all__ = ["METHODS", "QUATSPLINE", "fit_method"]

QUATSPLINE = "quatspline"
#: All method names: the paper's curve first, then the peers.
METHODS = (QUATSPLINE, *PEERS)


def fit_method(
    method: str,
    travel,
    rotations,
    boundary: str | None = None,
    solver: str = "newton",
    start_rate=None,
    end_rate=None,
    **spline_options,
) -> Interpolant:
    """Fit ``method`` to the data points.

    Parameters
    ----------
    method : str
        ``"quatspline"`` or a peer name (:data:`METHODS`).
    travel : array_like, shape (n,)
        Strictly increasing data travels (mm).
    rotations : Rotation or array_like, shape (n, 4)
        Data rotations (arrays scalar-last).
    boundary : str, optional
        For ``"quatspline"``: one of ``"paper"`` (default), ``"natural"``,
        ``"clamped"``, ``"not-a-knot"``. Peers have fixed end conditions:
        leave it None (or pass the peer's own label).
    solver : {"newton", "fixed-point"}
        Control-point solver of ``"quatspline"``; ignored by peers.
    start_rate, end_rate : array_like, shape (3,), optional
        Body-frame end angular velocities (rad/mm) for ``boundary="clamped"``.
    **spline_options
        Further :class:`~quatspline.QuaternionBSpline` arguments (``tol``,
        ``max_iter``, ...) for ``"quatspline"``; peers take none.

    Returns
    -------
    Interpolant
        ``.name`` is ``method``, ``.boundary`` the end condition used; for
        ``"quatspline"``, ``.impl`` is the fitted QuaternionBSpline (iterations,
        residual history).

    Raises
    ------
    ValueError
        For an unknown method (listing the valid ones), a boundary a peer does
        not have, or rates given to a peer.
    ConvergenceError
        If the quatspline solver does not converge.
    """
    if method == QUATSPLINE:
        spline = QuaternionBSpline(
            travel,
            rotations,
            boundary="paper" if boundary is None else boundary,
            solver=solver,
            start_rate=start_rate,
            end_rate=end_rate,
            **spline_options,
        )
        return Interpolant(QUATSPLINE, spline.boundary, spline.times, spline, spline)
    if method not in PEERS:
        raise ValueError(
            f"unknown method {method!r}; expected one of {', '.join(map(repr, METHODS))}"
        )
    peer = fit_peer(method, travel, rotations)
    if boundary is not None and boundary != peer.boundary:
        raise ValueError(
            f"peer {method!r} has the fixed end condition {peer.boundary!r}; "
            f"boundary={boundary!r} applies only to {QUATSPLINE!r} ({', '.join(BOUNDARIES)})"
        )
    if start_rate is not None or end_rate is not None or spline_options:
        raise ValueError(
            f"start_rate/end_rate and spline options apply only to {QUATSPLINE!r}, not {method!r}"
        )
    return peer
