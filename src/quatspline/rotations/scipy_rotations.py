"""Fast construction of scipy Rotations from unit quaternions the library computed.

``Rotation.from_quat`` validates and normalises its input through scipy's
array-API layer, about 25 us per call, which dominates a single spline query.
The curve's quaternions are unit by construction, so they can skip that, as
scipy does internally for its own results (``Rotation._from_raw_quat``). This
module copies the state of a template rotation made by the public
constructor and swaps in the quaternion; at import it checks that the result
behaves exactly like ``Rotation.from_quat`` on a probe, and otherwise (a scipy
with another internal layout) uses the public constructor throughout.
Quaternions are scalar-last ``(x, y, z, w)``.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation

__all__ = ["from_unit_quat", "FAST"]


def _templates():
    single = Rotation.from_quat([0.0, 0.0, 0.0, 1.0])
    many = Rotation.from_quat([[0.0, 0.0, 0.0, 1.0], [0.0, 0.0, 0.0, 1.0]])
    return dict(vars(single)), dict(vars(many))


def _raw(state, quat):
    rot = object.__new__(Rotation)
    rot.__dict__.update(state)
    rot._quat = quat
    return rot


def _probe() -> bool:
    try:
        single, many = _templates()
        if set(single) != {"_xp", "_single", "_backend", "_quat"}:
            return False
        if single["_quat"].shape != (1, 4):
            return False
        q = np.array([0.36, -0.48, 0.0, 0.8])
        a, b = _raw(single, q[None].copy()), Rotation.from_quat(q)
        qs = np.array([q, [0.0, 0.6, 0.0, 0.8]])
        c, d = _raw(many, qs.copy()), Rotation.from_quat(qs)
        return (
            a.single
            and not c.single
            and len(c) == 2
            and np.array_equal(a.as_quat(), b.as_quat())
            and np.array_equal(c.as_quat(), d.as_quat())
            and np.array_equal((a * c).as_quat(), (b * d).as_quat())
            and np.array_equal(c[1].as_quat(), d[1].as_quat())
        )
    except Exception:  # noqa: BLE001 -- any surprise: use the public constructor
        return False


FAST = _probe()
_SINGLE, _MANY = _templates() if FAST else (None, None)


def from_unit_quat(quat, fast: bool | None = None) -> Rotation:
    """Rotation of a unit quaternion (4,) (single) or of unit quaternions (N, 4).

    ``fast`` (default: :data:`FAST`) skips scipy's validation; the caller
    guarantees finite, unit-norm input.
    """
    if not (FAST if fast is None else fast):
        return Rotation.from_quat(quat)
    q = np.asarray(quat, dtype=float)
    if q.ndim == 1:
        return _raw(_SINGLE, q.reshape(1, 4).copy())
    return _raw(_MANY, np.ascontiguousarray(q, dtype=float))
