"""C text of a map's angular derivatives: the surface evaluated on second-order jets.

The same arithmetic as :mod:`quatspline.rotations.jets` and
:meth:`quatspline.QuaternionSurface._jets` / ``_rate``, on one query: a jet is
``[f, f_t, f_r, f_tt, f_tr, f_rr]``; products by Leibniz's rule, ``exp`` and
``log`` through their power series (coefficients exported bit for bit as
``NAME_jet_series``) or ``log``'s closed form, the four control curves in rack
as jets in ``r``, the outer curve in travel through their shortest-arc links.
``@N@`` is the map's name; the code uses ``NAME_travel``, ``NAME_rack``, the
inner controls and links, the two axes' cumulative bases and ``check_pair``,
``segment_of`` of the map's source.
"""

from __future__ import annotations

from quatspline.export.c_text import array
from quatspline.rotations import jets

__all__ = ["JETS", "series_arrays"]


def series_arrays(name: str) -> str:
    """The power-series coefficients of the jets' ``exp`` (S, C) and ``log`` (G)."""
    return "\n\n".join([
        array(f"static const double {name}_series_s[{jets._S.size}]", jets._S),
        array(f"static const double {name}_series_c[{jets._C.size}]", jets._C),
        array(f"static const double {name}_series_g[{jets._G.size}]", jets._G),
    ])  # fmt: skip


