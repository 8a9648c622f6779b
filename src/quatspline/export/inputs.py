"""What an export reads: a spline file or object, as the arrays the C code is made from.

A file written by ``quatspline fit`` (a :class:`~quatspline.pose.PoseSpline`:
orientation and wheel centre) or a bare :class:`~quatspline.QuaternionBSpline`
file gives a :class:`Curve`; a steered map's file (a
:class:`~quatspline.pose.PoseSurface` or bare :class:`~quatspline.QuaternionSurface`)
a :class:`Surface`. The arrays are taken from the loaded objects, the ones
their evaluation uses, so the exported code evaluates the same numbers. The
wheel's spin axis, when ``quatspline fit --spin-axis`` stored it, comes from the
file's ``metadata["user"]["spin_axis"]``.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from quatspline.pose import PoseSpline, PoseSurface
from quatspline.spline import QuaternionBSpline
from quatspline.surface import SURFACE_FORMAT, QuaternionSurface

__all__ = ["Curve", "Surface", "load", "prepare"]


@dataclass(frozen=True)
class Curve:
    """A 1-D table to export: the curve, its wheel-centre cubic, the spin axis.

    Attributes
    ----------
    spline : QuaternionBSpline
    position : scipy.interpolate.PPoly or None
        The wheel-centre cubic (breakpoints = the spline's times), mm.
    spin_axis : ndarray (3,) or None
        The wheel's spin axis at the design pose (any length), for camber and toe.
    source : str
        Where it came from (a file name), for the generated files' comments.
    """

    spline: QuaternionBSpline
    position: object
    spin_axis: np.ndarray | None
    source: str


@dataclass(frozen=True)
class Surface:
    """A 2-D map to export: the surface, its wheel-centre bicubic, the spin axis.

    ``position`` is the wheel centre's :class:`scipy.interpolate.NdBSpline` or None.
    """

    surface: QuaternionSurface
    position: object
    spin_axis: np.ndarray | None
    source: str


def load(path):
    """The pose (curve or map) in a file written by ``quatspline fit`` or a spline's ``save``.

    Parameters
    ----------
    path : str or pathlib.Path
        The JSON file.

    Returns
    -------
    PoseSpline, QuaternionBSpline, PoseSurface or QuaternionSurface
        What the file holds.

    Raises
    ------
    ValueError
        Naming the file, for a file that is no spline file, of a newer format
        version, or corrupt.
    OSError
        When it cannot be read.
    """
    path = Path(path)
    text = path.read_text(encoding="utf-8")
    try:
        doc = json.loads(text)
    except json.JSONDecodeError as err:
        raise ValueError(f"{path}: not a quatspline spline file (invalid JSON: {err})") from None
    if isinstance(doc, dict) and doc.get("format") == SURFACE_FORMAT:
        return PoseSurface.load(path)
    return PoseSpline.load(path)


def _spin_axis(value, what):
    if value is None:
        return None
    try:
        a = np.array(value, dtype=float)
    except (TypeError, ValueError):
        a = np.full(1, np.nan)
    if a.shape != (3,) or not np.all(np.isfinite(a)) or not np.any(a):
        raise ValueError(f"{what} must be three finite numbers, not all zero, got {value!r}")
    return a


def prepare(obj, spin_axis=None, source: str | None = None):
    """A :class:`Curve` or :class:`Surface` from a pose, a spline or a surface object.

    ``spin_axis`` (3,) overrides the one stored in a loaded pose's metadata
    (``quatspline fit --spin-axis``); ``source`` names the origin in the comments.
    """
    user = obj.metadata if isinstance(obj, (PoseSpline, PoseSurface)) else None
    stored = user.get("spin_axis") if isinstance(user, dict) else None
    axis = _spin_axis(spin_axis, "spin_axis") if spin_axis is not None else None
    if axis is None and stored is not None:
        axis = _spin_axis(stored, "the file's metadata spin_axis")
    source = str(source or "a spline in memory")
    if isinstance(obj, PoseSpline):
        return Curve(obj.orientation, obj.position, axis, source)
    if isinstance(obj, QuaternionBSpline):
        return Curve(obj, None, axis, source)
    if isinstance(obj, PoseSurface):
        return Surface(obj.orientation, obj._position, axis, source)
    if isinstance(obj, QuaternionSurface):
        return Surface(obj, None, axis, source)
    raise ValueError(
        f"cannot export a {type(obj).__name__}: expected a PoseSpline, QuaternionBSpline, "
        "PoseSurface or QuaternionSurface"
    )
