"""C99 source and header of a 1-D table: the curve, its rates, the wheel centre, alignment.

The C functions repeat the library's own arithmetic operation for operation,
so a correctly rounding compiler without value-changing optimisations
(``-ffast-math``, FMA contraction: gcc's ``-std=c99`` turns contraction off)
gives the library's numbers bit for bit on the same libm:

* ``NAME_rotation`` and ``NAME_rate`` (order 1, body frame): the per-point
  path of :mod:`quatspline.basis.segment_table` (:func:`evaluate_point`) on the
  curve's segment table, exported as ``NAME_segments``;
* ``NAME_rate`` (order 2, or the space frame): the reference kernel
  :func:`quatspline.basis.segment.evaluate` on the cumulative basis
  ``NAME_basis`` and the links;
* ``NAME_wheel_center``: scipy's piecewise-polynomial evaluation (``PPoly``)
  of the wheel-centre cubic, ``NAME_wheel_center_coefficients``;
* ``NAME_alignment``: camber and toe of the spin axis carried by the rotation,
  :meth:`quatspline.suspension.SuspensionCorner.alignment_deg`'s formulas.

The spline's own arrays (times, knots, controls, links) are exported too, as
``const double`` data with the header's declarations.
"""

from __future__ import annotations

import numpy as np

from quatspline import __version__
from quatspline.export.c_curve_header import ALIGN_DATA, ALIGN_DECL, HEADER, WC_DATA, WC_DECL
from quatspline.export.c_text import ALIGN_BODY, array, fill, macro

__all__ = ["C_BODY", "ROTATION_AT", "curve_sources"]

_ROW = 31  # columns of a segment-table row (quatspline.basis.segment_table)

#: One segment row's rotation (shared with the maps' control curves).
ROTATION_AT = r"""
/* The rotation on segment row g (segment_table.evaluate_point, order 0). */
static void rotation_at(const double *g, double t, double q[4])
{
    const double u = (t - g[0]) * g[1];
    const double p1 = g[2] + u * (g[3] + u * (g[4] + u * g[5]));
    const double p2 = g[6] + u * (g[7] + u * (g[8] + u * g[9]));
    const double p3 = g[10] + u * (g[11] + u * (g[12] + u * g[13]));
    const double s1 = sin(p1), c1 = cos(p1), s2 = sin(p2), c2 = cos(p2);
    const double s3 = sin(p3), c3 = cos(p3);
    const double n3x = g[24], n3y = g[25], n3z = g[26];
    const double ss = s1 * s2, cs = c1 * s2, sc = s1 * c2;
    /* exp(phi_1 n_1) exp(phi_2 n_2), then times exp(phi_3 n_3), then q_{i-1} times it */
    const double w = c1 * c2 - ss * g[27];
    const double vx = sc * g[18] + cs * g[21] + ss * g[28];
    const double vy = sc * g[19] + cs * g[22] + ss * g[29];
    const double vz = sc * g[20] + cs * g[23] + ss * g[30];
    const double w3 = w * c3 - s3 * (vx * n3x + vy * n3y + vz * n3z);
    const double x3 = c3 * vx + s3 * (w * n3x + vy * n3z - vz * n3y);
    const double y3 = c3 * vy + s3 * (w * n3y + vz * n3x - vx * n3z);
    const double z3 = c3 * vz + s3 * (w * n3z + vx * n3y - vy * n3x);
    const double px = g[14], py = g[15], pz = g[16], pw = g[17];
    q[0] = pw * x3 + px * w3 + py * z3 - pz * y3;
    q[1] = pw * y3 - px * z3 + py * w3 + pz * x3;
    q[2] = pw * z3 + px * y3 - py * x3 + pz * w3;
    q[3] = pw * w3 - px * x3 - py * y3 - pz * z3;
}
"""

