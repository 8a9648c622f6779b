"""Users' look-up tables: reading a CSV of travel, orientation and wheel centre.

A table is a CSV file with a header row (lines starting with ``#`` before
the header are comments) and one row per look-up point; its fields are
separated by ``,``, ``;`` or tabs, whichever splits the header row most (what
spreadsheet programs write in different locales), with decimal points. Columns are found by
name, in any order; other columns are ignored (so the suite's own
``results/datapoints/*.csv`` load as they are).

* Travel: ``travel_mm`` (mm, strictly increasing), or another column named
  by ``time_column``.
* Orientation, one of

  - ``quaternion``: ``qx, qy, qz, qw`` (scalar-last, the default); with
    ``scalar_first=True`` four columns read as ``(w, x, y, z)``, by default
    named ``qw, qx, qy, qz``; other names via ``columns``;
  - ``matrix``: ``r11 .. r33``, ``r_ij`` the element in row i and column j of
    the rotation matrix (space coordinates of the body axes in its columns);
  - ``euler``: three angle columns (default ``euler_1, euler_2, euler_3``)
    with a scipy sequence (``"xyz"`` extrinsic, ``"XYZ"`` intrinsic), in rad
    or, with ``degrees=True``, in degrees.

  Without an explicit choice, the quaternion columns are used if present,
  else the matrix columns.
* Optional wheel centre ``wc_x, wc_y, wc_z`` (mm); optional end rates for the
  clamped boundary: body angular velocity ``wx_body, wy_body, wz_body`` (rad/mm)
  and wheel-centre velocity ``wc_vx, wc_vy, wc_vz`` (mm/mm).

Every problem is a :class:`TableError` (a ValueError) whose message names the
file and the line or column: an unreadable file, a missing or misnamed
column, a cell that is not a finite number, non-increasing travel, too few rows,
a matrix that is not a rotation. Only numpy, scipy and the ``csv`` module are
used (no pandas).
"""

from __future__ import annotations

import csv
import difflib
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from scipy.spatial.transform import Rotation

__all__ = [
    "QUATERNION_COLUMNS",
    "MATRIX_COLUMNS",
    "WHEEL_CENTRE_COLUMNS",
    "Table",
    "TableError",
    "read_table",
    "write_rows",
]

#: Default quaternion columns, scalar-last.
QUATERNION_COLUMNS = ("qx", "qy", "qz", "qw")
#: Rotation-matrix columns, ``r11`` to ``r33`` (``rij``: row i, column j).
MATRIX_COLUMNS = tuple(f"r{i}{j}" for i in (1, 2, 3) for j in (1, 2, 3))
EULER_COLUMNS = ("euler_1", "euler_2", "euler_3")
#: Wheel-centre columns (mm).
WHEEL_CENTRE_COLUMNS = ("wc_x", "wc_y", "wc_z")
BODY_RATE_COLUMNS = ("wx_body", "wy_body", "wz_body")
WHEEL_CENTRE_RATE_COLUMNS = ("wc_vx", "wc_vy", "wc_vz")
ORIENTATIONS = ("quaternion", "matrix", "euler")
#: Largest ``|R^T R - I|`` (any element) accepted for a rotation-matrix row.
MATRIX_ORTHONORMAL_TOL = 1e-6
MIN_ROWS = 2


class TableError(ValueError):
    """A table that cannot be used, with the file and line or column in the message."""


