"""The wheel-centre pose: orientation and position of the upright against travel (and rack).

:class:`PoseSurface` is the same for a travel x rack map (at the end).

:class:`PoseSpline` fits a look-up table's orientations with
:class:`~quatspline.QuaternionBSpline` and its wheel-centre positions (mm)
with a C2 cubic, :class:`scipy.interpolate.CubicSpline`, on the same knots
(the data travels) and with the matching end condition:

===============  ==============================================================
orientation      position (``CubicSpline`` ``bc_type``)
===============  ==============================================================
``paper``        ``"natural"``: the paper's eq. (17)/(19) stand in for the
                 natural spline's ``Q''(0) = Q''(n) = 0`` (its eq. 16), so the
                 position gets the condition eq. (17)/(19) approximate
``natural``      ``"natural"`` (zero second derivative)
``clamped``      ``((1, start_velocity), (1, end_velocity))`` (mm/mm)
``not-a-knot``   ``"not-a-knot"``
===============  ==============================================================

Travel in mm, positions in mm, angular rates in rad/mm (body frame unless
``frame="space"``), quaternions scalar-last.

Files: :meth:`PoseSpline.save` writes the orientation spline's own JSON file
(:meth:`QuaternionBSpline.save`) and puts the position fit under its
``metadata["pose"]`` (format :data:`POSE_FORMAT`, version
:data:`POSE_VERSION`): the data travels, the bc, and the piecewise-polynomial
coefficients of the fitted cubic, so a loaded pose evaluates bit-identically;
:meth:`PoseSurface.save` does the same on the surface's file.

Its length: the curve's pose and the map's, read together, each with its file.
"""

from __future__ import annotations

import bisect
import functools

import numpy as np
from scipy.interpolate import CubicSpline, PPoly

from quatspline.rotations import validation
from quatspline.spline import QuaternionBSpline
from quatspline.surface import ORDERS as SURFACE_ORDERS
from quatspline.surface import QuaternionSurface

__all__ = [
    "POSE_FORMAT", "POSE_SURFACE_FORMAT", "POSE_VERSION", "POSITION_BC", "PoseSpline",
    "PoseSurface",
]  # fmt: skip

#: The ``format`` of a pose spline's file (orientation with the wheel-centre cubic).
POSE_FORMAT = "quatspline-pose"
#: The file format's version; a newer file is refused, naming both versions.
POSE_VERSION = 1
#: The ``format`` of a pose map's file (travel x rack, with the wheel-centre bicubic).
POSE_SURFACE_FORMAT = "quatspline-pose-surface"
#: The CubicSpline end condition of the position for each orientation boundary.
POSITION_BC = {
    "paper": "natural",
    "natural": "natural",
    "not-a-knot": "not-a-knot",
    "clamped": "clamped",
}


def _position_bc(boundary, n, start_velocity, end_velocity):
    bc = POSITION_BC[boundary]
    if bc == "clamped":
        if start_velocity is None or end_velocity is None:
            raise ValueError(
                "boundary='clamped' with wheel-centre positions needs start_velocity and "
                "end_velocity (mm/mm, e.g. the table's wc_vx, wc_vy, wc_vz)"
            )
        sv = np.asarray(start_velocity, dtype=float).reshape(3)
        ev = np.asarray(end_velocity, dtype=float).reshape(3)
        return ((1, sv), (1, ev))
    if bc == "not-a-knot" and n < 4:
        return "natural"  # scipy's not-a-knot needs 4 points; 2-3 are covered by natural
    return bc


