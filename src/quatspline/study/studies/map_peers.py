r"""Peer interpolants of steered kinematic maps: what a user would use instead of the surface.

A steered map is a tensor grid: travel ``t`` (nt,) times rack ``r`` (nr,), both
in mm, strictly increasing, non-uniform allowed, with a rotation at every
node, given as a :class:`~scipy.spatial.transform.Rotation` of length
``nt * nr`` in travel-major order (``rot[a * nr + b]`` at ``(t[a], r[b])``,
as :class:`~quatspline.surface.QuaternionSurface`) or as an array
(nt, nr, 4) of scalar-last quaternions ``(x, y, z, w)``. Each peer is a class
with the same interface as the library's surface at order 0::

    m = MAP_PEERS[name](t, r, rot)
    m(tq, rq) -> Rotation            # tq, rq broadcast; single for scalars

Queries must lie inside ``[t[0], t[-1]] x [r[0], r[-1]]``; one outside (or
NaN) raises ValueError naming the axis, as the surface does. No peer has an
end-condition choice: each one's ``boundary`` label is ``"-"``
(:data:`MAP_PEER_BOUNDARIES`). Every peer reproduces the nodes to rounding.

Peers (:data:`MAP_PEERS`):

``"bilinear-slerp"`` (:class:`BilinearSlerp`)
    Per grid cell, slerp along travel on the cell's two rack edges, then slerp
    between the two results along rack: what simulator look-up blocks do with
    orientation tables. C0 across cell edges. Vectorised: each slerp is
    ``q0 exp(u log(q0^-1 q1))`` on the shortest arc, in quaternion
    arithmetic on numpy arrays (no loop per query).
``"bicubic-quat"`` (:class:`BicubicQuat`)
    C2 tensor-product cubic spline of each quaternion component,
    :class:`scipy.interpolate.RectBivariateSpline` with ``kx = ky = 3, s = 0``
    (FITPACK's interpolating knots are the not-a-knot ones), then normalised.
    Signs are first made continuous over the whole grid (:func:`grid_signs`,
    from the rack line nearest 0).
``"bicubic-rotvec"`` (:class:`BicubicRotvec`)
    The same tensor-product cubic of the rotation vectors relative to the
    grid's centre node ``R_ref`` (node ``(nt // 2, nr // 2)``):
    ``v = log(R_ref^-1 R)`` at the nodes, ``R(t, r) = R_ref exp(v(t, r))``.
    Relative to the centre the vectors stay far from pi (where ``log`` would
    wrap); nodes farther than 0.9 pi from the centre raise ValueError.
``"nested-rotationspline"`` (:class:`NestedRotationSpline`)
    A :class:`scipy.spatial.transform.RotationSpline` along travel per rack
    line, fitted once; per query, the rotations of every rack line at the
    query's travel and a second ``RotationSpline`` across rack through them,
    evaluated at the query's rack. The second fit is part of each query's
    cost: this is what a scipy user would do. Queries sharing a travel value
    share one rack fit (so a tensor grid of queries needs one fit per travel
    value), but random queries need one fit each (about 2.5 ms for 17 rack
    lines with scipy 1.17 here): this peer is orders of magnitude slower per
    query than the others, and that cost is genuine, not an artefact.

:func:`time_per_query` measures the evaluation cost per query (wall time, not
reproducible). Angles in rad.
"""

from __future__ import annotations

import abc
import time

import numpy as np
from scipy.interpolate import RectBivariateSpline
from scipy.spatial.transform import Rotation, RotationSpline

from quatspline.rotations import quaternion
from quatspline.rotations.quaternion import continuous_signs

__all__ = [
    "MAP_PEERS",
    "MAP_PEER_BOUNDARIES",
    "BilinearSlerp",
    "BicubicQuat",
    "BicubicRotvec",
    "MapPeer",
    "NestedRotationSpline",
    "grid_signs",
    "time_per_query",
]

_ROTVEC_LIMIT = 0.9 * np.pi  # largest node angle from the centre node (rad), bicubic-rotvec