@dataclass(frozen=True)
class Table:
    """A look-up table: travel (mm), orientations and optional wheel centre.

    Attributes
    ----------
    path : str
        The file it was read from.
    travel : ndarray (n,)
        Strictly increasing travel (mm), from column ``time_column``.
    rotation : Rotation, length n
        Upright orientations.
    wheel_centre : ndarray (n, 3) or None
        ``wc_x, wc_y, wc_z`` in mm, when the table has them.
    body_rate : ndarray (n, 3) or None
        ``wx_body, wy_body, wz_body`` (rad/mm), when present.
    wheel_centre_rate : ndarray (n, 3) or None
        ``wc_vx, wc_vy, wc_vz`` (mm/mm), when present.
    time_column : str
    """

    path: str
    travel: np.ndarray
    rotation: Rotation
    wheel_centre: np.ndarray | None = None
    body_rate: np.ndarray | None = None
    wheel_centre_rate: np.ndarray | None = None
    time_column: str = "travel_mm"

    def __len__(self) -> int:
        return self.travel.size

    def subset(self, index) -> Table:
        """The rows ``index`` (e.g. every second point) as a table of their own."""
        index = np.asarray(index)

        def take(a):
            return None if a is None else a[index]

        return Table(
            self.path,
            self.travel[index],
            self.rotation[index],
            take(self.wheel_centre),
            take(self.body_rate),
            take(self.wheel_centre_rate),
            self.time_column,
        )


def _read_rows(path: Path) -> tuple[list[str], list[tuple[int, list[str]]]]:
    """Header and ``(line number, fields)`` of each data row; comments skipped."""
    try:
        text = path.read_text(encoding="utf-8-sig")
    except FileNotFoundError:
        raise TableError(f"{path}: no such file") from None
    except IsADirectoryError:
        raise TableError(f"{path}: is a directory, not a CSV file") from None
    except UnicodeDecodeError as exc:
        raise TableError(
            f"{path}: not a UTF-8 text file ({exc.reason} at byte {exc.start})"
        ) from None
    except OSError as exc:
        raise TableError(f"{path}: cannot read: {exc.strerror or exc}") from None
    header, rows = None, []
    lines = text.splitlines()
    try:
        for lineno, fields in enumerate(csv.reader(lines, delimiter=_delimiter(lines)), start=1):
            if not fields or all(not f.strip() for f in fields):
                continue
            if header is None:
                if fields[0].lstrip().startswith("#"):
                    continue
                header = [f.strip() for f in fields]
                continue
            rows.append((lineno, fields))
    except csv.Error as exc:
        raise TableError(f"{path}: not a readable CSV file: {exc}") from None
    if header is None:
        raise TableError(f"{path}: empty file (no header row)")
    dup = sorted({c for c in header if header.count(c) > 1})
    if dup:
        raise TableError(f"{path}: column {dup[0]!r} appears more than once in the header")
    return header, rows


#: Field separators a table may use: what spreadsheet programs write (``;`` in locales
#: whose decimal mark is a comma, tab for "text" exports); ``,`` unless the header says so.
_DELIMITERS = (",", ";", "\t")


def _delimiter(lines) -> str:
    """The separator of the header (the first line that is not blank or a comment).

    The one that splits it into the most fields (``,`` on a tie), so that a table
    written with ``;`` or tabs reads as it does with commas.
    """
    for line in lines:
        if line.strip() and not line.lstrip().startswith("#"):
            return max(_DELIMITERS, key=lambda d: (line.count(d), d == ","))
    return ","


def _find(path, header, names, why: str) -> list[int]:
    idx = []
    for name in names:
        if name in header:
            idx.append(header.index(name))
            continue
        close = difflib.get_close_matches(name, header, n=1)
        if not close:
            close = [c for c in header if c.lower() == name.lower()]
        hint = f"; did you mean {close[0]!r}? " if close else ". "
        raise TableError(
            f"{path}: missing column {name!r} ({why}){hint}The file has: {', '.join(header)}"
        )
    return idx


def _numbers(path, header, rows, columns: list[int]) -> np.ndarray:
    out = np.empty((len(rows), len(columns)))
    for r, (lineno, fields) in enumerate(rows):
        if len(fields) != len(header):
            raise TableError(
                f"{path}, line {lineno}: {len(fields)} fields, the header has {len(header)}"
            )
        for c, col in enumerate(columns):
            cell = fields[col].strip()
            if not cell:
                raise TableError(
                    f"{path}, line {lineno}, column {header[col]!r}: empty cell (a missing value)"
                )
            try:
                value = float(cell)
            except ValueError:
                comma = (" (a decimal comma? write numbers with a decimal point)"
                         if "," in cell else "")  # fmt: skip
                raise TableError(
                    f"{path}, line {lineno}, column {header[col]!r}: {cell!r} is not a number"
                    f"{comma}"
                ) from None
            if not np.isfinite(value):
                raise TableError(
                    f"{path}, line {lineno}, column {header[col]!r}: {cell} (not a finite number)"
                )
            out[r, c] = value
    return out