class PoseSpline:
    """Orientation (quaternion B-spline) and wheel-centre position (C2 cubic) against travel.

    Parameters
    ----------
    travel : array_like (n,)
        Strictly increasing travel (mm).
    rotations : Rotation or array_like (n, 4)
        Orientations (arrays scalar-last).
    wheel_centre : array_like (n, 3), optional
        Wheel-centre positions (mm). Without them the pose has no position.
    boundary : {"paper", "natural", "clamped", "not-a-knot"}
        End condition of the orientation; the position uses
        :data:`POSITION_BC` (module docstring).
    solver : {"newton", "fixed-point"}
        Orientation solver (fixed-point only with ``boundary="paper"``).
    start_rate, end_rate : array_like (3,), optional
        Body angular velocities (rad/mm) for ``boundary="clamped"``.
    start_velocity, end_velocity : array_like (3,), optional
        Wheel-centre velocities (mm/mm) for ``boundary="clamped"``.
    **options
        Further :class:`~quatspline.QuaternionBSpline` arguments (``tol``, ...).

    Attributes
    ----------
    orientation : QuaternionBSpline
    position : scipy.interpolate.PPoly or None
        The wheel-centre cubic (a ``CubicSpline``), mm against mm.
    position_bc : str or None
        ``"natural"``, ``"not-a-knot"`` or ``"clamped"``.
    metadata : dict or None
        After :meth:`load`, the ``metadata`` given to :meth:`save`.
    """

    def __init__(
        self,
        travel,
        rotations,
        wheel_centre=None,
        boundary: str = "paper",
        solver: str = "newton",
        start_rate=None,
        end_rate=None,
        start_velocity=None,
        end_velocity=None,
        **options,
    ):
        self.orientation = QuaternionBSpline(
            travel,
            rotations,
            boundary=boundary,
            solver=solver,
            start_rate=start_rate,
            end_rate=end_rate,
            **options,
        )
        self.position, self.position_bc = None, None
        self.metadata = None  # the ``metadata`` a loaded file was saved with
        if wheel_centre is not None:
            p = np.asarray(wheel_centre, dtype=float)
            t = self.orientation.times
            if p.shape != (t.size, 3):
                raise ValueError(
                    f"wheel_centre must have shape ({t.size}, 3) (one position per travel), "
                    f"got {p.shape}"
                )
            if not np.all(np.isfinite(p)):
                raise ValueError("wheel_centre contains NaN or inf")
            bc = _position_bc(boundary, t.size, start_velocity, end_velocity)
            self.position = CubicSpline(t, p, bc_type=bc, extrapolate=self.orientation.extrapolate)
            self.position_bc = bc if isinstance(bc, str) else "clamped"

    @classmethod
    def from_table(cls, table, boundary: str = "paper", solver: str = "newton", **options):
        """Fit a :class:`quatspline.tables.Table` (its end rates feed ``clamped``)."""
        extra = {}
        if boundary == "clamped":
            if table.body_rate is None:
                raise ValueError(
                    f"{table.path}: boundary 'clamped' needs the end angular velocities, "
                    "columns wx_body, wy_body, wz_body (rad/mm)"
                )
            extra = {"start_rate": table.body_rate[0], "end_rate": table.body_rate[-1]}
            if table.wheel_centre is not None:
                if table.wheel_centre_rate is None:
                    raise ValueError(
                        f"{table.path}: boundary 'clamped' with wheel-centre columns needs "
                        "their end velocities, columns wc_vx, wc_vy, wc_vz (mm/mm)"
                    )
                extra |= {
                    "start_velocity": table.wheel_centre_rate[0],
                    "end_velocity": table.wheel_centre_rate[-1],
                }
        return cls(
            table.travel, table.rotation, table.wheel_centre, boundary, solver, **extra, **options
        )

    @property
    def times(self) -> np.ndarray:
        """Data travels (mm), the knots of both fits."""
        return self.orientation.times

    @property
    def has_position(self) -> bool:
        """True if the table had wheel-centre columns."""
        return self.position is not None

    def __len__(self) -> int:
        return len(self.orientation)

    def __call__(self, t, order: int = 0, frame: str = "body"):
        """The orientation or its angular derivatives (:meth:`QuaternionBSpline.__call__`)."""
        return self.orientation(t, order, frame)

    def wheel_centre(self, t, order: int = 0) -> np.ndarray:
        """Wheel-centre position (mm, ``order=0``) or its derivative of ``order`` (mm/mm^k).

        ``t`` is checked against the travel range like the orientation's.
        """
        if self.position is None:
            raise ValueError("this pose spline has no wheel-centre positions (no wc_x, wc_y, wc_z)")
        if isinstance(order, bool) or order not in (0, 1, 2, 3):
            raise ValueError(f"order must be 0, 1, 2 or 3, got {order!r}")
        s = self.orientation
        tq = validation.query_times(t, s.times[0], s.times[-1], s.extrapolate)
        return self.position(tq, order)

    def point_jet(self, t: float) -> tuple:
        """Everything a dynamics step needs at one travel ``t`` (mm), on Python floats.

        Returns ``(quaternion, omega, alpha, position, velocity, acceleration)``
        as lists: the orientation's :meth:`QuaternionBSpline.point_jet`
        (scalar-last; body rate rad/mm and its derivative rad/mm^2) and the
        wheel centre's cubic with its first two derivatives (mm, mm/mm,
        1/mm), the same numbers as :meth:`__call__` and :meth:`wheel_centre`
        to rounding (tested), at a fraction of their cost for one point.

        Raises
        ------
        ValueError
            Outside the travel range (unless extrapolating), or without positions.
        """
        q, w, a = self.orientation.point_jet(t)
        if self.position is None:
            raise ValueError("this pose spline has no wheel-centre positions (no wc_x, wc_y, wc_z)")
        x = self._breaks
        k = min(max(bisect.bisect_right(x, t) - 1, 0), len(x) - 2)
        d = t - x[k]
        c0, c1, c2, c3 = self._position_rows[k]
        pos = [((c0[i] * d + c1[i]) * d + c2[i]) * d + c3[i] for i in range(3)]
        vel = [(3.0 * c0[i] * d + 2.0 * c1[i]) * d + c2[i] for i in range(3)]
        acc = [6.0 * c0[i] * d + 2.0 * c1[i] for i in range(3)]
        return q, w, a, pos, vel, acc

    @functools.cached_property
    def _breaks(self) -> list:
        return self.position.x.tolist()

    @functools.cached_property
    def _position_rows(self) -> list:
        return np.transpose(self.position.c, (1, 0, 2)).tolist()  # (n - 1, 4, 3)

    def pose(self, t):
        """``(Rotation, wheel centre in mm)`` at travel ``t`` (mm); position None without one."""
        rot = self.orientation(t)
        return rot, (self.wheel_centre(t) if self.has_position else None)

    def velocity(self, t, frame: str = "body"):
        """``(angular velocity rad/mm, wheel-centre velocity mm/mm)`` at ``t``.

        The angular velocity is in the body frame unless ``frame="space"``;
        the wheel-centre velocity is None without positions.
        """
        w = self.orientation(t, 1, frame)
        return w, (self.wheel_centre(t, 1) if self.has_position else None)

    # Files ---------------------------------------------------------------------------------

    def _pose_metadata(self) -> dict:
        meta = {"format": POSE_FORMAT, "version": POSE_VERSION, "position": None}
        if self.position is not None:
            meta["position"] = {
                "units": "mm",
                "bc": self.position_bc,
                "breakpoints": self.position.x.tolist(),
                "coefficients": self.position.c.tolist(),  # (4, n - 1, 3), highest power first
            }
        return meta

    def save(self, path, metadata: dict | None = None) -> None:
        """Write the pose to ``path`` (JSON): the orientation spline file, position in metadata.

        ``metadata`` (JSON-serialisable) is stored beside it, under
        ``metadata["user"]``.
        """
        meta = {"pose": self._pose_metadata()}
        if metadata is not None:
            meta["user"] = metadata
        self.orientation.save(path, metadata=meta)

    @classmethod
    def load(cls, path) -> PoseSpline:
        """Read a file written by :meth:`save` (or a plain orientation spline file).

        Raises
        ------
        ValueError
            For a corrupt file or a pose written by a newer format version.
        """
        orientation = QuaternionBSpline.load(path)
        meta = getattr(orientation, "metadata", None) or {}
        pose = meta.get("pose") if isinstance(meta, dict) else None
        self = cls.__new__(cls)
        self.orientation, self.position, self.position_bc = orientation, None, None
        self.metadata = meta.get("user") if isinstance(meta, dict) else None
        if pose is None:
            return self
        try:
            if pose["format"] != POSE_FORMAT:
                raise ValueError(f"metadata 'pose' has format {pose['format']!r}")
            version = pose["version"]
            if not isinstance(version, int) or version < 1:
                raise ValueError(f"bad pose version {version!r}")
            if version > POSE_VERSION:
                raise ValueError(
                    f"pose format version {version} is newer than this quatspline reads "
                    f"({POSE_VERSION}); upgrade quatspline"
                )
            pos = pose["position"]
            if pos is not None:
                x = np.array(pos["breakpoints"], dtype=float)
                c = np.array(pos["coefficients"], dtype=float)
                if not np.array_equal(x, orientation.times):
                    raise ValueError("position breakpoints differ from the orientation's knots")
                if c.shape != (4, x.size - 1, 3) or not np.all(np.isfinite(c)):
                    raise ValueError(f"position coefficients of shape {c.shape}")
                self.position = PPoly(c, x, extrapolate=orientation.extrapolate)
                self.position_bc = str(pos["bc"])
        except (KeyError, TypeError, ValueError) as exc:
            raise ValueError(f"{path}: corrupt pose data: {exc}") from None
        return self


