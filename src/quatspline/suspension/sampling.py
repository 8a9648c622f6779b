"""Reference data products: the dense truth table and the look-up-table data points.

* :func:`truth_table` -- ``n_samples`` uniform in travel (the paper's 500-member
  comparison set) with rotation, exact rates and wheel centre;
* :func:`constant_angle_travel` -- data-point travels with equal rotation angle
  between successive points (the paper's Fig. 2 choice), non-uniform in travel;
* :func:`uniform_travel` -- uniformly spaced data-point travels;
* :func:`datapoints_table` -- the look-up table at given travels.

The two tables are pandas DataFrames (pandas comes with the ``study`` extra);
everything else here needs only numpy and scipy.

Quaternion columns are scalar-last ``(qx, qy, qz, qw)`` of the upright
rotation from its design pose, with the sign continuous along travel and
``qw >= 0`` at (the sample closest to) travel 0. Angles between rotations use
``2 atan2(|v|, |w|)`` of the relative quaternion, never ``arccos``.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from scipy.spatial.transform import Rotation

from quatspline.errors import ConvergenceError
from quatspline.metrics import successive_angles
from quatspline.rotations.quaternion import continuous_signs
from quatspline.suspension.kinematics import DoubleWishbone, State

if TYPE_CHECKING:
    import pandas as pd

__all__ = [
    "TRUTH_COLUMNS",
    "DATAPOINT_COLUMNS",
    "constant_angle_travel",
    "continuous_quaternions",
    "datapoints_table",
    "truth_table",
    "uniform_travel",
]

#: Columns of :func:`truth_table`, in order.
TRUTH_COLUMNS = (
    "travel_mm",
    *("qx", "qy", "qz", "qw"),
    *("wx_body", "wy_body", "wz_body", "ax_body", "ay_body", "az_body"),
    *("wx_space", "wy_space", "wz_space", "ax_space", "ay_space", "az_space"),
    *("wc_x", "wc_y", "wc_z", "wc_vx", "wc_vy", "wc_vz"),
    *("camber_deg", "toe_deg"),
)
#: Columns of :func:`datapoints_table`: the first six, then the rest of the truth columns.
DATAPOINT_COLUMNS = (*TRUTH_COLUMNS[:5], "angle_to_next_rad", *TRUTH_COLUMNS[5:])


def _check_range(model: DoubleWishbone, travel_range) -> tuple[float, float]:
    try:
        lo, hi = (float(x) for x in travel_range)
    except (TypeError, ValueError):
        raise ValueError(f"travel_range must be two numbers, got {travel_range!r}") from None
    if not (np.isfinite(lo) and np.isfinite(hi) and lo < hi):
        raise ValueError(f"travel_range must be finite with min < max, got ({lo}, {hi})")
    if model is not None:
        model._travel(np.array([lo, hi]))  # ValueError naming the reachable range
    return lo, hi


def _check_count(n, what: str) -> int:
    if isinstance(n, bool) or not isinstance(n, int | np.integer) or n < 2:
        raise ValueError(f"{what} must be an integer >= 2, got {n!r}")
    return int(n)


def continuous_quaternions(travel: np.ndarray, rotation: Rotation) -> np.ndarray:
    """Scalar-last quaternions with a sign continuous along increasing travel.

    The sample closest to travel 0 gets ``qw >= 0``; going outwards each
    quaternion is flipped if its dot product with its neighbour is negative.
    """
    order = np.argsort(travel, kind="stable")
    q = continuous_signs(rotation.as_quat()[order])  # continuous up to one global sign
    k0 = int(np.argmin(np.abs(np.asarray(travel)[order])))
    if q[k0, 3] < 0.0:
        q = -q
    out = np.empty_like(q)
    out[order] = q
    return out


def _state_columns(st: State) -> dict[str, np.ndarray]:
    q = continuous_quaternions(st.travel, st.rotation)
    cols = {"travel_mm": st.travel}
    cols.update(zip(("qx", "qy", "qz", "qw"), q.T, strict=True))
    for name, arr in [
        ("w{}_body", st.omega_body),
        ("a{}_body", st.alpha_body),
        ("w{}_space", st.omega_space),
        ("a{}_space", st.alpha_space),
        ("wc_{}", st.wheel_center),
        ("wc_v{}", st.wheel_center_velocity),
    ]:
        cols.update({name.format(ax): arr[:, i] for i, ax in enumerate("xyz")})
    cols["camber_deg"] = st.camber_deg
    cols["toe_deg"] = st.toe_deg
    return cols


def _attrs(model: DoubleWishbone) -> dict:
    g = model.geometry
    return {
        "geometry": g.name,
        "source": g.source,
        "units_published": g.units_published,
        "travel_limits_mm": tuple(model.travel_limits()),
        "quaternion_order": "xyzw",
        "rate_units": "rad/mm, rad/mm^2",
    }


def truth_table(
    model: DoubleWishbone, travel_range=(-80.0, 80.0), n_samples: int = 500
) -> pd.DataFrame:
    """Dense exact reference: ``n_samples`` travels uniform on ``travel_range`` (mm).

    Parameters
    ----------
    model : SuspensionCorner
        The exact model (:class:`DoubleWishbone` or :class:`MacPhersonStrut`).
    travel_range : tuple of float, optional
        ``(min, max)`` travel (mm), inside the model's travel limits.
    n_samples : int, optional
        Samples, both ends included.

    Returns
    -------
    pandas.DataFrame
        Columns :data:`TRUTH_COLUMNS`: travel (mm); scalar-last quaternion
        (continuous sign); body and space angular velocity (rad/mm) and
        acceleration (rad/mm^2); wheel centre (mm) and its travel derivative;
        camber and toe (deg). ``attrs`` holds the geometry name and source.
    """
    import pandas as pd  # the tables need the study extra; the rest of the package does not

    lo, hi = _check_range(model, travel_range)
    n = _check_count(n_samples, "n_samples")
    travel = np.linspace(lo, hi, n)
    df = pd.DataFrame(_state_columns(model.state(travel)), columns=list(TRUTH_COLUMNS))
    df.attrs.update(_attrs(model))
    return df


def uniform_travel(n: int, travel_range=(-80.0, 80.0)) -> np.ndarray:
    """``n`` uniformly spaced travels (mm) including both ends of ``travel_range``.

    Parameters
    ----------
    n : int
        Number of travels (at least 2).
    travel_range : tuple of float, optional
        ``(min, max)`` travel (mm).

    Returns
    -------
    ndarray, shape (n,)
        The travels (mm).
    """
    lo, hi = _check_range(None, travel_range)
    return np.linspace(lo, hi, _check_count(n, "n"))


def _spread(angles: np.ndarray) -> float:
    mean = float(np.mean(angles))
    return float(np.max(np.abs(angles - mean)) / mean)


def constant_angle_travel(
    model: DoubleWishbone,
    n: int,
    travel_range=(-80.0, 80.0),
    rtol: float = 1e-12,
    max_iter: int = 30,
) -> np.ndarray:
    """Travels (mm) with equal rotation angle between successive upright orientations.

    Solves ``angle(R(t_i), R(t_{i+1})) = h`` for ``i = 0..n-2`` with fixed ends
    ``t_0, t_{n-1}`` for the ``n - 2`` interior travels and the common angle
    ``h`` by Newton's method, with the exact derivatives
    ``d angle / d t_{i+1} = u_i . w_b(t_{i+1})`` and
    ``d angle / d t_i = -u_i . w_b(t_i)`` (``u_i`` the unit axis of
    ``R_i^-1 R_{i+1}``, ``w_b`` the body rate). The initial guess equalises the
    cumulative chord angle of a fine uniform sampling.

    Parameters
    ----------
    model : DoubleWishbone
        The exact model.
    n : int
        Number of points (>= 2), both ends included.
    travel_range : (float, float)
        Travel interval in mm, inside ``model.travel_limits()``.
    rtol : float
        Required ``max_i |angle_i / mean - 1|``, measured with
        :func:`quatspline.metrics.successive_angles` on ``model.pose(travel)``.
    max_iter : int
        Newton iterations.

    Returns
    -------
    ndarray, shape (n,)
        Strictly increasing travels, exactly ``travel_range`` at the ends.

    Raises
    ------
    ConvergenceError
        If the spread is still above ``rtol`` after ``max_iter`` iterations
        (e.g. ``rtol`` below the rounding floor of the angle).
    """
    lo, hi = _check_range(model, travel_range)
    n = _check_count(n, "n")
    if not (np.isfinite(rtol) and rtol > 0.0):
        raise ValueError(f"rtol must be a positive number, got {rtol!r}")
    if n == 2:
        return np.array([lo, hi])
    fine = np.linspace(lo, hi, max(2001, 20 * n))
    cum = np.concatenate([[0.0], np.cumsum(successive_angles(model.rotation(fine)))])
    t = np.interp(np.linspace(0.0, cum[-1], n), cum, fine)
    t[0], t[-1] = lo, hi
    history = []
    for it in range(max_iter + 1):
        st = model.state(t)
        rel = st.rotation[:-1].inv() * st.rotation[1:]
        rotvec = rel.as_rotvec()
        phi = successive_angles(st.rotation)
        spread = _spread(phi)
        history.append(spread)
        if spread <= rtol:
            return t
        if it == max_iter:
            break
        u = rotvec / np.linalg.norm(rotvec, axis=1)[:, None]
        t = equal_angle_step(t, phi, u, st.omega_body)
    raise ConvergenceError(
        f"constant-angle travels: spread {spread:.3g} > rtol {rtol:g} after {max_iter} "
        f"Newton iterations (n={n}, angle {np.mean(phi):.3g} rad)",
        iterations=max_iter,
        residual=spread,
        history=history,
    )


def equal_angle_step(t, phi, axes, omega_body):
    """One Newton step of ``angle_i = h`` (all i) for the interior travels and ``h``.

    ``t`` (n,) travels (mm), ``phi`` (n - 1,) angles (rad) between successive
    orientations, ``axes`` (n - 1, 3) the unit axes of those relative rotations,
    ``omega_body`` (n, 3) body rates (rad/mm) at ``t``: ``d phi_i / d t_{i+1} =
    u_i . w(t_{i+1})`` and ``d phi_i / d t_i = -u_i . w(t_i)``. Returns the new
    travels, with the step halved until they are strictly increasing; the ends
    stay where they are.
    """
    n = t.size
    rows = np.arange(n - 1)
    d_next = np.einsum("ij,ij->i", axes, omega_body[1:])
    d_prev = -np.einsum("ij,ij->i", axes, omega_body[:-1])
    h = float(np.mean(phi))
    # unknowns: t_1..t_{n-2} (columns 0..n-3), h (column n-2)
    jac = sp.coo_array(
        (
            np.concatenate([d_next[:-1], d_prev[1:], -np.ones(n - 1)]),
            (
                np.concatenate([rows[:-1], rows[1:], rows]),
                np.concatenate([rows[:-1], rows[:-1], np.full(n - 1, n - 2)]),
            ),
        ),
        shape=(n - 1, n - 1),
    )
    dt = np.atleast_1d(spla.spsolve(jac.tocsc(), -(phi - h)))[:-1]
    for _ in range(60):  # keep the travels strictly increasing (damped step)
        cand = t.copy()
        cand[1:-1] += dt
        if np.all(np.diff(cand) > 0.0):
            break
        dt = 0.5 * dt
    return cand


def datapoints_table(model: DoubleWishbone, travel) -> pd.DataFrame:
    """Look-up table at strictly increasing ``travel`` values (mm).

    Parameters
    ----------
    model : SuspensionCorner
        The exact model (:class:`DoubleWishbone` or :class:`MacPhersonStrut`).
    travel : array_like, shape (n,)
        Strictly increasing travels (mm), at least 2.

    Returns
    -------
    pandas.DataFrame
        Columns :data:`DATAPOINT_COLUMNS`: ``travel_mm, qx, qy, qz, qw,
        angle_to_next_rad`` (rad, NaN in the last row) and then the remaining
        truth columns (exact body/space rates -- the clamped spline boundary
        needs ``w_body`` at the ends --, wheel centre, camber, toe).
    """
    import pandas as pd  # the tables need the study extra; the rest of the package does not

    t = np.asarray(travel, dtype=float)
    if t.ndim != 1 or t.size < 2:
        raise ValueError(f"travel must be a 1-D array of at least 2 values, got shape {t.shape}")
    if np.all(np.isfinite(t)) and np.any(np.diff(t) <= 0.0):
        k = int(np.flatnonzero(np.diff(t) <= 0.0)[0])
        raise ValueError(
            f"travel must be strictly increasing; travel[{k + 1}] = {t[k + 1]!r} "
            f"<= travel[{k}] = {t[k]!r}"
        )
    st = model.state(t)
    cols = _state_columns(st)
    cols["angle_to_next_rad"] = np.append(successive_angles(st.rotation), np.nan)
    df = pd.DataFrame(cols, columns=list(DATAPOINT_COLUMNS))
    df.attrs.update(_attrs(model))
    return df
