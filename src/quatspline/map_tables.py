"""Users' steered look-up tables: a CSV of travel x rack, orientation and wheel centre.

The same columns as a 1-D table (:mod:`quatspline.tables`: quaternions,
rotation matrices or Euler angles, optional wheel centre and clamped end
rates), plus a rack-travel column (``rack_mm`` by default, mm). The rows may
come in any order but must form a full tensor grid: every (travel, rack)
pair of the distinct travels and distinct racks exactly once. A missing or
repeated node is a :class:`~quatspline.tables.TableError` naming it.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
from scipy.spatial.transform import Rotation

from quatspline.tables import MIN_ROWS, TableError, _Parts, _read_rows

__all__ = ["RACK_COLUMN", "MapTable", "has_rack_column", "read_map_table"]

RACK_COLUMN = "rack_mm"
#: Fewest grid lines per axis accepted (an end condition may need more).
MIN_LINES = 2


@dataclass(frozen=True)
class MapTable:
    """A steered look-up table on a travel x rack grid.

    Attributes
    ----------
    path : str
        The file it was read from.
    travel, rack : ndarray (nt,), (nr,)
        The grid lines (mm), increasing.
    rotation : Rotation, length nt * nr
        Orientations in travel-major order (``rotation[a * nr + b]`` at
        ``(travel[a], rack[b])``), as :class:`~quatspline.QuaternionSurface` takes them.
    wheel_centre, body_rate, wheel_centre_rate : ndarray (nt, nr, 3) or None
        The optional column groups (mm; rad/mm; mm/mm), when present.
    time_column, rack_column : str
        The names of the travel and rack columns.
    """

    path: str
    travel: np.ndarray
    rack: np.ndarray
    rotation: Rotation
    wheel_centre: np.ndarray | None = None
    body_rate: np.ndarray | None = None
    wheel_centre_rate: np.ndarray | None = None
    time_column: str = "travel_mm"
    rack_column: str = RACK_COLUMN

    @property
    def shape(self) -> tuple[int, int]:
        """``(nt, nr)``."""
        return self.travel.size, self.rack.size

    def subset(self, travel_index, rack_index) -> MapTable:
        """The grid lines ``travel_index`` x ``rack_index`` as a map of their own."""
        it, ir = np.asarray(travel_index), np.asarray(rack_index)
        nt, nr = self.shape
        flat = (it[:, None] * nr + ir[None, :]).ravel()

        def take(a):
            return None if a is None else a[np.ix_(it, ir)]

        return MapTable(
            self.path, self.travel[it], self.rack[ir], self.rotation[flat],
            take(self.wheel_centre), take(self.body_rate), take(self.wheel_centre_rate),
            self.time_column, self.rack_column,
        )  # fmt: skip


def has_rack_column(path, rack_column: str = RACK_COLUMN) -> bool:
    """Whether the CSV's header names ``rack_column`` (a 2-D table)."""
    header, _ = _read_rows(Path(path))
    return rack_column in header


def read_map_table(
    path,
    rack_column: str = RACK_COLUMN,
    time_column: str = "travel_mm",
    orientation: str | None = None,
    columns=None,
    scalar_first: bool = False,
    euler: str | None = None,
    degrees: bool = False,
) -> MapTable:
    """Read a steered table (see the module docstring).

    Parameters
    ----------
    path : str or Path
        The CSV file.
    rack_column : str
        Name of the rack-travel column (mm).
    time_column, orientation, columns, scalar_first, euler, degrees
        As :func:`quatspline.tables.read_table`.

    Returns
    -------
    MapTable

    Raises
    ------
    TableError
        Naming the file and the line, column or grid node of the problem.
    """
    parts = _Parts(path, time_column, orientation, columns, scalar_first, euler, degrees,
                   MIN_ROWS)  # fmt: skip
    travel_all, rack_all = parts.travel, parts.column(rack_column, "rack travel, mm")
    travel, ti = np.unique(travel_all, return_inverse=True)
    rack, ri = np.unique(rack_all, return_inverse=True)
    for name, lines in (("travel", travel), ("rack", rack)):
        if lines.size < MIN_LINES:
            raise TableError(
                f"{parts.path}: {lines.size} distinct {name} value(s); a map needs at least "
                f"{MIN_LINES} per axis"
            )
    nt, nr = travel.size, rack.size
    node = ti * nr + ri
    first = np.full(nt * nr, -1)
    for row, k in enumerate(node.tolist()):
        if first[k] >= 0:
            raise TableError(
                f"{parts.path}, line {parts.rows[row][0]}: node (travel {travel[ti[row]]!r}, "
                f"rack {rack[ri[row]]!r}) repeats line {parts.rows[first[k]][0]}"
            )
        first[k] = row
    missing = np.flatnonzero(first < 0)
    if missing.size:
        a, b = divmod(int(missing[0]), nr)
        raise TableError(
            f"{parts.path}: grid node (travel {travel[a]!r}, rack {rack[b]!r}) is missing "
            f"({missing.size} of {nt} x {nr} nodes missing; the rows must form a full grid)"
        )
    rotation = parts.rotation()[first]
    optional = {key: v[first].reshape(nt, nr, 3) for key, v in parts.optional().items()}
    return MapTable(str(parts.path), travel, rack, rotation, time_column=time_column,
                    rack_column=rack_column, **optional)  # fmt: skip