class PoseSurface:
    """Orientation surface plus the wheel centre (mm) on the same travel x rack grid.

    The orientation is a :class:`QuaternionSurface`; the wheel centre a C2
    bicubic tensor-product spline, two passes of
    :func:`scipy.interpolate.make_interp_spline` (per rack line along travel,
    then each coefficient along rack) with the end conditions that match the
    orientation's (``paper`` and ``natural``: natural; ``not-a-knot``;
    ``clamped`` in travel: the wheel-centre velocities ``start_velocities``,
    ``end_velocities`` (nr, 3), mm/mm). ``RectBivariateSpline`` has no such
    end conditions.

    Parameters
    ----------
    travel, rack, rotations, boundary, start_rates, end_rates, tol
        As :class:`QuaternionSurface`.
    wheel_centres : array_like, shape (nt, nr, 3), optional
        Wheel-centre positions at the grid nodes, mm (None: orientation only).
    start_velocities, end_velocities : array_like, shape (nr, 3), optional
        For a clamped travel boundary: d(wheel centre)/d(travel) at the ends.
    """

    def __init__(self, travel, rack, rotations, wheel_centres=None,
                 boundary=("not-a-knot", "not-a-knot"), start_rates=None, end_rates=None,
                 start_velocities=None, end_velocities=None, tol: float = 1e-14):  # fmt: skip
        self.orientation = QuaternionSurface(
            travel, rack, rotations, boundary, start_rates, end_rates, tol
        )
        self.metadata = None
        self._position = self._wheel_centres = None
        if wheel_centres is None:
            if start_velocities is not None or end_velocities is not None:
                raise ValueError("start_velocities and end_velocities need wheel_centres")
            return
        t, r = self.orientation.travel, self.orientation.rack
        p = np.asarray(wheel_centres, dtype=float)
        if p.shape != (t.size, r.size, 3) or not np.all(np.isfinite(p)):
            raise ValueError(
                f"wheel_centres must be finite with shape (nt, nr, 3) = ({t.size}, {r.size}, 3)"
            )
        self._position = _bicubic(t, r, p, self.orientation.boundary, start_velocities,
                                  end_velocities)  # fmt: skip
        self._wheel_centres = p

    @classmethod
    def from_table(cls, table, boundary=("not-a-knot", "not-a-knot"), tol: float = 1e-14):
        """Fit a :class:`~quatspline.map_tables.MapTable` (wheel centre when it has one).

        A clamped travel boundary takes the table's body rates and wheel-centre
        velocities on the first and last travel line.
        """
        kw = {}
        if boundary[0] == "clamped":
            if table.body_rate is None:
                raise ValueError(
                    "a clamped travel boundary needs the columns wx_body, wy_body, wz_body"
                )
            kw = {"start_rates": table.body_rate[0], "end_rates": table.body_rate[-1]}
            if table.wheel_centre is not None:
                if table.wheel_centre_rate is None:
                    raise ValueError("a clamped travel boundary with wheel centres needs the "
                                     "columns wc_vx, wc_vy, wc_vz")  # fmt: skip
                kw.update(start_velocities=table.wheel_centre_rate[0],
                          end_velocities=table.wheel_centre_rate[-1])  # fmt: skip
        return cls(table.travel, table.rack, table.rotation, table.wheel_centre, boundary,
                   tol=tol, **kw)  # fmt: skip

    @property
    def has_position(self) -> bool:
        """Whether the surface carries the wheel centre."""
        return self._position is not None

    def __call__(self, t, r, order=(0, 0), frame: str = "body"):
        """The orientation or its angular derivatives (:meth:`QuaternionSurface.__call__`)."""
        return self.orientation(t, r, order, frame)

    def wheel_centre(self, t, r, order=(0, 0)) -> np.ndarray:
        """Wheel centre (mm) or its partial derivative ``order = (k_t, k_r)`` (mm/mm^k)."""
        order = tuple(int(k) for k in np.atleast_1d(order))
        if order not in SURFACE_ORDERS:
            raise ValueError(f"order must be one of {list(SURFACE_ORDERS)}, got {order!r}")
        tq, rq = np.broadcast_arrays(np.asarray(t, dtype=float), np.asarray(r, dtype=float))
        scalar = tq.ndim == 0
        tq, rq = np.atleast_1d(tq).ravel(), np.atleast_1d(rq).ravel()
        if self._position is None:
            raise ValueError("this pose surface has no wheel centre")
        self.orientation(tq, rq)  # the grid check, with its message
        out = self._position(np.column_stack([tq, rq]), nu=order)
        return out[0] if scalar else out

    def pose(self, t, r):
        """``(Rotation, wheel centre mm)`` at ``(t, r)``; None without a wheel centre."""
        return self.orientation(t, r), (self.wheel_centre(t, r) if self.has_position else None)

    def velocity(self, t, r, frame: str = "body"):
        """Rates and wheel-centre velocities per mm of travel and of rack at ``(t, r)``.

        Returns ``(w_t, w_r, dc/dt, dc/dr)``; the rates in ``frame``.
        """
        has = self.has_position
        return (
            self.orientation(t, r, (1, 0), frame),
            self.orientation(t, r, (0, 1), frame),
            self.wheel_centre(t, r, (1, 0)) if has else None,
            self.wheel_centre(t, r, (0, 1)) if has else None,
        )

    # Files ---------------------------------------------------------------------------------

    def save(self, path, metadata: dict | None = None) -> None:
        """Write the surface file (:meth:`QuaternionSurface.save`), the wheel centre in metadata.

        ``metadata["pose"]`` holds format :data:`POSE_SURFACE_FORMAT`: the
        bicubic's knots per axis and coefficients (mt, mr, 3) in mm, or null;
        ``metadata`` (JSON values) goes under ``metadata["user"]``. A loaded
        pose evaluates bit-identically.
        """
        pos = None
        if self._position is not None:
            kt, kr = self._position.t
            pos = {"units": "mm", "knots": [kt.tolist(), kr.tolist()],
                   "coefficients": self._position.c.tolist(),
                   "nodes": self._wheel_centres.tolist()}  # fmt: skip
        meta = {"pose": {"format": POSE_SURFACE_FORMAT, "version": POSE_VERSION,
                         "position": pos}}  # fmt: skip
        if metadata is not None:
            meta["user"] = metadata
        self.orientation.save(path, metadata=meta)

    @classmethod
    def load(cls, path) -> PoseSurface:
        """Read a file written by :meth:`save` (or a plain :class:`QuaternionSurface` file).

        Raises
        ------
        ValueError
            For a corrupt file or a newer format version, naming the file.
        """
        from scipy.interpolate import NdBSpline

        orientation = QuaternionSurface.load(path)
        meta = orientation.metadata if isinstance(orientation.metadata, dict) else {}
        self = cls.__new__(cls)
        self.orientation, self.metadata = orientation, meta.get("user")
        self._position = self._wheel_centres = None
        pose = meta.get("pose")
        if pose is None:
            return self
        try:
            if pose["format"] != POSE_SURFACE_FORMAT:
                raise ValueError(f"metadata 'pose' has format {pose['format']!r}")
            version = pose["version"]
            if not isinstance(version, int) or not 1 <= version <= POSE_VERSION:
                raise ValueError(f"pose version {version!r}: this quatspline reads up to "
                                 f"{POSE_VERSION}")  # fmt: skip
            pos = pose["position"]
            if pos is not None:
                kt, kr = (np.asarray(k, dtype=float) for k in pos["knots"])
                c = np.asarray(pos["coefficients"], dtype=float)
                nodes = np.asarray(pos["nodes"], dtype=float)
                nt, nr = orientation.travel.size, orientation.rack.size
                if c.shape != (kt.size - 4, kr.size - 4, 3) or nodes.shape != (nt, nr, 3):
                    raise ValueError(f"position coefficients of shape {c.shape}")
                if not (np.all(np.isfinite(c)) and np.all(np.isfinite(nodes))):
                    raise ValueError("position holds non-finite values")
                self._position = NdBSpline((kt, kr), c, 3)
                self._wheel_centres = nodes
        except (KeyError, TypeError, ValueError) as exc:
            raise ValueError(f"{path}: corrupt pose data: {exc}") from None
        return self


