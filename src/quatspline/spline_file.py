"""Spline files: a fitted :class:`~quatspline.QuaternionBSpline` as JSON.

:meth:`QuaternionBSpline.save(path, metadata=None) <quatspline.QuaternionBSpline.save>`
writes, :meth:`QuaternionBSpline.load(path) <quatspline.QuaternionBSpline.load>`
reads. A loaded spline evaluates bit-identically to the saved one (every
float is written with Python's shortest round-trip ``repr``), without
solving again.

Format (version 1), one JSON object:

``format``
    ``"quatspline.QuaternionBSpline"``.
``version``
    Integer format version (1). A file with a larger version is refused.
``times``
    Data times T_0..T_{n-1} (any unit; mm of wheel travel in this project).
``quaternions``
    Data rotations, unit quaternions, scalar-last ``[x, y, z, w]``.
``knot_extension``, ``knots``
    How the knots beyond the ends were placed and the full knot vector
    T_{-3}..T_{n+2} (checked against the times on loading).
``boundary``, ``start_rate``, ``end_rate``
    End conditions; the rates (body frame, rad per unit of t) for
    ``"clamped"``, else null.
``solver``
    ``{"name", "tol" (rad), "max_iter"}`` as used for the fit (``max_iter``
    null: the fixed point's adaptive sweep budget).
``extrapolate``
    Whether queries beyond the data range are allowed.
``state``
    The curve itself: ``controls`` q_{-1}..q_n (n + 2 unit quaternions,
    scalar-last) and ``links`` w_0..w_n (n + 1 rotation vectors, rad). Segment
    i is ``q_{i-1} exp(B~_i w_i) exp(B~_{i+1} w_{i+1}) exp(B~_{i+2} w_{i+2})``;
    links may be longer than pi, so the controls alone do not define the
    curve.
``diagnostics``
    ``iterations``, ``residual`` (rad), ``residual_history``, ``converged``.
``metadata``
    The caller's dictionary, stored verbatim (JSON values only), or ``{}``.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

__all__ = ["FORMAT", "VERSION", "write", "read"]

FORMAT = "quatspline.QuaternionBSpline"
VERSION = 1


def _floats(a) -> list:
    return np.asarray(a, dtype=float).tolist()


def write(spline, path, metadata: dict | None = None) -> None:
    """Write ``spline`` to ``path`` (see the module docstring for the format)."""
    if metadata is None:
        metadata = dict(spline.metadata)
    if not isinstance(metadata, dict):
        raise ValueError(f"metadata must be a dict, got {type(metadata).__name__}")
    doc = {
        "format": FORMAT,
        "version": VERSION,
        "times": _floats(spline.times),
        "quaternions": _floats(spline._data),
        "knot_extension": spline.knot_extension,
        "knots": _floats(spline.knots),
        "boundary": spline.boundary,
        "start_rate": None if spline.start_rate is None else _floats(spline.start_rate),
        "end_rate": None if spline.end_rate is None else _floats(spline.end_rate),
        "solver": {"name": spline.solver, "tol": spline.tol, "max_iter": spline.max_iter},
        "extrapolate": spline.extrapolate,
        "state": {"controls": _floats(spline._controls), "links": _floats(spline._links)},
        "diagnostics": {
            "iterations": int(spline.iterations),
            "residual": float(spline.residual),
            "residual_history": [float(x) for x in spline.residual_history],
            "converged": bool(spline.converged),
        },
        "metadata": metadata,
    }
    try:
        text = json.dumps(doc, indent=1, allow_nan=False)
    except (TypeError, ValueError) as err:
        raise ValueError(f"metadata cannot be stored as JSON: {err}") from None
    Path(path).write_text(text + "\n", encoding="utf-8")


def _array(doc, key, shape_tail, what=None):
    what = what or key
    try:
        a = np.array(doc[key], dtype=float)
    except KeyError:
        raise ValueError(f"spline file: missing {what!r}") from None
    except (TypeError, ValueError):
        raise ValueError(f"spline file: {what!r} must be an array of numbers") from None
    if a.ndim != 1 + len(shape_tail) or a.shape[1:] != shape_tail:
        raise ValueError(f"spline file: {what!r} has shape {a.shape}")
    if not np.all(np.isfinite(a)):
        raise ValueError(f"spline file: {what!r} contains NaN or inf")
    return a


def read(path) -> dict:
    """Parse and check a spline file; returns its fields as arrays and values.

    Raises ValueError for a file that is not valid JSON, not a spline file,
    written by a newer format version, or inconsistent (shapes, knots).
    """
    try:
        doc = json.loads(Path(path).read_text(encoding="utf-8"))
    except (UnicodeDecodeError, json.JSONDecodeError) as err:
        raise ValueError(f"{path}: not a quatspline spline file (invalid JSON: {err})") from None
    if not isinstance(doc, dict) or doc.get("format") != FORMAT:
        raise ValueError(f"{path}: not a quatspline spline file (no 'format': {FORMAT!r})")
    version = doc.get("version")
    if isinstance(version, bool) or not isinstance(version, int) or version < 1:
        raise ValueError(f"{path}: spline file has an invalid format version {version!r}")
    if version > VERSION:
        raise ValueError(
            f"{path}: spline file format version {version} is newer than this quatspline "
            f"reads (up to {VERSION}); upgrade quatspline"
        )
    try:
        times = _array(doc, "times", ())
        n = times.size
        out = {
            "times": times,
            "quaternions": _array(doc, "quaternions", (4,)),
            "knots": _array(doc, "knots", ()),
            "controls": _array(doc["state"], "controls", (4,), "state.controls"),
            "links": _array(doc["state"], "links", (3,), "state.links"),
            "knot_extension": doc["knot_extension"],
            "boundary": doc["boundary"],
            "solver": str(doc["solver"]["name"]),
            "tol": float(doc["solver"]["tol"]),
            "max_iter": None
            if doc["solver"]["max_iter"] is None
            else int(doc["solver"]["max_iter"]),
            "extrapolate": doc["extrapolate"],
            "iterations": int(doc["diagnostics"]["iterations"]),
            "residual": float(doc["diagnostics"]["residual"]),
            "residual_history": [float(x) for x in doc["diagnostics"]["residual_history"]],
            "converged": bool(doc["diagnostics"]["converged"]),
            "metadata": doc.get("metadata", {}),
        }
        for key in ("start_rate", "end_rate"):
            out[key] = None if doc[key] is None else _array(doc, key, (), key)
    except (KeyError, TypeError) as err:
        raise ValueError(f"{path}: spline file is missing or malformed: {err!r}") from None
    shapes = {
        "quaternions": (n, 4),
        "knots": (n + 6,),
        "controls": (n + 2, 4),
        "links": (n + 1, 3),
    }
    for key, shape in shapes.items():
        if out[key].shape != shape:
            raise ValueError(
                f"{path}: spline file {key!r} has shape {out[key].shape}, expected {shape} "
                f"for {n} data times"
            )
    for key in ("quaternions", "controls"):
        norm = np.sqrt(np.sum(out[key] ** 2, axis=1))
        if not np.all(np.abs(norm - 1.0) < 1e-12):
            raise ValueError(f"{path}: spline file {key!r} are not unit quaternions")
    if not isinstance(out["extrapolate"], bool):
        raise ValueError(f"{path}: spline file 'extrapolate' must be true or false")
    if not isinstance(out["metadata"], dict):
        raise ValueError(f"{path}: spline file 'metadata' must be an object")
    if not all(math.isfinite(x) for x in out["residual_history"]):
        raise ValueError(f"{path}: spline file 'residual_history' contains NaN or inf")
    return out