def _orientation_kind(header, orientation):
    if orientation is not None:
        if orientation not in ORIENTATIONS:
            raise ValueError(
                f"orientation must be one of {', '.join(ORIENTATIONS)}, got {orientation!r}"
            )
        return orientation
    if all(c in header for c in QUATERNION_COLUMNS):
        return "quaternion"
    if all(c in header for c in MATRIX_COLUMNS):
        return "matrix"
    return "quaternion"  # the missing-column message then names qx, qy, qz, qw


def read_table(
    path,
    time_column: str = "travel_mm",
    orientation: str | None = None,
    columns=None,
    scalar_first: bool = False,
    euler: str | None = None,
    degrees: bool = False,
    min_rows: int = MIN_ROWS,
) -> Table:
    """Read a look-up table (see the module docstring for the columns).

    Parameters
    ----------
    path : str or Path
        The CSV file.
    time_column : str
        Name of the travel column (mm, strictly increasing).
    orientation : {"quaternion", "matrix", "euler"}, optional
        How the orientation is given; ``euler`` implies "euler", otherwise the
        columns present decide (quaternion first).
    columns : sequence of str, optional
        Names of the orientation columns (4 for quaternions in the order of
        ``scalar_first``, 9 for a matrix row-major, 3 Euler angles).
    scalar_first : bool
        Quaternion columns are ``(w, x, y, z)``; default names ``qw, qx, qy, qz``.
    euler : str, optional
        scipy Euler sequence (e.g. ``"ZYX"`` intrinsic, ``"xyz"`` extrinsic).
    degrees : bool
        Euler angles in degrees.
    min_rows : int
        Fewest data rows accepted.

    Raises
    ------
    TableError
        Naming the file and the line or column of the problem.
    """
    parts = _Parts(path, time_column, orientation, columns, scalar_first, euler, degrees, min_rows)
    travel = parts.travel
    step = np.diff(travel)
    if np.any(step <= 0.0):
        k = int(np.flatnonzero(step <= 0.0)[0])
        rows = parts.rows
        raise TableError(
            f"{parts.path}, line {rows[k + 1][0]}, column {time_column!r}: travel "
            f"{float(travel[k + 1])!r} after {float(travel[k])!r} (line {rows[k][0]}); travel "
            "must be strictly increasing"
        )
    return Table(
        str(parts.path), travel, parts.rotation(), time_column=time_column, **parts.optional()
    )