class MapPeer(abc.ABC):
    """Base of the map peers: grid checks, query checks and broadcasting.

    Parameters
    ----------
    travel : array_like, shape (nt,)
        Strictly increasing travel grid (mm).
    rack : array_like, shape (nr,)
        Strictly increasing rack grid (mm).
    rotations : Rotation of length nt * nr, or array_like, shape (nt, nr, 4)
        Node rotations in travel-major order; arrays are scalar-last
        quaternions (normalised here). Signs are free.

    Attributes
    ----------
    name : str
        The registry name.
    boundary : str
        End-condition label, ``"-"`` (no choice).
    travel, rack : ndarray
        The grids.
    quat : ndarray, shape (nt, nr, 4)
        Node quaternions as given (normalised, signs untouched).

    Raises
    ------
    ValueError
        For a grid that is not 1-D, finite and strictly increasing, has too
        few points for the peer, or rotations of the wrong length or shape.
    """

    name = ""
    boundary = "-"
    min_points = 2

    def __init__(self, travel, rack, rotations):
        self.travel = _grid(travel, "travel", self.min_points)
        self.rack = _grid(rack, "rack", self.min_points)
        self.quat = _node_quats(rotations, self.travel.size, self.rack.size)

    def __repr__(self) -> str:
        return f"{type(self).__name__}(nt={self.travel.size}, nr={self.rack.size})"

    def __call__(self, tq, rq) -> Rotation:
        """Rotations at query pairs ``(tq, rq)`` (mm, broadcast): a Rotation, single for scalars.

        Raises ValueError naming the axis for a query outside the grid (or NaN).
        """
        t, r = np.broadcast_arrays(np.asarray(tq, dtype=float), np.asarray(rq, dtype=float))
        scalar = t.ndim == 0
        t, r = np.atleast_1d(t).ravel(), np.atleast_1d(r).ravel()
        for axis, x, grid in (("travel", t, self.travel), ("rack", r, self.rack)):
            bad = np.flatnonzero(~((x >= grid[0]) & (x <= grid[-1])))
            if bad.size:
                raise ValueError(
                    f"{axis} query {float(x[bad[0]])!r} at index {int(bad[0])} is outside "
                    f"the grid [{grid[0]:g}, {grid[-1]:g}]"
                )
        out = self._evaluate(t, r)
        return out[0] if scalar else out

    @abc.abstractmethod
    def _evaluate(self, t: np.ndarray, r: np.ndarray) -> Rotation:
        """Rotations at checked 1-D query arrays (each peer's interpolation)."""


class BilinearSlerp(MapPeer):
    """``"bilinear-slerp"``: slerp along travel on both rack edges of the cell, then along rack.

    In the cell ``[t_a, t_a+1] x [r_b, r_b+1]`` with local coordinates
    ``u, v`` in [0, 1]: ``s_0 = slerp(q_ab, q_a+1,b; u)``,
    ``s_1 = slerp(q_a,b+1, q_a+1,b+1; u)``, ``q = slerp(s_0, s_1; v)``, each
    slerp ``p exp(u log(p^-1 q))`` on the shortest arc (the log takes
    ``w >= 0``), so node signs do not matter. A query on a cell edge gives the
    same rotation from either cell (the 1-D slerp of that edge): C0.
    """

    name = "bilinear-slerp"

    def _evaluate(self, t, r):
        a, u = _cells(self.travel, t)
        b, v = _cells(self.rack, r)
        q = self.quat
        s0 = _slerp(q[a, b], q[a + 1, b], u)
        s1 = _slerp(q[a, b + 1], q[a + 1, b + 1], u)
        return Rotation.from_quat(_slerp(s0, s1, v))


def grid_signs(quat: np.ndarray, b0: int | None = None) -> np.ndarray:
    """Copy of node quaternions (nt, nr, 4) with signs continuous over the whole grid.

    First along travel on rack line ``b0`` (default the middle line; the
    bicubic-quat peer passes the line nearest rack 0), each node taking the
    sign whose dot product with its travel neighbour already fixed is
    non-negative; then, on every travel line, outward from ``b0`` along rack
    in both directions, each node taking the sign whose dot product with its
    rack neighbour already fixed is non-negative. Rotations are unchanged. A
    loop over rack lines, vectorised over travel.
    """
    q = np.array(quat, dtype=float)
    b0 = q.shape[1] // 2 if b0 is None else int(b0)
    q[:, b0] = continuous_signs(q[:, b0])
    for b in range(b0 + 1, q.shape[1]):
        q[:, b] *= np.where(np.sum(q[:, b] * q[:, b - 1], axis=1) < 0.0, -1.0, 1.0)[:, None]
    for b in range(b0 - 1, -1, -1):
        q[:, b] *= np.where(np.sum(q[:, b] * q[:, b + 1], axis=1) < 0.0, -1.0, 1.0)[:, None]
    return q


