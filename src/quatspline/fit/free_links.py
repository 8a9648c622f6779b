r"""Free-link Newton: the interpolation problem with links that may exceed pi.

The curve on segment ``i`` is ``q_{i-1} exp(B~_i w_i) exp(B~_{i+1} w_{i+1})
exp(B~_{i+2} w_{i+2})``; the formula holds for any link vectors ``w_c`` in
R^3, also beyond pi rad. The shortest-arc solvers of :mod:`quatspline.fit`
derive each link from its two control points, ``w_c = log(q_{c-1}^{-1} q_c)``
with ``|w_c| <= pi``, and so cannot represent curves whose control polygon
turns by more than pi between neighbours (random rotations, large knot
ratios). Here the links are unknowns of their own (the *lifted* system):

* unknowns: the control quaternions ``q_{-1} .. q_n`` (right perturbation
  ``q_c <- q_c exp(x_c)``) and the links ``w_0 .. w_n`` (additive,
  ``w_c <- w_c + dw_c``);
* equations: consistency ``e_c = log(exp(-w_c) q_{c-1}^{-1} q_c) = 0``
  (c = 0..n), interpolation ``r_i = log(Q_i^{-1} q_{i-1} exp(a_i w_i)
  exp(b_i w_{i+1})) = 0`` (i = 0..n-1), one end condition at each end
  (:class:`quatspline.fit.end_conditions.EndCondition`, written in the links). Only the
  residuals take the shortest arc.

With ``M_c = exp(-w_c) q_{c-1}^{-1} q_c``, ``D_c = q_{c-1}^{-1} q_c``,
``A = exp(a_i w_i)``, ``B = exp(b_i w_{i+1})`` the Jacobian blocks are, up to
the common left factor ``J_r^{-1}`` of each block row (left out: it does not
change the Newton step since ``J_r(r) r = r``)::

    d e_c = -R(D_c)^T x_{c-1} + x_c - R(M_c)^T J_r(w_c) dw_c
    d r_i = R(AB)^T x_{i-1} + R(B)^T a_i J_r(a_i w_i) dw_i + b_i J_r(b_i w_{i+1}) dw_{i+1}

The system is block banded (sparse LU, O(n) per step; banded LU in the
compiled Newton, :mod:`quatspline.fit.free_links_kernels`). Globalisation:
Armijo backtracking on ``|f|^2``; where no step decreases it, an iterate that
interpolates to ``tol`` and meets every equation to ``ROUNDING_FLOOR * tol``
is at its rounding floor and accepted (the consistency residuals round at
``|w_c| eps``: links of tens of rad cannot reach 1e-14). Where plain Newton from the data guess
stalls, path following in ``lambda``: the data steps are scaled by
``lambda`` along their geodesics and the solution is continued from
``lambda = 0`` (all data equal, links zero) to 1, warm-starting each
corrector and halving ``lambda`` steps whose links jump by more than
:data:`MAX_JUMP` rad (a different branch).

Quaternions scalar-last, rotation vectors in rad. Its length: the lifted
system, its Newton and the three globalisations that continue it (in
``lambda``, in the end conditions, from perturbed starts) share the system's
assembly and are read together.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass, field

import numpy as np
from scipy.sparse import csc_matrix
from scipy.sparse.linalg import splu

from quatspline.fit import compiled
from quatspline.fit.end_conditions import EndCondition
from quatspline.fit.newton import ROUNDING_FLOOR
from quatspline.rotations import quaternion, quaternion_floats

__all__ = ["FreeLinkResult", "solve", "initial_state", "geodesic_scaled"]

MAX_JUMP = 0.5  # rad: largest link change accepted between continuation steps
#: Path following gives up early where it creeps: once it has used CREEP_AFTER of
#: its corrector budget, lambda must be at least CREEP_RATE times the fraction
#: used. Measured on the robustness grid (12 points, steps 15-178 deg, spacing
#: ratios 2-100, 2 seeds): every continuation that reaches lambda = 1 keeps a
#: rate >= 0.91; the refusals at ratio 100 from 30 deg creep at 0.06-0.41.
CREEP_AFTER, CREEP_RATE = 0.25, 0.5
_ARMIJO = 1e-4
_MAX_HALVINGS = 20
_CORRECTOR_STEPS = 15  # a corrector that needs more has left its branch: halve the step
#: Last resort (:func:`multistart`): Newton from this many deterministic
#: perturbations of the solution with other ends, each of this many steps; the
#: search stops after this many curves and keeps the tamest.
MULTISTART_TRIES, MULTISTART_STEPS, MULTISTART_KEEP = 40, 30, 2
MULTISTART_SCALE = 0.3  # rad: perturbation of the end windows' controls and links
MULTISTART_WINDOW = 5  # controls and links perturbed at each end
_COMPLEX_STEP = 1e-30


@dataclass
class FreeLinkResult:
    """Controls (n + 2, 4), links (n + 1, 3) and diagnostics of a free-link solve."""

    controls: np.ndarray
    links: np.ndarray
    iterations: int
    history: list = field(default_factory=list)
    converged: bool = False
    stages: list = field(default_factory=list)  # what was tried and why each stopped
    multistart: bool = False  # found by :func:`multistart` (the last resort)
    peak: float = 0.0  # largest |w_c| (rad) of any accepted iterate


def _rot_t(q):
    """``R(q)^T`` (..., 3, 3)."""
    return np.swapaxes(quaternion.as_matrix(q), -1, -2)


def _jr(v):
    return quaternion.right_jacobian(v)


def initial_state(data):
    """Controls and links from the data's shortest-arc steps (what scipy assumes).

    ``q_c = Q_c``, ``q_{-1}`` and ``q_n`` reflect the first and last steps
    (paper eq. 17, 19), ``w_c`` are the data steps ``log(Q_{c-1}^{-1} Q_c)``.
    """
    steps = quaternion.log(quaternion.mul(quaternion.conj(data[:-1]), data[1:]))
    links = np.concatenate([steps[:1], steps, steps[-1:]])
    q_start = quaternion.mul(data[0], quaternion.exp(steps[0], -1.0))
    q_end = quaternion.mul(data[-1], quaternion.exp(steps[-1]))
    controls = np.concatenate([q_start[None], data, q_end[None]])
    return controls, links


def geodesic_scaled(data, lam):
    """Data with every shortest-arc step scaled by ``lam`` along its geodesic."""
    steps = quaternion.log(quaternion.mul(quaternion.conj(data[:-1]), data[1:]))
    factors = quaternion.exp(steps, lam).tolist()
    rows = [tuple(data[0].tolist())]
    for f in factors:  # a cumulative product over the data points, on Python floats
        rows.append(quaternion_floats.mul(rows[-1], f))
    return np.array(rows)


@functools.lru_cache(maxsize=64)
def _band_layout(n, k):
    """(lower, upper, start row, end row) of the compiled Newton's band; ``k`` end links.

    The end conditions' rows sit beside the links they constrain
    (:func:`quatspline.fit.free_links_kernels._row`); the bandwidths follow from
    the block pattern of :class:`_System`.
    """
    size = 6 * n + 9
    start_at = min(3 * k, 6 * n)
    end_at = max(start_at + 3, size - 6 - 3 * k) if k else size - 3
    row = compiled.free_link_kernels()._row
    moved = np.array([row(r, start_at, end_at, size) for r in range(size)])
    kind = {0: "paper", 3: "natural", 4: "not-a-knot"}[k]
    probe = _System(np.zeros((n, 4)), None, None, *(
        EndCondition(kind, side, None, None) for side in ("start", "end")))  # fmt: skip
    probe._structure()
    rows, cols = moved[probe._rows], probe._cols
    return int(np.max(rows - cols)), int(np.max(cols - rows)), start_at, end_at


_CSC_LAYOUTS: dict = {}  # (n, start key, end key) -> _System._csc_layout() (at most 64)


def _end_key(cond):
    """What of an end condition the Jacobian's sparsity depends on."""
    return ("paper",) if cond.kind == "paper" else ("links", cond.link_width)


