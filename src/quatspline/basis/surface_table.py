r"""Fast evaluation of a :class:`~quatspline.QuaternionSurface`'s rotations.

The same formula as the surface's jets (which stay the differentiable
reference, checked against this module in the tests), arranged as the curve's
:mod:`~quatspline.basis.segment_table`:

* the control curves in rack are KKS curves, so all of them share one segment
  table: the row of control index ``c`` and rack segment ``j`` is
  ``c (nr - 1) + j``; a query evaluates four such rows (the controls
  ``c_{i-1..i+2}(r)`` of its travel segment ``i``) with the curve's code;
* the outer curve's links ``W_m = log(c_{m-1}^-1 c_m)`` depend on the query,
  so the outer product is written out per query: the shortest-arc step, its
  half-angle ``atan2(|v|, |w|)`` scaled by the travel basis, and the product
  of the three exponentials, in columns over blocks of queries.

Quaternions are scalar-last ``(x, y, z, w)``.
"""

from __future__ import annotations

import bisect
import math

import numpy as np

from quatspline.basis.segment_table import (
    SegmentLookup,
    SegmentTable,
    _rotation_from_sin_cos,
    _sin_cos,
    evaluate_point,
)

__all__ = ["SurfaceTable"]

_BLOCK = 4096  # as the curve's table: cache-resident temporaries