#: The evaluation code, the same for every curve (``@N@`` is the name).
C_BODY = ROTATION_AT + r"""
/* Segment i of t: bisect_right(times, t) - 1, clipped to the end segments. */
static int segment_of(double t)
{
    int lo = 0, hi = @N@_N;
    while (lo < hi) {
        const int mid = (lo + hi) / 2;
        if (t < @N@_times[mid])
            hi = mid;
        else
            lo = mid + 1;
    }
    lo -= 1;
    if (lo < 0)
        lo = 0;
    if (lo > @N@_N - 2)
        lo = @N@_N - 2;
    return lo;
}

static int finish(int status, double *v, int n)
{
    int k;
@OVERFLOW@    if (status != @N@_OK)
        for (k = 0; k < n; k++)
            v[k] = NAN;
    return status;
}

/* The body angular velocity on segment row g (segment_table.evaluate_point, order 1). */
static void body_rate_at(const double *g, double t, double v[3])
{
    const double u = (t - g[0]) * g[1];
    const double p2 = g[6] + u * (g[7] + u * (g[8] + u * g[9]));
    const double p3 = g[10] + u * (g[11] + u * (g[12] + u * g[13]));
    const double s2 = sin(p2), c2 = cos(p2), s3 = sin(p3), c3 = cos(p3);
    const double inv_h = g[1];
    const double k1 = 2.0 * (g[3] + u * (2.0 * g[4] + u * (3.0 * g[5]))) * inv_h;
    const double k2 = 2.0 * (g[7] + u * (2.0 * g[8] + u * (3.0 * g[9]))) * inv_h;
    const double k3 = 2.0 * (g[11] + u * (2.0 * g[12] + u * (3.0 * g[13]))) * inv_h;
    const double n3x = g[24], n3y = g[25], n3z = g[26];
    const double e = 2.0 * k1 * s2;
    const double p = e * c2, q = e * s2;
    const double a = k1 - q, b = q * g[27] + k2;
    const double vx = a * g[18] + p * g[28] + b * g[21];
    const double vy = a * g[19] + p * g[29] + b * g[22];
    const double vz = a * g[20] + p * g[30] + b * g[23];
    const double k = -2.0 * s3;
    const double tx = k * (n3y * vz - n3z * vy);
    const double ty = k * (n3z * vx - n3x * vz);
    const double tz = k * (n3x * vy - n3y * vx);
    v[0] = vx + c3 * tx - s3 * (n3y * tz - n3z * ty) + k3 * n3x;
    v[1] = vy + c3 * ty - s3 * (n3z * tx - n3x * tz) + k3 * n3y;
    v[2] = vz + c3 * tz - s3 * (n3x * ty - n3y * tx) + k3 * n3z;
}

static void cross(const double a[3], const double b[3], double out[3])
{
    out[0] = a[1] * b[2] - a[2] * b[1];
    out[1] = a[2] * b[0] - a[0] * b[2];
    out[2] = a[0] * b[1] - a[1] * b[0];
}

/* R(q) v (sign = 1) or R(q)^T v (sign = -1), as quaternion.rotate and rotate_inv. */
static void rotate(const double q[4], double sign, const double v[3], double out[3])
{
    const double u[3] = {sign * q[0], sign * q[1], sign * q[2]};
    double t[3], c[3];
    int k;
    cross(u, v, t);
    for (k = 0; k < 3; k++)
        t[k] = 2.0 * t[k];
    cross(u, t, c);
    for (k = 0; k < 3; k++)
        out[k] = v[k] + q[3] * t[k] + c[k];
}

static void quat_mul(const double p[4], const double q[4], double out[4])
{
    const double x = p[3] * q[0] + p[0] * q[3] + p[1] * q[2] - p[2] * q[1];
    const double y = p[3] * q[1] - p[0] * q[2] + p[1] * q[3] + p[2] * q[0];
    const double z = p[3] * q[2] + p[0] * q[1] - p[1] * q[0] + p[2] * q[3];
    const double w = p[3] * q[3] - p[0] * q[0] - p[1] * q[1] - p[2] * q[2];
    out[0] = x;
    out[1] = y;
    out[2] = z;
    out[3] = w;
}

/* The reference kernel (segment.evaluate) at one point of segment s: the rotation q,
 * the body angular velocity w and, for order 2, its derivative w1. */
static void reference(int s, double t, int order, double q[4], double w[3], double w1[3])
{
    const double h = @N@_times[s + 1] - @N@_times[s];
    const double u = (t - @N@_times[s]) / h;
    const double inv_h = 1.0 / h;
    double f[3][4], d[3][3], d1[3][3], y0[3], y1[3], c[3];
    int m, k;
    for (m = 0; m < 3; m++) {
        const double *b = @N@_basis[s][m];
        const double *l = @N@_links[s + m];
        const double b0 = b[0] + u * (b[1] + u * (b[2] + u * b[3]));
        const double b1 = (b[1] + u * (2.0 * b[2] + u * (3.0 * b[3]))) * inv_h;
        const double b2 = (2.0 * b[2] + 6.0 * b[3] * u) * (inv_h * inv_h);
        const double theta2 = l[0] * l[0] + l[1] * l[1] + l[2] * l[2];
        const double x2 = b0 * b0 * theta2;
        double cc, kk;
        if (x2 < 1e-6) { /* series of cos(x/2) and sin(x/2)/x */
            cc = 1.0 - x2 / 8.0 + x2 * x2 / 384.0;
            kk = (0.5 - x2 / 48.0 + x2 * x2 / 3840.0) * b0;
        } else {
            const double x = sqrt(x2);
            cc = cos(0.5 * x);
            kk = sin(0.5 * x) / x * b0;
        }
        for (k = 0; k < 3; k++) {
            f[m][k] = l[k] * kk;
            d[m][k] = b1 * l[k];
            d1[m][k] = b2 * l[k];
        }
        f[m][3] = cc;
    }
    quat_mul(@N@_controls[s], f[0], q);
    quat_mul(q, f[1], q);
    quat_mul(q, f[2], q);
    for (k = 0; k < 3; k++) {
        w[k] = d[0][k];
        w1[k] = d1[0][k];
    }
    for (m = 1; m < 3; m++) {
        rotate(f[m], -1.0, w, y0);
        if (order >= 2) {
            rotate(f[m], -1.0, w1, y1);
            cross(y0, d[m], c);
            for (k = 0; k < 3; k++)
                w1[k] = y1[k] + c[k] + d1[m][k];
        }
        for (k = 0; k < 3; k++)
            w[k] = y0[k] + d[m][k];
    }
}

int @N@_rotation(double t, double q[4])
{
    const int status = check_time(t);
    if (status == @N@_OK)
        rotation_at(@N@_segments[segment_of(t)], t, q);
    return finish(status, q, 4);
}

int @N@_rate(double t, int order, int frame, double v[3])
{
    int status = @N@_ERR_ARGUMENT;
    if ((order == 1 || order == 2) && (frame == 0 || frame == 1))
        status = check_time(t);
    if (status == @N@_OK) {
        const int s = segment_of(t);
        if (order == 1 && frame == 0) {
            body_rate_at(@N@_segments[s], t, v);
        } else {
            double q[4], w[3], w1[3];
            int k;
            reference(s, t, order, q, w, w1);
            if (frame == 1)
                rotate(q, 1.0, order == 1 ? w : w1, v);
            else
                for (k = 0; k < 3; k++)
                    v[k] = w1[k];
        }
    }
    return finish(status, v, 3);
}
"""