class _System:
    """Residuals and Jacobian of the lifted system for fixed data and end conditions."""

    def __init__(self, data, a, b, start: EndCondition, end: EndCondition):
        self.data, self.a, self.b = data, a, b
        self.start, self.end = start, end
        n = data.shape[0]
        self.n = n
        self.size = 6 * n + 9
        self._rows = None  # the sparse structure, built by the numpy Jacobian

    @functools.cached_property
    def arrays(self):
        """Data, ``a`` and ``b`` as contiguous float arrays (the compiled Newton's)."""
        return tuple(np.ascontiguousarray(x, dtype=float) for x in (self.data, self.a, self.b))

    @functools.cached_property
    def compiled_arguments(self):
        """End conditions and bandwidths for :func:`quatspline.fit.free_links_kernels.newton`."""
        start, end = self.start, self.end
        if isinstance(start, Blend):
            first = compiled.newton_arguments(start.first, end.first)
            second = compiled.newton_arguments(start.second, end.second)
            mu = float(start.mu)
        else:
            first = second = compiled.newton_arguments(start, end)
            mu = 0.0
        k = 0 if start.kind == "paper" else start.link_width
        return first, second, mu, _band_layout(self.n, k)

    # Column of x_c (c = -1..n) and of dw_c (c = 0..n); rows: start 0..2,
    # e_c at 3 + 6c, r_i at 6 + 6i, end at 6n + 6.
    @staticmethod
    def col_x(c):
        return 6 + 6 * np.asarray(c)

    @staticmethod
    def col_w(c):
        return 3 + 6 * np.asarray(c)

    def _structure(self):
        n = self.n
        c = np.arange(n + 1)
        i = np.arange(n)
        # (row block starts, col block starts) for each family of blocks
        fam = [
            (3 + 6 * c, self.col_x(c - 1)),  # e_c / x_{c-1}
            (3 + 6 * c, self.col_x(c)),  # e_c / x_c
            (3 + 6 * c, self.col_w(c)),  # e_c / w_c
            (6 + 6 * i, self.col_x(i - 1)),  # r_i / x_{i-1}
            (6 + 6 * i, self.col_w(i)),  # r_i / w_i
            (6 + 6 * i, self.col_w(i + 1)),  # r_i / w_{i+1}
        ]
        k = np.arange(3)
        rows, cols = [], []
        for r0, c0 in fam:
            rows.append((r0[:, None, None] + k[None, :, None] + 0 * k[None, None, :]).ravel())
            cols.append((c0[:, None, None] + 0 * k[None, :, None] + k[None, None, :]).ravel())
        self._end_cols = [self._end_columns(self.start), self._end_columns(self.end)]
        for r0, cols_end in zip((0, 6 * n + 6), self._end_cols, strict=True):
            rr = r0 + k[:, None] + 0 * cols_end[None, :]
            rows.append(rr.ravel())
            cols.append(np.broadcast_to(cols_end[None, :], rr.shape).ravel())
        self._rows = np.concatenate(rows)
        self._cols = np.concatenate(cols)

    def _end_columns(self, cond: EndCondition):
        k = np.arange(3)
        n = self.n
        if cond.kind == "paper":
            c = -1 if cond.side == "start" else n
            return self.col_x(c) + k
        width = cond.link_width
        links = np.arange(width) if cond.side == "start" else np.arange(n + 1 - width, n + 1)
        return (self.col_w(links)[:, None] + k[None, :]).ravel()

    def _end_window(self, cond, q, w):
        if cond.kind == "paper":
            return q[0] if cond.side == "start" else q[-1]
        width = cond.link_width
        return w[:width] if cond.side == "start" else w[-width:]

    def residuals(self, data, q, w):
        """Parts (start (3,), e (n+1, 3), r (n, 3), end (3,)) of the residual."""
        m = quaternion.mul(quaternion.exp(w, -1.0), quaternion.mul(quaternion.conj(q[:-1]), q[1:]))
        e = quaternion.log(m)
        p = quaternion.mul(
            quaternion.mul(q[:-2], quaternion.exp(w[:-1], self.a)), quaternion.exp(w[1:], self.b)
        )
        r = quaternion.log(quaternion.mul(quaternion.conj(data), p))
        rs = self._end_residual(self.start, q, w)
        re = self._end_residual(self.end, q, w)
        return rs, e, r, re

    def _end_residual(self, cond, q, w):
        window = self._end_window(cond, q, w)
        if cond.kind == "paper":
            return cond.residual(window[None, None])[0]
        return cond.residual_links(window)

    def vector(self, parts):
        rs, e, r, re = parts
        f = np.empty(self.size)
        f[:3] = rs
        # e_c at 3 + 6c, r_c at 6 + 6c (c < n); the last e_n sits at 6n + 3
        f[3 : 6 * self.n + 3].reshape(self.n, 6)[:, :3] = e[:-1]
        f[3 : 6 * self.n + 3].reshape(self.n, 6)[:, 3:] = r
        f[6 * self.n + 3 : 6 * self.n + 6] = e[-1]
        f[-3:] = re
        return f

    def measure(self, q, w, parts):
        """Max over the equations: angles (rad) and scale-free end residuals."""
        rs, e, r, re = parts
        ang = max(_max_norm(e), _max_norm(r))
        return max(
            ang,
            self._end_measure(self.start, q, w, rs),
            self._end_measure(self.end, q, w, re),
        ), _max_norm(r)

    def _end_measure(self, cond, q, w, res):
        scale = 1.0
        if cond.kind != "paper":
            scale = max(1.0, cond.scale_links(self._end_window(cond, q, w)))
        return float(np.sqrt(np.sum(res * res))) / scale

    def jacobian(self, data, q, w):
        a, b = self.a, self.b
        d = quaternion.mul(quaternion.conj(q[:-1]), q[1:])
        m = quaternion.mul(quaternion.exp(w, -1.0), d)
        ea = quaternion.exp(w[:-1], a)
        eb = quaternion.exp(w[1:], b)
        vals = [
            -_rot_t(d),
            np.broadcast_to(np.eye(3), (self.n + 1, 3, 3)),
            -(_rot_t(m) @ _jr(w)),
            _rot_t(quaternion.mul(ea, eb)),
            _rot_t(eb) @ (a[:, None, None] * _jr(w[:-1] * a[:, None])),
            b[:, None, None] * _jr(w[1:] * b[:, None]),
        ]
        flat = [v.reshape(-1) for v in vals]
        # e_{-1} has no x_{-2}: block family 0 at c = 0 refers to x_{-1} (col 0): valid.
        for cond in (self.start, self.end):
            flat.append(self._end_jacobian(cond, q, w).reshape(-1))
        order, indices, indptr = self._csc_layout()
        return csc_matrix(
            (np.concatenate(flat)[order], indices, indptr), shape=(self.size,) * 2
        )  # fmt: skip

    def _csc_layout(self):
        """(entry order, indices, indptr) of the Jacobian in CSC, shared by equal structures.

        The matrix ``csc_matrix((values, (rows, cols)))`` would build from the
        block entries, without building it: the entries are distinct (row,
        col) pairs, so the conversion only permutes them.
        """
        key = (self.n, _end_key(self.start), _end_key(self.end))
        layout = _CSC_LAYOUTS.get(key)
        if layout is None:
            if self._rows is None:
                self._structure()
            nnz = self._rows.size
            probe = csc_matrix(
                (np.arange(nnz, dtype=float), (self._rows, self._cols)), shape=(self.size,) * 2
            )  # fmt: skip
            if probe.nnz != nnz:
                raise AssertionError("free-link Jacobian: repeated (row, col) entries")
            layout = (probe.data.astype(np.intp), probe.indices.copy(), probe.indptr.copy())
            if len(_CSC_LAYOUTS) >= 64:
                _CSC_LAYOUTS.pop(next(iter(_CSC_LAYOUTS)))
            _CSC_LAYOUTS[key] = layout
        return layout

    def _end_jacobian(self, cond, q, w):
        """(3, cols) block of an end condition."""
        if cond.kind == "paper":
            return np.eye(3)  # J_r^-1(res) row factor left out, as for the other rows
        window = self._end_window(cond, q, w)
        width = window.shape[0]
        pert = np.zeros((width * 3, width, 3), dtype=complex)
        idx = np.arange(width * 3)
        pert[idx, idx // 3, idx % 3] = 1j * _COMPLEX_STEP
        res = cond.residual_links(window[None] + pert)  # (width * 3, 3)
        return (np.imag(res) / _COMPLEX_STEP).T

    def step(self, q, w, dz, alpha):
        x = np.concatenate([dz[:3][None], dz[3:].reshape(-1, 6)[:, 3:]])
        dw = dz[3:].reshape(-1, 6)[:, :3]
        q_new = quaternion.mul(q, quaternion.exp(x, alpha))
        return q_new, w + alpha * dw


class Blend:
    """End condition ``(1 - mu) first + mu second`` (both written in the links).

    A square system for every ``mu``: continuing ``mu`` from 0 to 1 carries a
    solution with ``first`` ends (e.g. natural, which almost always
    converges) over to ``second`` ends (e.g. not-a-knot).
    """

    def __init__(self, first: EndCondition, second: EndCondition, mu: float):
        self.first, self.second, self.mu = first, second, mu
        self.kind, self.side = "blend", first.side
        self.link_width = max(first.link_width, second.link_width)

    def _window(self, cond, links):
        k = cond.link_width
        return links[..., :k, :] if self.side == "start" else links[..., links.shape[-2] - k :, :]

    def residual_links(self, links):
        a = self.first.residual_links(self._window(self.first, links))
        b = self.second.residual_links(self._window(self.second, links))
        return (1.0 - self.mu) * a + self.mu * b

    def scale_links(self, links):
        a = self.first.scale_links(self._window(self.first, links))
        b = self.second.scale_links(self._window(self.second, links))
        return (1.0 - self.mu) * a + self.mu * b


def boundary_homotopy(data, a, b, first, second, guess, tol, max_iter, history, peak=None):
    """Continue a solution (q, w) with ``first`` ends to ``second`` ends.

    ``first``, ``second``: (start, end) pairs. Returns (q, w, converged, reason).
    """
    q, w = guess
    mu, dmu = 0.0, 0.25
    used, budget = 0, 10 * max_iter
    while mu < 1.0:
        if used > budget:
            return q, w, False, f"more than {budget} corrector steps"
        new = min(1.0, mu + dmu)
        ends = [Blend(f, s_, new) for f, s_ in zip(first, second, strict=True)]
        system = _System(data, a, b, *ends)
        qn, wn, ok, sub = _corrector(system, data, q, w, new == 1.0, tol, max_iter, peak)
        used += len(sub)
        if ok:
            history.extend(sub[1:])
            q, w, mu = qn, wn, new
            dmu = min(0.5, 1.5 * dmu)
        else:
            dmu *= 0.5
            if dmu < 1e-4:
                return q, w, False, f"boundary homotopy step below 1e-4 at mu={mu:.4g}"
    if mu == 1.0:
        # The last corrector ran with the blend at mu = 1: exactly the second ends.
        return q, w, True, ""
    return q, w, False, "boundary homotopy did not reach mu = 1"


def _corrector(system, data, q, w, final, tol, max_iter, peak=None):
    """Newton of one continuation step: to ``tol`` at the end, else to 1e-10, in few steps.

    Returns (q, w, converged, history of this corrector).
    """
    sub: list = []
    step_tol = tol if final else max(tol, 1e-10)
    steps = min(max_iter, _CORRECTOR_STEPS)
    qn, wn, ok, _ = _newton(system, data, q, w, step_tol, steps, sub, peak)
    return qn, wn, ok, sub


def _max_norm(v):
    return float(np.sqrt(np.max(np.sum(v * v, axis=-1)))) if v.size else 0.0


_REASONS = {
    1: "the residual is not finite",
    2: "singular Jacobian (the banded LU met a zero pivot)",
    3: "the Newton step is not finite (ill-conditioned Jacobian)",
    4: "no step along the Newton direction decreases the residual",
}


def _newton(system, data, q, w, tol, max_iter, history, peak=None):
    """Damped Newton from (q, w); returns (q, w, converged, reason).

    ``peak``: a one-element list, the running maximum of ``|w_c|`` (rad) over
    the accepted iterates, updated in place. Runs compiled
    (:mod:`quatspline.fit.free_links_kernels`) where numba is available, else
    :func:`_newton_numpy`: the same steps and stopping rules.
    """
    kernels = compiled.free_link_kernels()
    if kernels is None:
        return _newton_numpy(system, data, q, w, tol, max_iter, history, peak)
    first, second, mu, band = system.compiled_arguments
    status, q, w, hist, top = kernels.newton(
        np.ascontiguousarray(q, dtype=float), np.ascontiguousarray(w, dtype=float),
        *system.arrays, first, second, mu, band, float(tol), int(max_iter),
        0.0 if peak is None else float(peak[0]), ROUNDING_FLOOR,
    )  # fmt: skip
    history.extend(hist.tolist())
    if peak is not None:
        peak[0] = top
    if status == kernels.OK:
        return q, w, True, ""
    if status == kernels.MAX_ITER:
        return q, w, False, f"step limit {max_iter} reached"
    return q, w, False, _REASONS[status]


def _newton_numpy(system, data, q, w, tol, max_iter, history, peak=None):
    """The reference (numpy) :func:`_newton`: sparse LU, Armijo backtracking."""
    parts = system.residuals(data, q, w)
    f = system.vector(parts)
    meas, interp = system.measure(q, w, parts)
    history.append(meas)
    for _ in range(max_iter):
        if meas <= tol:
            return q, w, True, ""
        if not np.all(np.isfinite(f)):
            return q, w, False, "the residual is not finite"
        try:
            dz = splu(system.jacobian(data, q, w)).solve(-f)
        except RuntimeError as err:  # scipy: "Factor is exactly singular"
            return q, w, False, f"singular Jacobian ({err})"
        if not np.all(np.isfinite(dz)):
            return q, w, False, "the Newton step is not finite (ill-conditioned Jacobian)"
        f2 = float(f @ f)
        alpha = 1.0
        for _ in range(_MAX_HALVINGS):
            qt, wt = system.step(q, w, dz, alpha)
            pt = system.residuals(data, qt, wt)
            ft = system.vector(pt)
            if np.all(np.isfinite(ft)) and float(ft @ ft) <= (1.0 - 2.0 * _ARMIJO * alpha) * f2:
                break
            alpha *= 0.5
        else:
            if interp <= tol and meas <= ROUNDING_FLOOR * tol:  # at its rounding floor
                return q, w, True, ""
            return q, w, False, "no step along the Newton direction decreases the residual"
        q, w, parts, f = qt, wt, pt, ft
        q = q / np.sqrt(np.sum(q * q, axis=1))[:, None]
        if peak is not None:
            peak[0] = max(peak[0], _max_norm(w))
        meas, interp = system.measure(q, w, parts)
        history.append(meas)
    return q, w, meas <= tol, "" if meas <= tol else f"step limit {max_iter} reached"


def solve(data, a, b, ends, tol, max_iter, via=None, peak=None):
    """Free-link Newton, then path following in lambda where it stalls.

    ``ends(lam)`` returns the (start, end) :class:`EndCondition` pair for the
    data scaled by ``lam`` (:func:`geodesic_scaled`; targets such as the
    paper's reflected end controls or clamped rates follow ``lam``).
    Returns a :class:`FreeLinkResult`; ``converged`` False with the ``stages``
    tried and why each stopped if none reaches ``tol``. ``iterations`` counts
    Newton steps over all stages; the history holds the max residual measure
    after each. ``peak`` as in :func:`_newton` (default: the result's own).
    """
    peak = [0.0] if peak is None else peak
    history: list = []
    system = _System(data, a, b, *ends(1.0))
    q0, w0 = initial_state(data)
    peak[0] = max(peak[0], _max_norm(w0))
    q, w, ok, reason = _newton(system, data, q0, w0, tol, max_iter, history, peak)
    if ok:
        return FreeLinkResult(q, w, len(history) - 1, history, True, peak=peak[0])
    stages = [f"free-link Newton from the data steps: {reason}"]
    q, w, ok, reason = _continuation(data, a, b, ends, tol, max_iter, history, peak)
    steps = len(history) - 1
    if ok:
        return FreeLinkResult(q, w, steps, history, True, peak=peak[0])
    stages.append(f"path following in the data scale: {reason}")
    if via is not None:
        # From the solution with other ends (``via``: (start, end), e.g. natural):
        # Newton directly, else a homotopy in the end conditions.
        sub: list = []
        kind = via[0].kind
        first = solve(data, a, b, lambda lam: via, tol, max_iter, peak=peak)
        if first.converged:
            system = _System(data, a, b, *ends(1.0))
            q, w, ok, reason = _newton(
                system, data, first.controls, first.links, tol, max_iter, sub, peak
            )
            if ok:
                history.extend(first.history[1:] + sub[1:])
                return FreeLinkResult(q, w, len(history) - 1, history, True, peak=peak[0])
            sub = []
            q, w, ok, reason = boundary_homotopy(
                data, a, b, via, ends(1.0), (first.controls, first.links), tol, max_iter, sub,
                peak,
            )  # fmt: skip
            history.extend(first.history[1:] + sub)
            if ok:
                return FreeLinkResult(q, w, len(history) - 1, history, True, peak=peak[0])
            stages.append(f"from the {kind} curve, a homotopy in the end conditions: {reason}")
            sub = []
            found = multistart(data, a, b, ends(1.0), first, tol, max_iter, sub, peak)
            history.extend(sub)
            if found is not None:
                q, w = found
                return FreeLinkResult(
                    q, w, len(history) - 1, history, True, multistart=True, peak=peak[0]
                )
            stages.append(f"{MULTISTART_TRIES} Newton starts near the {kind} curve: none converged")
        else:
            stages += [f"with {kind} ends first: {x}" for x in first.stages]
    return FreeLinkResult(q, w, len(history) - 1, history, False, stages, peak=peak[0])


def multistart(data, a, b, ends, base: FreeLinkResult, tol, max_iter, history, peak=None):
    """Newton from perturbations of ``base`` near the ends; the tamest curve found, or None.

    The last resort of :func:`solve` (end conditions with a ``via``, e.g.
    not-a-knot from natural), where continuation in ``lambda`` and in the end
    conditions both leave every tame branch (the homotopy from natural ends can
    run off to links of hundreds of rad at a fold). The end conditions involve
    only the first and last few controls and links, so those of ``base`` are
    perturbed by normal noise of :data:`MULTISTART_SCALE` rad (a fixed seed:
    the same data give the same curve) and Newton runs from each start (at
    most :data:`MULTISTART_STEPS` and ``max_iter`` steps); of the
    first :data:`MULTISTART_KEEP` curves that converge the one with the
    smallest largest link is kept. Such curves may turn by more than a full
    turn between neighbouring control points; :class:`quatspline.QuaternionBSpline`
    warns when it returns one.
    """
    system = _System(data, a, b, *ends)
    rng = np.random.default_rng(0)
    k = min(MULTISTART_WINDOW, base.links.shape[0])
    found = []
    for _ in range(MULTISTART_TRIES):
        q, w = base.controls.copy(), base.links.copy()
        for part in (slice(0, k), slice(-k, None)):
            q[part] = quaternion.mul(
                q[part], quaternion.exp(MULTISTART_SCALE * rng.normal(size=(k, 3)))
            )
            w[part] += MULTISTART_SCALE * rng.normal(size=(k, 3))
        sub: list = []
        steps = min(max_iter, MULTISTART_STEPS)
        qn, wn, ok, _ = _newton(system, data, q, w, tol, steps, sub, peak)
        if ok:
            found.append((float(np.max(np.sum(wn * wn, axis=1))), qn, wn, sub))
            if len(found) == MULTISTART_KEEP:
                break
    if not found:
        return None
    _, q, w, sub = min(found, key=lambda f: f[0])
    history.extend(sub[1:])
    return q, w


def _continuation(data, a, b, ends, tol, max_iter, history, peak=None):
    lam, dlam = 0.0, 0.25
    q = w = None
    corrector_budget = 10 * max_iter
    used = 0
    while lam < 1.0:
        if used > corrector_budget:
            return q, w, False, f"more than {corrector_budget} corrector steps"
        if used >= CREEP_AFTER * corrector_budget and lam < CREEP_RATE * used / corrector_budget:
            return q, w, False, (
                f"lambda reached only {lam:.3g} after {used} of {corrector_budget} corrector "
                "steps: the branch from the trivial curve creeps (it folds before lambda = 1)"
            )
        new = min(1.0, lam + dlam)
        target = geodesic_scaled(data, new)
        system = _System(target, a, b, *ends(new))
        if lam == 0.0:
            qp, wp = initial_state(target)
        else:
            # Predictor: links scaled with lambda, the controls kept.
            qp, wp = q, w * (new / lam)
        qn, wn, ok, sub = _corrector(system, target, qp, wp, new == 1.0, tol, max_iter, peak)
        used += len(sub)
        jump = float(np.max(np.abs(wn - wp))) if ok else np.inf
        if ok and jump <= MAX_JUMP:
            history.extend(sub[1:])
            q, w, lam = qn, wn, new
            dlam = min(0.5, 1.5 * dlam)
        else:
            dlam *= 0.5
            if dlam < 1e-4:
                return q, w, False, f"lambda step below 1e-4 at lambda={lam:.4g}"
    return q, w, True, ""