JETS = r"""
/* ------------------------------------------------ jets: [f, f_t, f_r, f_tt, f_tr, f_rr] */
enum { J0, JT, JR, JTT, JTR, JRR };

static void jet_mul(const double a[6], const double b[6], double out[6])
{
    double r[6];
    int k;
    r[0] = a[0] * b[0];
    r[1] = a[1] * b[0] + a[0] * b[1];
    r[2] = a[2] * b[0] + a[0] * b[2];
    r[3] = a[3] * b[0] + 2.0 * a[1] * b[1] + a[0] * b[3];
    r[4] = a[4] * b[0] + a[1] * b[2] + a[2] * b[1] + a[0] * b[4];
    r[5] = a[5] * b[0] + 2.0 * a[2] * b[2] + a[0] * b[5];
    for (k = 0; k < 6; k++)
        out[k] = r[k];
}

static void jet_compose(const double f[6], double p0, double p1, double p2, double out[6])
{
    out[0] = p0;
    out[1] = p1 * f[1];
    out[2] = p1 * f[2];
    out[3] = p2 * f[1] * f[1] + p1 * f[3];
    out[4] = p2 * f[1] * f[2] + p1 * f[4];
    out[5] = p2 * f[2] * f[2] + p1 * f[5];
}

static void jet_dot(double a[][6], double b[][6], double out[6])
{
    double m[6];
    int i, k;
    for (k = 0; k < 6; k++)
        out[k] = 0.0;
    for (i = 0; i < 3; i++) {
        jet_mul(a[i], b[i], m);
        for (k = 0; k < 6; k++)
            out[k] = out[k] + m[k];
    }
}

/* A power series and its first two derivatives at x (Horner). */
static void series(const double *c, int n, double x, double out[3])
{
    double v = 0.0, d1 = 0.0, d2 = 0.0;
    int k;
    for (k = n - 1; k >= 0; k--) {
        d2 = d2 * x + 2.0 * d1;
        d1 = d1 * x + v;
        v = v * x + c[k];
    }
    out[0] = v;
    out[1] = d1;
    out[2] = d2;
}

/* Hamilton product of quaternion jets q[component][slot], scalar-last. */
static void jet_quat_mul(double p[4][6], double q[4][6], double out[4][6])
{
    static const int a[4][4] = {{3, 0, 1, 2}, {3, 0, 1, 2}, {3, 0, 1, 2}, {3, 0, 1, 2}};
    static const int b[4][4] = {{0, 3, 2, 1}, {1, 2, 3, 0}, {2, 1, 0, 3}, {3, 0, 1, 2}};
    static const double sign[4][4] = {{1, 1, 1, -1}, {1, -1, 1, 1}, {1, 1, -1, 1},
                                      {1, -1, -1, -1}};
    double r[4][6], m[6];
    int c, i, k;
    for (c = 0; c < 4; c++) {
        for (i = 0; i < 4; i++) {
            jet_mul(p[a[c][i]], q[b[c][i]], m);
            for (k = 0; k < 6; k++)
                r[c][k] = i == 0 ? m[k] : (sign[c][i] > 0 ? r[c][k] + m[k] : r[c][k] - m[k]);
        }
    }
    for (c = 0; c < 4; c++)
        for (k = 0; k < 6; k++)
            out[c][k] = r[c][k];
}

/* exp of a rotation-vector jet: (u S(x), C(x)), x = |u|^2 (jets.quat_exp). */
static void jet_quat_exp(double u[3][6], double out[4][6])
{
    double x[6], s[6], c[6], vs[3], vc[3];
    int i;
    jet_dot(u, u, x);
    series(@N@_series_s, @NS@, x[0], vs);
    series(@N@_series_c, @NS@, x[0], vc);
    jet_compose(x, vs[0], vs[1], vs[2], s);
    jet_compose(x, vc[0], vc[1], vc[2], c);
    for (i = 0; i < 3; i++)
        jet_mul(u[i], s, out[i]);
    for (i = 0; i < 6; i++)
        out[3][i] = c[i];
}

/* log of a unit-quaternion jet with w > 0: v G(|v|^2) (jets.quat_log). */
static void jet_quat_log(double q[4][6], double out[3][6])
{
    double y[6], g[6], gv[3];
    int i;
    jet_dot(q, q, y);
    if (y[0] <= 0.25) {
        series(@N@_series_g, @NG@, y[0], gv);
    } else {
        const double yy = y[0], z = sqrt(yy), one = 1.0 - yy;
        const double m = z / sqrt(one) - asin(z);
        gv[0] = 2.0 * asin(z) / z;
        gv[1] = m / (z * yy);
        gv[2] = 1.0 / (2.0 * yy * pow(one, 1.5)) - 1.5 * m / (yy * yy * z);
    }
    jet_compose(y, gv[0], gv[1], gv[2], g);
    for (i = 0; i < 3; i++)
        jet_mul(q[i], g, out[i]);
}

static void jet_constant(const double *v, int n, double out[][6])
{
    int i, k;
    for (i = 0; i < n; i++) {
        out[i][0] = v[i];
        for (k = 1; k < 6; k++)
            out[i][k] = 0.0;
    }
}

/* Cumulative basis values and first two derivatives (basis_derivatives, order 2). */
static void basis3(const double *grid, const double (*coeffs)[3][4], int s, double x,
                   double b[3][3])
{
    const double h = grid[s + 1] - grid[s];
    const double u = (x - grid[s]) / h;
    const double inv_h = 1.0 / h;
    int m;
    for (m = 0; m < 3; m++) {
        const double *c = coeffs[s][m];
        b[0][m] = c[0] + u * (c[1] + u * (c[2] + u * c[3]));
        b[1][m] = (c[1] + u * (2.0 * c[2] + u * (3.0 * c[3]))) * inv_h;
        b[2][m] = (2.0 * c[2] + 6.0 * c[3] * u) * (inv_h * inv_h);
    }
}

/* The surface's quaternion jet at (t, r) (QuaternionSurface._jets). */
static void surface_jet(double t, double r, double q[4][6])
{
    const int i = segment_of(@N@_travel, @N@_NT, t), j = segment_of(@N@_rack, @N@_NR, r);
    double bt[3][3], br[3][3], ctrl[4][4][6], e[4][6], w[3][6], gamma[6], step[4][6];
    double conj[4][6];
    int k, m, c, s;
    basis3(@N@_rack, @N@_rack_basis, j, r, br);
    basis3(@N@_travel, @N@_travel_basis, i, t, bt);
    for (k = 0; k < 4; k++) {
        jet_constant(@N@_controls[i + k][j], 4, ctrl[k]);
        for (m = 0; m < 3; m++) {
            jet_constant(@N@_links[i + k][j + m], 3, w);
            for (s = 0; s < 6; s++)
                gamma[s] = 0.0;
            gamma[J0] = br[0][m];
            gamma[JR] = br[1][m];
            gamma[JRR] = br[2][m];
            for (c = 0; c < 3; c++)
                jet_mul(w[c], gamma, w[c]);
            jet_quat_exp(w, e);
            jet_quat_mul(ctrl[k], e, ctrl[k]);
        }
    }
    for (c = 0; c < 4; c++)
        for (s = 0; s < 6; s++)
            q[c][s] = ctrl[0][c][s];
    for (m = 0; m < 3; m++) {
        double sign;
        for (c = 0; c < 4; c++)
            for (s = 0; s < 6; s++)
                conj[c][s] = c == 3 ? ctrl[m][c][s] : -ctrl[m][c][s];
        jet_quat_mul(conj, ctrl[m + 1], step);
        sign = step[3][0] > 0.0 ? 1.0 : (step[3][0] < 0.0 ? -1.0 : 0.0);
        for (c = 0; c < 4; c++)
            for (s = 0; s < 6; s++)
                step[c][s] = step[c][s] * sign;
        jet_quat_log(step, w);
        for (s = 0; s < 6; s++)
            gamma[s] = 0.0;
        gamma[J0] = bt[0][m];
        gamma[JT] = bt[1][m];
        gamma[JTT] = bt[2][m];
        for (c = 0; c < 3; c++)
            jet_mul(w[c], gamma, w[c]);
        jet_quat_exp(w, e);
        jet_quat_mul(q, e, q);
    }
}

/* 2 vec(a b) of two quaternions (slot values), added to out when add. */
static void vec2(const double a[4], const double b[4], int add, double out[3])
{
    const double v[3] = {a[3] * b[0] + a[0] * b[3] + a[1] * b[2] - a[2] * b[1],
                         a[3] * b[1] - a[0] * b[2] + a[1] * b[3] + a[2] * b[0],
                         a[3] * b[2] + a[0] * b[1] - a[1] * b[0] + a[2] * b[3]};
    int k;
    for (k = 0; k < 3; k++)
        out[k] = add ? out[k] + 2.0 * v[k] : 2.0 * v[k];
}

static void slot(double q[4][6], int s, int conjugate, double out[4])
{
    int c;
    for (c = 0; c < 4; c++)
        out[c] = conjugate && c < 3 ? -q[c][s] : q[c][s];
}

/* The angular derivative of order (order_t, order_r) from the jet (QuaternionSurface._rate). */
static void surface_rate(double q[4][6], int order_t, int order_r, int frame, double v[3])
{
    double qc0[4], qx[4], qcy[4], qxy[4];
    int x, y, xy;
    slot(q, J0, 1, qc0);
    if (order_t + order_r == 1) {
        slot(q, order_t == 1 ? JT : JR, 0, qx);
        if (frame == 0)
            vec2(qc0, qx, 0, v);
        else
            vec2(qx, qc0, 0, v);
        return;
    }
    x = order_r == 2 ? JR : JT;
    y = order_t == 2 ? JT : JR;
    xy = order_t == 2 ? JTT : (order_r == 2 ? JRR : JTR);
    slot(q, x, 0, qx);
    slot(q, y, 1, qcy);
    slot(q, xy, 0, qxy);
    if (frame == 0) {
        vec2(qcy, qx, 0, v);
        vec2(qc0, qxy, 1, v);
    } else {
        vec2(qxy, qc0, 0, v);
        vec2(qx, qcy, 1, v);
    }
}
"""