_WC_BODY = r"""
int @N@_wheel_center(double t, int order, double c[3])
{
    int status = @N@_ERR_ARGUMENT;
    if (order >= 0 && order <= 2)
        status = check_time(t);
    if (status == @N@_OK) { /* scipy's PPoly evaluation, term by term */
        const int i = segment_of(t);
        const double s = t - @N@_times[i];
        int j, kp, k;
        for (j = 0; j < 3; j++) {
            double res = 0.0, z = 1.0;
            for (kp = 0; kp < 4; kp++) {
                double prefactor = 1.0;
                if (kp < order)
                    continue;
                for (k = kp; k > kp - order; k--)
                    prefactor *= k;
                res = res + @N@_wheel_center_coefficients[3 - kp][i][j] * z * prefactor;
                if (kp < 3)
                    z *= s;
            }
            c[j] = res;
        }
    }
    return finish(status, c, 3);
}
"""

_ALIGN_BODY = fill(ALIGN_BODY, {"PARAMS": "double t", "ARGS": "t"})

_CHECK_CLOSED = """
static int check_time(double t)
{
    if (!isfinite(t))
        return @N@_ERR_NONFINITE;
    if (t < @N@_times[0] || t > @N@_times[@N@_N - 1])
        return @N@_ERR_RANGE;
    return @N@_OK;
}
"""