class SurfaceTable:
    """Per-segment constants of a fitted surface, and its fast rotations.

    Parameters
    ----------
    travel, rack : ndarray (nt,), (nr,)
        The grids.
    travel_coeffs, rack_coeffs : ndarray (nt - 1, 3, 4), (nr - 1, 3, 4)
        Cumulative basis coefficients in ``u`` per segment of each axis.
    controls : ndarray (nt + 2, nr + 2, 4)
        The control curves' control quaternions (scalar-last).
    links : ndarray (nt + 2, nr + 1, 3)
        Their link rotation vectors (rad).
    """

    def __init__(self, travel, rack, travel_coeffs, rack_coeffs, controls, links):
        self._nr1 = rack.size - 1
        inner = [
            SegmentTable.from_controls(rack, rack_coeffs, controls[c], links[c])._table
            for c in range(controls.shape[0])
        ]
        self._inner = np.ascontiguousarray(np.concatenate(inner))
        outer = np.empty((travel.size - 1, 14))
        outer[:, 0] = travel[:-1]
        outer[:, 1] = 1.0 / np.diff(travel)
        outer[:, 2:] = travel_coeffs.reshape(-1, 12)
        self._outer = outer
        self._travel_segments = SegmentLookup(travel).segments
        self._rack_segments = SegmentLookup(rack).segments
        self._travel_list, self._rack_list = travel.tolist(), rack.tolist()
        self._inner_rows = self._inner.tolist()
        self._outer_rows = outer.tolist()

    def evaluate(self, t, r, out):
        """Write the quaternions (N, 4) at the pairs ``(t, r)`` (inside the grid) into ``out``."""
        ctrl = [np.empty((min(t.size, _BLOCK), 4)) for _ in range(4)]
        for lo in range(0, t.size, _BLOCK):
            tb, rb = t[lo : lo + _BLOCK], r[lo : lo + _BLOCK]
            n = tb.size
            seg = self._travel_segments(tb)
            row = seg * self._nr1 + self._rack_segments(rb)
            for k in range(4):
                g = np.take(self._inner, row + k * self._nr1, axis=0)
                u = (rb - g[:, 0]) * g[:, 1]
                # Tame links (below pi): every half-angle within pi / 2.
                sin_cos = [
                    _sin_cos(
                        g[:, 2 + 4 * m]
                        + u * (g[:, 3 + 4 * m] + u * (g[:, 4 + 4 * m] + u * g[:, 5 + 4 * m]))
                    )
                    for m in range(3)
                ]
                _rotation_from_sin_cos(g, sin_cos, ctrl[k][:n])
            g = np.take(self._outer, seg, axis=0)
            u = (tb - g[:, 0]) * g[:, 1]
            x, y, z, w = (ctrl[0][:n, k] for k in range(4))
            for m in range(3):
                beta = g[:, 2 + 4 * m] + u * (
                    g[:, 3 + 4 * m] + u * (g[:, 4 + 4 * m] + u * g[:, 5 + 4 * m])
                )
                a, b = ctrl[m][:n], ctrl[m + 1][:n]
                nx, ny, nz, c = _scaled_step(a, b, beta)
                x, y, z, w = (
                    w * nx + x * c + y * nz - z * ny,
                    w * ny - x * nz + y * c + z * nx,
                    w * nz + x * ny - y * nx + z * c,
                    w * c - x * nx - y * ny - z * nz,
                )
            out[lo : lo + n, 0], out[lo : lo + n, 1] = x, y
            out[lo : lo + n, 2], out[lo : lo + n, 3] = z, w

    def point(self, t: float, r: float) -> list:
        """The quaternion at one pair inside the grid, on Python floats."""
        tl, rl = self._travel_list, self._rack_list
        i = min(max(bisect.bisect_right(tl, t) - 1, 0), len(tl) - 2)
        j = min(max(bisect.bisect_right(rl, r) - 1, 0), len(rl) - 2)
        rows, nr1 = self._inner_rows, self._nr1
        ctrl = [evaluate_point(rows[(i + k) * nr1 + j], r, 0) for k in range(4)]
        g = self._outer_rows[i]
        u = (t - g[0]) * g[1]
        x, y, z, w = ctrl[0]
        for m in range(3):
            beta = g[2 + 4 * m] + u * (g[3 + 4 * m] + u * (g[4 + 4 * m] + u * g[5 + 4 * m]))
            ax, ay, az, aw = ctrl[m]
            bx, by, bz, bw = ctrl[m + 1]
            # conj(a) b, on the shortest arc (w >= 0)
            sw = aw * bw + ax * bx + ay * by + az * bz
            sx = aw * bx - bw * ax - (ay * bz - az * by)
            sy = aw * by - bw * ay - (az * bx - ax * bz)
            sz = aw * bz - bw * az - (ax * by - ay * bx)
            norm = math.sqrt(sx * sx + sy * sy + sz * sz)
            if norm == 0.0:
                continue
            phi = beta * math.atan2(norm, abs(sw))
            k = math.copysign(math.sin(phi), sw) / norm
            c = math.cos(phi)
            nx, ny, nz = sx * k, sy * k, sz * k
            x, y, z, w = (
                w * nx + x * c + y * nz - z * ny,
                w * ny - x * nz + y * c + z * nx,
                w * nz + x * ny - y * nx + z * c,
                w * c - x * nx - y * ny - z * nz,
            )
        return [x, y, z, w]


def _scaled_step(a, b, beta):
    """``exp(beta log(conj(a) b))`` on the shortest arc, scalar-last columns."""
    ax, ay, az, aw = a[:, 0], a[:, 1], a[:, 2], a[:, 3]
    bx, by, bz, bw = b[:, 0], b[:, 1], b[:, 2], b[:, 3]
    sw = aw * bw + ax * bx + ay * by + az * bz
    sx = aw * bx - bw * ax - (ay * bz - az * by)
    sy = aw * by - bw * ay - (az * bx - ax * bz)
    sz = aw * bz - bw * az - (ax * by - ay * bx)
    norm = np.sqrt(sx * sx + sy * sy + sz * sz)
    sin, cos = _sin_cos(beta * np.arctan2(norm, np.abs(sw)))  # below pi / 2
    # sin(phi) times the unit axis, signed by w (the shortest arc); zero for a zero step.
    k = np.copysign(sin, sw) / np.where(norm == 0.0, 1.0, norm)
    return sx * k, sy * k, sz * k, cos