class BicubicQuat(MapPeer):
    """``"bicubic-quat"``: tensor-product C2 cubic of the quaternion components, normalised.

    Sign continuity over the grid: the node quaternions are first flipped
    along travel on the rack line nearest rack 0 (``b0 = argmin |r|``, the
    un-steered line of a kinematic map), each taking the sign whose dot
    product with its travel neighbour already fixed is positive; then on
    every travel line outward from ``b0`` along rack, each node taking the
    sign whose dot product with its rack neighbour already fixed is positive.
    The result is then checked in the other direction too: every pair of
    travel neighbours on every rack line must have a positive dot product, or
    the grid steps are too large for one consistent sign choice (neighbours
    more than pi/2 apart in some direction) and ValueError is raised.
    Kinematic maps (nodes a few degrees apart) pass by a wide margin.

    Each component is a :class:`scipy.interpolate.RectBivariateSpline`
    (``kx = ky = 3, s = 0``: interpolating, not-a-knot knots), needing at
    least 4 points per axis; the evaluated 4-vector is normalised by
    :meth:`Rotation.from_quat`.
    """

    name = "bicubic-quat"
    min_points = 4

    def __init__(self, travel, rack, rotations):
        super().__init__(travel, rack, rotations)
        b0 = int(np.argmin(np.abs(self.rack)))
        q = grid_signs(self.quat, b0)
        dots = np.sum(q[1:] * q[:-1], axis=2)
        if np.any(dots <= 0.0):
            a, b = (int(k) for k in np.argwhere(dots <= 0.0)[0])
            raise ValueError(
                f"bicubic-quat: no continuous quaternion signs over the grid (travel nodes "
                f"{a} and {a + 1} on rack line {b} are more than pi apart after the rack "
                "pass); use a finer grid"
            )
        self.signed = q
        self._splines = [
            RectBivariateSpline(self.travel, self.rack, q[:, :, k], kx=3, ky=3, s=0)
            for k in range(4)
        ]

    def _evaluate(self, t, r):
        return Rotation.from_quat(np.stack([s.ev(t, r) for s in self._splines], axis=1))