_CHECK_OPEN = """
static int check_time(double t)
{
    return isfinite(t) ? @N@_OK : @N@_ERR_NONFINITE;
}
"""

_OVERFLOW = """    if (status == @N@_OK)
        for (k = 0; k < n; k++)
            if (!isfinite(v[k]))
                status = @N@_ERR_OVERFLOW;
"""


def curve_sources(curve, name: str) -> dict[str, str]:
    """``{"NAME.h": header, "NAME.c": source}`` of a :class:`~quatspline.export.inputs.Curve`."""
    s = curve.spline
    t = s.times
    extrapolate = bool(s.extrapolate)
    has_wc, has_align = curve.position is not None, curve.spin_axis is not None
    if extrapolate:
        where = (
            "the table extrapolates (@N@_EXTRAPOLATE 1): beyond [@N@_T_MIN, @N@_T_MAX] the\n"
            " * end segments' polynomials continue, as the spline's extrapolate=True."
        )
    else:
        where = (
            "the table does not extrapolate (@N@_EXTRAPOLATE 0): t outside\n"
            " * [@N@_T_MIN, @N@_T_MAX] returns @N@_ERR_RANGE, as the spline's ValueError."
        )
    values = {
        "VERSION": __version__,
        "SOURCE": curve.source.replace("*/", "* /"),
        "POINTS": str(t.size),
        "TMIN": f"{t[0]:g}",
        "TMAX": f"{t[-1]:g}",
        "BOUNDARY": s.boundary,
        "RANGE": where,
        "GUARD": f"{name.upper()}_H_QUATSPLINE",
        "CTMIN": macro(t[0]),
        "CTMAX": macro(t[-1]),
        "EXTRAPOLATE": str(int(extrapolate)),
        "HAS_WC": str(int(has_wc)),
        "HAS_ALIGN": str(int(has_align)),
        "WC_DECL": WC_DECL if has_wc else "",
        "ALIGN_DECL": ALIGN_DECL if has_align else "",
        "WC_DATA": WC_DATA if has_wc else "",
        "ALIGN_DATA": ALIGN_DATA if has_align else "",
        "OVERFLOW": _OVERFLOW if extrapolate else "",
    }
    header = fill(fill(HEADER, values), {"N": name})
    table = s._fast._table
    if table.shape != (t.size - 1, _ROW):
        raise ValueError(f"unexpected segment table of shape {table.shape}")
    data = [
        array(f"const double {name}_times[{name}_N]", t),
        array(f"const double {name}_knots[{name}_N + 6]", s.knots),
        array(f"const double {name}_controls[{name}_N + 2][4]", s._controls),
        array(f"const double {name}_links[{name}_N + 1][3]", s._links),
        array(f"const double {name}_segments[{name}_N - 1][31]", table),
        array(f"const double {name}_basis[{name}_N - 1][3][4]", s._coeffs),
    ]
    if has_wc:
        c = np.asarray(curve.position.c, dtype=float)
        if not np.array_equal(curve.position.x, t) or c.shape != (4, t.size - 1, 3):
            raise ValueError("the wheel-centre cubic does not share the curve's knots")
        data.append(array(f"const double {name}_wheel_center_coefficients[4][{name}_N - 1][3]", c))
    if has_align:
        data.append(array(f"const double {name}_spin_axis[3]", curve.spin_axis))
    body = (_CHECK_OPEN if extrapolate else _CHECK_CLOSED) + C_BODY
    body += (_WC_BODY if has_wc else "") + (_ALIGN_BODY if has_align else "")
    source = (
        f"/* {name}.c: generated by quatspline {__version__} (`quatspline export`); see "
        f"{name}.h. Do not edit. */\n#include \"{name}.h\"\n\n#include <math.h>\n\n"
        + "\n\n".join(data)
        + "\n"
        + fill(fill(body, {"OVERFLOW": values["OVERFLOW"]}), {"N": name})
    )
    return {f"{name}.h": header, f"{name}.c": source}
