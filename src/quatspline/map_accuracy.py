r"""How accurate is a steered map's interpolation: measured, or estimated from the map.

The 2-D counterparts of :mod:`quatspline.accuracy`:

* :func:`measure_map_error`: against a dense truth map, the angle between the
  fitted :class:`~quatspline.pose.PoseSurface` and the truth at every truth
  node inside the map's rectangle (and the wheel-centre distance in mm when
  both have it).
* :func:`estimate_map_error`: without a truth. The map is refitted on about
  every second and every fourth grid line *of each axis* (both ends kept), the
  three surfaces are compared on a dense grid of every cell, and the
  differences are extrapolated with the observed order (Richardson, as the
  1-D estimate: :func:`quatspline.accuracy.estimate_error`), with the
  coarsening ratio the geometric mean of the two axes'.

Angles in rad (``2 atan2(|v|, |w|)`` of the relative quaternion), travel,
rack and wheel centre in mm.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from quatspline.accuracy import FACTORS, _richardson, coarse_indices
from quatspline.metrics import angle_between
from quatspline.pose import PoseSurface

__all__ = ["MapErrorReport", "estimate_map_error", "measure_map_error"]

#: Evaluation points per cell and axis for the estimate (cell edges included).
SAMPLES_PER_CELL = 8
#: Fewest grid lines per axis for the estimate: every fourth line still gives 4.
MIN_LINES = 4 * 3 + 1


@dataclass(frozen=True)
class MapErrorReport:
    """The interpolation error of one steered map.

    ``method`` is ``"truth"`` or ``"estimate"``; ``max_error_rad`` the
    measured or estimated max angle, at ``worst_at`` = (travel, rack) mm, in
    the grid cell ``worst_cell`` = (travel index, rack index);
    ``order`` the observed convergence order (estimate only);
    ``max_wheel_centre_error_mm`` the wheel-centre counterpart (None without
    wheel centres).
    """

    method: str
    shape: tuple[int, int]
    boundary: tuple[str, str]
    max_error_rad: float
    worst_cell: tuple[int, int]
    worst_at: tuple[float, float]
    order: float | None = None
    max_wheel_centre_error_mm: float | None = None

    def as_dict(self) -> dict:
        """JSON-ready dict: ``max_error_rad`` (truth) or ``estimated_max_error_rad`` first."""
        prefix = "estimated_" if self.method == "estimate" else ""
        return {
            f"{prefix}max_error_rad": self.max_error_rad,
            f"{prefix}max_wheel_centre_error_mm": self.max_wheel_centre_error_mm,
            "worst_cell": {"travel_index": self.worst_cell[0], "rack_index": self.worst_cell[1]},
            "worst_at": {"travel_mm": self.worst_at[0], "rack_mm": self.worst_at[1]},
            "method": self.method,
            "grid": f"{self.shape[0]}x{self.shape[1]}",
            "boundary": "/".join(self.boundary),
            "order": self.order,
        }

    def summary_line(self) -> str:
        """One human-readable line: the error and where."""
        what = "estimated max error" if self.method == "estimate" else "max error"
        (a, b), (t, r) = self.worst_cell, self.worst_at
        line = (
            f"{what} {self.max_error_rad:.3g} rad ({np.degrees(self.max_error_rad):.3g} deg) "
            f"at travel {t:.6g} mm, rack {r:.6g} mm (cell {a}, {b})"
        )
        if self.order is not None:
            line += f", observed order {self.order:.2f}"
        if self.max_wheel_centre_error_mm is not None:
            line += f"; wheel centre {self.max_wheel_centre_error_mm:.3g} mm"
        return line


def _cells(grid, per=SAMPLES_PER_CELL):
    """Dense samples of every cell of one axis (edges included) and their cell index."""
    u = np.linspace(0.0, 1.0, per)
    x = (grid[:-1, None] + np.diff(grid)[:, None] * u).ravel()
    return x, np.repeat(np.arange(grid.size - 1), per)


def measure_map_error(pose: PoseSurface, truth) -> MapErrorReport:
    """The error of ``pose`` against a dense truth (:class:`quatspline.map_tables.MapTable`).

    Truth nodes outside the pose's rectangle are left out; at least one must
    lie inside.
    """
    s = pose.orientation
    tt, rr = np.meshgrid(truth.travel, truth.rack, indexing="ij")
    tt, rr = tt.ravel(), rr.ravel()
    inside = np.flatnonzero((tt >= s.travel[0]) & (tt <= s.travel[-1])
                            & (rr >= s.rack[0]) & (rr <= s.rack[-1]))  # fmt: skip
    if not inside.size:
        raise ValueError(f"{truth.path}: no truth node inside the map's rectangle")
    t, r = tt[inside], rr[inside]
    err = angle_between(truth.rotation[inside], pose(t, r))
    k = int(np.argmax(err))
    wc = None
    if pose.has_position and truth.wheel_centre is not None:
        ref = truth.wheel_centre.reshape(-1, 3)[inside]
        wc = float(np.linalg.norm(pose.wheel_centre(t, r) - ref, axis=1).max())
    return MapErrorReport("truth", (s.travel.size, s.rack.size), s.boundary, float(err[k]),
                          _cell(s, t[k], r[k]), (float(t[k]), float(r[k])),
                          max_wheel_centre_error_mm=wc)  # fmt: skip


def _cell(s, t, r):
    a = int(np.clip(np.searchsorted(s.travel, t, side="right") - 1, 0, s.travel.size - 2))
    b = int(np.clip(np.searchsorted(s.rack, r, side="right") - 1, 0, s.rack.size - 2))
    return a, b


def estimate_map_error(table, boundary=("not-a-knot", "not-a-knot")) -> MapErrorReport:
    """Estimate the max interpolation error of a map without a truth (module docstring).

    ``table`` is a :class:`quatspline.map_tables.MapTable`, ``boundary`` the
    (travel, rack) end conditions of the fit whose error is estimated. Each
    axis needs at least 13 grid lines (every fourth line still gives the 4
    that not-a-knot ends need).
    """
    nt, nr = table.shape
    for name, n in (("travel", nt), ("rack", nr)):
        if n < MIN_LINES:
            raise ValueError(
                f"{table.path}: {n} {name} lines; the error estimate refits every fourth line "
                f"of each axis and needs at least {MIN_LINES}"
            )
    idx = [(coarse_indices(nt, k), coarse_indices(nr, k)) for k in FACTORS]
    fits = [PoseSurface.from_table(table, boundary)]
    fits += [PoseSurface.from_table(table.subset(it, ir), boundary) for it, ir in idx]
    (t1, r1), (t2, r2) = idx
    ratio1 = np.sqrt((nt - 1) / (t1.size - 1) * (nr - 1) / (r1.size - 1))
    ratio2 = np.sqrt((t1.size - 1) / (t2.size - 1) * (r1.size - 1) / (r2.size - 1))
    xt, _ = _cells(table.travel)
    xr, _ = _cells(table.rack)
    tt, rr = (a.ravel() for a in np.meshgrid(xt, xr, indexing="ij"))
    rot = [f(tt, rr) for f in fits]
    p, est = _richardson(angle_between(rot[0], rot[1]), angle_between(rot[1], rot[2]),
                         ratio1, ratio2)  # fmt: skip
    k = int(np.argmax(est))
    wc = None
    if fits[0].has_position:
        pos = [f.wheel_centre(tt, rr) for f in fits]
        d1, d2 = (np.linalg.norm(pos[k] - pos[k + 1], axis=1) for k in (0, 1))
        _, wc_est = _richardson(d1, d2, ratio1, ratio2)
        wc = float(wc_est.max())
    s = fits[0].orientation
    return MapErrorReport("estimate", (nt, nr), s.boundary, float(est[k]),
                          _cell(s, tt[k], rr[k]), (float(tt[k]), float(rr[k])), order=p,
                          max_wheel_centre_error_mm=wc)  # fmt: skip