def _bicubic(t, r, p, boundary, start_velocities, end_velocities):
    """The wheel centre's C2 bicubic: per rack line along travel, then along rack."""
    from scipy.interpolate import NdBSpline, make_interp_spline

    bt, br = boundary
    bc_r = "not-a-knot" if br == "not-a-knot" else "natural"
    if bt == "clamped":
        v = [np.asarray(x, dtype=float) for x in (start_velocities, end_velocities)]
        if any(a.shape != (r.size, 3) for a in v):
            raise ValueError("a clamped travel boundary needs start_velocities and "
                             f"end_velocities of shape (nr, 3) = ({r.size}, 3)")  # fmt: skip
        lines = [make_interp_spline(t, p[:, b], k=3, bc_type=([(1, v[0][b])], [(1, v[1][b])]))
                 for b in range(r.size)]  # fmt: skip
    else:
        if start_velocities is not None or end_velocities is not None:
            raise ValueError("start_velocities and end_velocities apply only to clamped ends")
        bc_t = "not-a-knot" if bt == "not-a-knot" else "natural"
        lines = [make_interp_spline(t, p[:, b], k=3, bc_type=bc_t) for b in range(r.size)]
    coef = np.stack([s.c for s in lines], axis=1)  # (mt, nr, 3)
    across = make_interp_spline(r, coef.transpose(1, 0, 2), k=3, bc_type=bc_r)
    return NdBSpline((lines[0].t, across.t), across.c.transpose(1, 0, 2), 3)