class BicubicRotvec(MapPeer):
    """``"bicubic-rotvec"``: tensor-product C2 cubic of rotation vectors about the centre node.

    ``R_ref`` is the node ``(nt // 2, nr // 2)``; the nodes give
    ``v = (R_ref^-1 R).as_rotvec()`` (shortest arc, ``|v| <= pi``); each of the
    three components is a :class:`scipy.interpolate.RectBivariateSpline`
    (``kx = ky = 3, s = 0``) and ``R(t, r) = R_ref exp(v(t, r))``. The
    reference is the centre so the vectors stay far from pi, where ``log``
    would jump by 2 pi; a node more than 0.9 pi from the reference raises
    ValueError (no unwrapping is attempted). At least 4 points per axis.
    """

    name = "bicubic-rotvec"
    min_points = 4

    def __init__(self, travel, rack, rotations):
        super().__init__(travel, rack, rotations)
        nt, nr = self.travel.size, self.rack.size
        nodes = Rotation.from_quat(self.quat.reshape(-1, 4))
        self.reference = nodes[(nt // 2) * nr + nr // 2]
        v = (self.reference.inv() * nodes).as_rotvec().reshape(nt, nr, 3)
        far = np.linalg.norm(v, axis=2) > _ROTVEC_LIMIT
        if np.any(far):
            a, b = (int(k) for k in np.argwhere(far)[0])
            raise ValueError(
                f"bicubic-rotvec: node (travel {a}, rack {b}) is more than 0.9 pi from the "
                "centre node; its rotation vector could wrap"
            )
        self._splines = [
            RectBivariateSpline(self.travel, self.rack, v[:, :, k], kx=3, ky=3, s=0)
            for k in range(3)
        ]

    def _evaluate(self, t, r):
        v = np.stack([s.ev(t, r) for s in self._splines], axis=1)
        return self.reference * Rotation.from_rotvec(v)


class NestedRotationSpline(MapPeer):
    """``"nested-rotationspline"``: RotationSpline along travel, then one across rack per query.

    Fitting: one :class:`~scipy.spatial.transform.RotationSpline` along
    travel per rack line (nr fits, once). Evaluation: the queries are grouped
    by travel value; for each distinct travel ``t*`` every rack line's spline
    gives ``R_b(t*)`` (nr vectorised calls for all distinct travels at once),
    then a ``RotationSpline(rack, [R_0(t*), ..., R_nr-1(t*)])`` is fitted and
    evaluated at the group's racks. Cost: one rack fit per distinct travel
    value, a Python loop; random queries (all travels distinct) pay one fit
    each. That is the honest cost of the nested use of scipy, not reduced.
    Both fits have scipy's end conditions (end rates from the chords), so
    the error is O(h^2) near the grid's edges and corners (O(h^4) inside):
    on the BMW E90 33 x 17 map its max error is close to bilinear-slerp's.
    """

    name = "nested-rotationspline"
    min_points = 2

    def __init__(self, travel, rack, rotations):
        super().__init__(travel, rack, rotations)
        self._lines = [
            RotationSpline(self.travel, Rotation.from_quat(self.quat[:, b]))
            for b in range(self.rack.size)
        ]

    def _evaluate(self, t, r):
        tu, group = np.unique(t, return_inverse=True)
        group = group.ravel()
        at = np.stack([line(tu).as_quat() for line in self._lines], axis=1)  # (nu, nr, 4)
        out = np.empty((t.size, 4))
        order = np.argsort(group, kind="stable")
        starts = np.searchsorted(group[order], np.arange(tu.size + 1))
        for g in range(tu.size):
            idx = order[starts[g] : starts[g + 1]]
            across = RotationSpline(self.rack, Rotation.from_quat(at[g]))
            out[idx] = across(r[idx]).as_quat()
        return Rotation.from_quat(out)


#: The map peers by name: each a class ``Method(travel, rack, rotations)``.
MAP_PEERS = {
    "bilinear-slerp": BilinearSlerp,
    "bicubic-quat": BicubicQuat,
    "bicubic-rotvec": BicubicRotvec,
    "nested-rotationspline": NestedRotationSpline,
}

#: End-condition label of each map peer: none has a choice.
MAP_PEER_BOUNDARIES = {name: cls.boundary for name, cls in MAP_PEERS.items()}


def time_per_query(method, tq, rq, repeats: int = 3) -> float:
    """Wall time per query in microseconds of ``method(tq, rq)``.

    The minimum over ``repeats`` calls of :func:`time.perf_counter` time,
    divided by the number of queries. A timing of this machine and moment:
    it is not reproducible (load, CPU frequency, library builds), only
    indicative of relative costs measured in one run.
    """
    n = np.broadcast(np.asarray(tq), np.asarray(rq)).size
    if n == 0:
        raise ValueError("time_per_query needs at least one query")
    best = np.inf
    for _ in range(max(int(repeats), 1)):
        start = time.perf_counter()
        method(tq, rq)
        best = min(best, time.perf_counter() - start)
    return 1e6 * best / n


def _slerp(p: np.ndarray, q: np.ndarray, u: np.ndarray) -> np.ndarray:
    """``p exp(u log(p^-1 q))`` row by row on the shortest arc (scalar-last arrays)."""
    step = quaternion.log(quaternion.mul(quaternion.conj(p), q))
    return quaternion.mul(p, quaternion.exp(step, u))


def _cells(grid: np.ndarray, x: np.ndarray):
    """Cell index (the last cell for the end node) and local coordinate in [0, 1]."""
    i = np.clip(np.searchsorted(grid, x, side="right") - 1, 0, grid.size - 2)
    return i, (x - grid[i]) / (grid[i + 1] - grid[i])


def _grid(values, name: str, min_points: int) -> np.ndarray:
    x = np.asarray(values, dtype=float)
    if x.ndim != 1:
        raise ValueError(f"{name} grid must be 1-D, got shape {x.shape}")
    if x.size < min_points:
        raise ValueError(f"{name} grid needs at least {min_points} points, got {x.size}")
    if not np.all(np.isfinite(x)):
        raise ValueError(f"{name} grid has a non-finite value")
    steps = np.flatnonzero(np.diff(x) <= 0.0)
    if steps.size:
        raise ValueError(f"{name} grid must be strictly increasing: index {int(steps[0]) + 1}")
    return x


def _node_quats(rotations, nt: int, nr: int) -> np.ndarray:
    if isinstance(rotations, Rotation):
        if rotations.single or len(rotations) != nt * nr:
            raise ValueError(
                f"rotations must be a Rotation of length nt * nr = {nt * nr} (travel-major)"
            )
        return rotations.as_quat().reshape(nt, nr, 4)
    q = np.asarray(rotations, dtype=float)
    if q.shape != (nt, nr, 4):
        raise ValueError(f"rotations must have shape (nt, nr, 4) = ({nt}, {nr}, 4), got {q.shape}")
    norm = np.linalg.norm(q, axis=2)
    if not np.all(np.isfinite(norm)) or np.any(norm == 0.0):
        raise ValueError("rotations must be finite, non-zero quaternions")
    return q / norm[..., None]
