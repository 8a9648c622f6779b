r"""Non-uniform cubic B-spline basis in cumulative form, per segment.

Data times :math:`T_0 < \dots < T_{n-1}` are extended by three knots at each
end to :math:`T_{-3}, \dots, T_{n+2}`. Control point :math:`j = -1, \dots, n`
carries the order-4 B-spline :math:`B_j` with support :math:`[T_{j-2}, T_{j+2}]`,
and the cumulative basis is :math:`\tilde B_j = \sum_{l \ge j} B_l`.

On segment :math:`i` (:math:`T_i \le t \le T_{i+1}`, :math:`i = 0..n-2`), only
:math:`B_{i-1}, \dots, B_{i+2}` are non-zero, :math:`\tilde B_{i-1} = 1`, and the
curve needs the three cumulative functions :math:`\tilde B_{i-1+m}`,
:math:`m = 1, 2, 3`. They are cubic polynomials in the local parameter
:math:`u = (t - T_i) / (T_{i+1} - T_i)`; this module returns their coefficients
(ascending powers of :math:`u`), built once by the Cox-de Boor recursion carried
out on polynomial coefficients, so evaluation is a Horner step with no
recursion.

For uniform times, :math:`\tilde B_i(T_i) = 5/6` and :math:`\tilde B_{i+1}(T_i) = 1/6`,
the weights of the paper's eq. (12) and (15).
"""

from __future__ import annotations

import numpy as np

__all__ = ["KNOT_EXTENSIONS", "extend_knots", "cumulative_basis", "interpolation_weights"]

KNOT_EXTENSIONS = ("repeat", "mirror")


def extend_knots(times: np.ndarray, extension: str = "repeat") -> np.ndarray:
    """Knot vector ``T_{-3}, ..., T_{n+2}`` (length n + 6) from data times.

    Parameters
    ----------
    times : ndarray, shape (n,)
        Strictly increasing data times, n >= 2.
    extension : {"repeat", "mirror"}
        ``"repeat"`` (default) repeats the end spacings,
        ``T_{-k} = T_0 - k (T_1 - T_0)`` and ``T_{n-1+k} = T_{n-1} + k (T_{n-1} - T_{n-2})``;
        uniform data thus give uniform knots. ``"mirror"`` reflects the
        neighbouring spacings, ``T_{-k} = 2 T_0 - T_k`` (the spacing pattern is
        mirrored at each end; needs n >= 4).
    """
    t = np.asarray(times, dtype=float)
    k = np.arange(1.0, 4.0)
    if extension == "repeat":
        head = t[0] - k[::-1] * (t[1] - t[0])
        tail = t[-1] + k * (t[-1] - t[-2])
    elif extension == "mirror":
        if t.size < 4:
            raise ValueError("knot extension 'mirror' needs at least 4 data points")
        head = 2.0 * t[0] - t[3:0:-1]
        tail = 2.0 * t[-1] - t[-2:-5:-1]
    else:
        raise ValueError(f"unknown knot extension {extension!r}; expected one of {KNOT_EXTENSIONS}")
    return np.concatenate([head, t, tail])


def _bspline_polys(knots: np.ndarray) -> list:
    """Order-4 B-splines non-zero on each segment, as cubics in u.

    Returns ``polys[l][power]``, arrays (n - 1,): the coefficient of
    ``u**power`` of ``B_{i-1+l}`` on segment ``i``.
    """
    nseg = knots.size - 7
    # Knot window around each segment: kw[d] = knots[a + d - 2], d = 0..5, where
    # knots[a] = T_i starts segment i; t = T_i + h u with h = T_{i+1} - T_i.
    kw = [knots[d : d + nseg] for d in range(1, 7)]
    h = kw[3] - kw[2]
    # polys[r][p] holds the u**p coefficient of N_{b,k}, b = a - k + 1 + r; only
    # the powers p < k that can be non-zero are stored.
    polys = [[np.ones(nseg)]]
    for k in range(2, 5):
        new = []
        for r in range(k):
            d = 2 - k + 1 + r  # window index of knot b
            terms = []  # (offset + slope u) * poly, in the order they are summed
            if r >= 1:  # (t - T_b) / (T_{b+k-1} - T_b) * N_{b,k-1}
                den = kw[d + k - 1] - kw[d]
                terms.append(((kw[2] - kw[d]) / den, h / den, polys[r - 1]))
            if r <= k - 2:  # (T_{b+k} - t) / (T_{b+k} - T_{b+1}) * N_{b+1,k-1}
                den = kw[d + k] - kw[d + 1]
                terms.append(((kw[d + k] - kw[2]) / den, -h / den, polys[r]))
            new.append(_sum_linear(terms, k))
        polys = new
    return polys


def _sum_linear(terms, k):
    """Coefficients (k powers) of ``sum (offset + slope u) * poly`` over ``terms``."""
    out = [None] * k
    for offset, slope, poly in terms:
        for shift, factor in ((0, offset), (1, slope)):
            for p, c in enumerate(poly):
                part = factor * c
                out[p + shift] = part if out[p + shift] is None else out[p + shift] + part
    return out


def cumulative_basis(knots: np.ndarray) -> np.ndarray:
    """Cumulative basis ``B~_{i-1+m}``, m = 1, 2, 3, on every segment.

    Parameters
    ----------
    knots : ndarray, shape (n + 6,)
        Extended knot vector from :func:`extend_knots`.

    Returns
    -------
    ndarray, shape (n - 1, 3, 4)
        ``[i, m - 1, p]`` is the coefficient of ``u**p`` of ``B~_{i-1+m}`` on
        segment ``i``, with ``u = (t - T_i) / (T_{i+1} - T_i)``.
    """
    polys = _bspline_polys(np.asarray(knots, dtype=float))
    out = np.empty((polys[0][0].size, 3, 4))
    for p in range(4):
        # B~_{i-1+m} = sum_{l >= m} B_{i-1+l}, summed from the last (as a reversed cumsum).
        out[:, 2, p] = polys[3][p]
        np.add(polys[2][p], out[:, 2, p], out=out[:, 1, p])
        np.add(polys[1][p], out[:, 1, p], out=out[:, 0, p])
    return out


def interpolation_weights(cumulative: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Weights ``a_i = B~_i(T_i)`` and ``b_i = B~_{i+1}(T_i)`` for i = 0..n-1.

    The interpolation condition at ``T_i`` is
    ``q_{i-1} (q_{i-1}^-1 q_i)^{a_i} (q_i^-1 q_{i+1})^{b_i} = Q_i`` (paper eq. 11).
    The last point is taken at ``u = 1`` of the last segment.
    """
    c = np.asarray(cumulative)
    a = np.append(c[:, 0, 0], c[-1, 1, :].sum())
    b = np.append(c[:, 1, 0], c[-1, 2, :].sum())
    return a, b