class _Parts:
    """A table file read and its columns found: what :func:`read_table` and maps share."""

    def __init__(self, path, time_column, orientation, columns, scalar_first, euler, degrees,
                 min_rows):  # fmt: skip
        path = Path(path)
        if euler is not None:
            if orientation not in (None, "euler"):
                raise ValueError(f"euler={euler!r} contradicts orientation={orientation!r}")
            orientation = "euler"
        if scalar_first and orientation not in (None, "quaternion"):
            raise ValueError("scalar_first applies only to quaternion columns")
        if degrees and orientation != "euler":
            raise ValueError("degrees applies only to Euler angles (give euler=SEQ)")
        header, rows = _read_rows(path)
        kind = _orientation_kind(header, orientation)
        if kind == "quaternion":
            default = ("qw", "qx", "qy", "qz") if scalar_first else QUATERNION_COLUMNS
            what = "quaternion, scalar-first" if scalar_first else "quaternion, scalar-last"
        elif kind == "matrix":
            default, what = MATRIX_COLUMNS, "rotation matrix, row-major"
        else:
            default, what = EULER_COLUMNS, f"Euler angles {euler}"
        names = tuple(default if columns is None else columns)
        if len(names) != len(default):
            raise ValueError(
                f"{what} needs {len(default)} column names, got {len(names)}: {names}"
            )
        i_time = _find(path, header, [time_column], "travel, mm")
        self._i_rot = _find(path, header, names, what)
        if len(rows) < min_rows:
            raise TableError(f"{path}: {len(rows)} data rows, need at least {min_rows}")
        self.path, self.header, self.rows = path, header, rows
        self._kind, self._flags = kind, (scalar_first, euler, degrees)
        self.travel = _numbers(path, header, rows, i_time)[:, 0]

    def column(self, name: str, why: str) -> np.ndarray:
        """One more numeric column by name (e.g. the rack travel of a map)."""
        return _numbers(self.path, self.header, self.rows, _find(self.path, self.header,
                                                                 [name], why))[:, 0]  # fmt: skip

    def rotation(self) -> Rotation:
        path, header, rows, idx = self.path, self.header, self.rows, self._i_rot
        raw = _numbers(path, header, rows, idx)
        return _rotations(path, header, rows, idx, self._kind, raw, *self._flags)

    def optional(self) -> dict:
        """The optional column groups present (wheel centre, end rates), (n, 3) each."""
        path, header, rows = self.path, self.header, self.rows
        optional = {}
        for key, cols in (
            ("wheel_centre", WHEEL_CENTRE_COLUMNS),
            ("body_rate", BODY_RATE_COLUMNS),
            ("wheel_centre_rate", WHEEL_CENTRE_RATE_COLUMNS),
        ):
            present = [c in header for c in cols]
            if any(present) and not all(present):
                missing = [c for c, p in zip(cols, present, strict=True) if not p]
                raise TableError(
                    f"{path}: has {', '.join(c for c in cols if c in header)} but not "
                    f"{', '.join(missing)} (all three or none)"
                )
            if all(present):
                optional[key] = _numbers(path, header, rows, _find(path, header, cols, key))
        return optional


def _rotations(path, header, rows, idx, kind, raw, scalar_first, euler, degrees) -> Rotation:
    if kind == "quaternion":
        q = raw[:, [1, 2, 3, 0]] if scalar_first else raw
        norm = np.linalg.norm(q, axis=1)
        if np.any(norm == 0.0):
            k = int(np.flatnonzero(norm == 0.0)[0])
            raise TableError(f"{path}, line {rows[k][0]}: zero quaternion")
        return Rotation.from_quat(q / norm[:, None])
    if kind == "matrix":
        m = raw.reshape(-1, 3, 3)
        dev = np.abs(np.einsum("nki,nkj->nij", m, m) - np.eye(3)).max(axis=(1, 2))
        det = np.linalg.det(m)
        bad = np.flatnonzero((dev > MATRIX_ORTHONORMAL_TOL) | (det <= 0.0))
        if bad.size:
            k = int(bad[0])
            raise TableError(
                f"{path}, line {rows[k][0]}: r11..r33 is not a rotation matrix "
                f"(|R^T R - I| = {dev[k]:.2g}, det = {det[k]:.6g})"
            )
        return Rotation.from_matrix(m)
    try:
        return Rotation.from_euler(euler, raw, degrees=degrees)
    except ValueError as exc:
        raise ValueError(f"Euler sequence {euler!r}: {exc}") from None


def write_rows(fh, header, columns) -> None:
    """Write a CSV (header, then one row per index) of float columns to a text stream.

    Floats use ``%.17g``, so a value read back is the same double; LF line ends.

    Parameters
    ----------
    fh : file-like
        A text stream open for writing.
    header : sequence of str
        The column names.
    columns : sequence of array_like
        One 1-D array of floats per column, all of one length.
    """
    fh.write(",".join(header) + "\n")
    data = np.column_stack([np.asarray(c, dtype=float) for c in columns])
    for row in data:
        fh.write(",".join(format(float(v), ".17g") for v in row) + "\n")
