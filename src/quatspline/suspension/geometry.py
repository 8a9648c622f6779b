"""Suspension hardpoint geometry: YAML loading, validation and unit conversion.

A geometry file describes the left front corner of a vehicle in the vehicle
frame (x forward, y left, z up) and stores the hardpoints exactly as published,
together with the published length unit and the source. On load every point
is converted to millimetres.

File layout (all keys required unless marked optional)::

    name: hmmwv_front
    type: double-wishbone  # optional: double-wishbone (default) or macpherson
    source: "where the numbers come from (file, function, licence)"
    units: in            # one of: mm, cm, m, in
    hardpoints:          # [x, y, z] in `units`, vehicle frame; for double-wishbone:
      wheel_center: [...]
      upper_arm_front: [...]
      upper_arm_rear: [...]
      upper_ball_joint: [...]
      lower_arm_front: [...]
      lower_arm_rear: [...]
      lower_ball_joint: [...]
      tie_rod_inner: [...]
      tie_rod_outer: [...]
    spin_axis: [0, 1, 0] # optional, design wheel spin axis (unitless, outboard)
    rack_axis: [0, 1, 0] # optional, direction tie_rod_inner moves for positive rack travel

A ``macpherson`` corner has the hardpoints :data:`MACPHERSON_HARDPOINTS`
instead: ``wheel_center``, ``lower_arm_front``, ``lower_arm_rear``,
``lower_ball_joint``, ``strut_top`` (chassis top mount), ``strut_lower`` (a
point of the strut axis fixed in the upright), ``tie_rod_inner``,
``tie_rod_outer``. The hardpoints required depend on the type
(:data:`HARDPOINTS_BY_TYPE`); a missing or unknown one is a ``ValueError``
naming it and the type.

Any other top-level key (``description``, ``licence``, ``notes`` ...) is kept
as free text and ignored by the model.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType

import numpy as np
import yaml

__all__ = [
    "HARDPOINTS",
    "HARDPOINTS_BY_TYPE",
    "MACPHERSON_HARDPOINTS",
    "MECHANISM_TYPES",
    "UNITS_TO_MM",
    "Geometry",
    "geometry_from_mapping",
    "load_geometry",
]

#: Hardpoint names, in a fixed order. Chrono names in brackets:
#: wheel_center (SPINDLE), upper_arm_front/rear (UCA_F/UCA_B), upper_ball_joint
#: (UCA_U), lower_arm_front/rear (LCA_F/LCA_B), lower_ball_joint (LCA_U),
#: tie_rod_inner (TIEROD_C), tie_rod_outer (TIEROD_U).
HARDPOINTS = (
    "wheel_center",
    "upper_arm_front",
    "upper_arm_rear",
    "upper_ball_joint",
    "lower_arm_front",
    "lower_arm_rear",
    "lower_ball_joint",
    "tie_rod_inner",
    "tie_rod_outer",
)

#: MacPherson-strut hardpoint names. Chrono names in brackets: wheel_center
#: (SPINDLE), lower_arm_front/rear (LCA_F/LCA_B), lower_ball_joint (LCA_U),
#: strut_top (SHOCK_C, chassis top mount), strut_lower (SHOCK_U, on the strut
#: axis, fixed in the upright), tie_rod_inner (TIEROD_C), tie_rod_outer (TIEROD_U).
MACPHERSON_HARDPOINTS = (
    "wheel_center",
    "lower_arm_front",
    "lower_arm_rear",
    "lower_ball_joint",
    "strut_top",
    "strut_lower",
    "tie_rod_inner",
    "tie_rod_outer",
)

#: Hardpoint names of each mechanism type (the ``type:`` key of a geometry file).
HARDPOINTS_BY_TYPE = MappingProxyType(
    {"double-wishbone": HARDPOINTS, "macpherson": MACPHERSON_HARDPOINTS}
)
#: Accepted values of ``type:``; files without the key are double wishbones.
MECHANISM_TYPES = tuple(HARDPOINTS_BY_TYPE)

#: Accepted length units and their size in millimetres (the inch is exact).
UNITS_TO_MM = MappingProxyType({"mm": 1.0, "cm": 10.0, "m": 1000.0, "in": 25.4})

_REQUIRED_KEYS = ("name", "source", "units", "hardpoints")


def _readonly(a: np.ndarray) -> np.ndarray:
    a = np.array(a, dtype=float)
    a.setflags(write=False)
    return a


@dataclass(frozen=True)
class Geometry:
    """Hardpoints of one suspension corner, in mm, vehicle frame.

    Attributes
    ----------
    name : str
        Short identifier (e.g. ``"hmmwv_front"``).
    source : str
        Where the published numbers come from.
    units_published : str
        Length unit of the published numbers (``"in"``, ``"m"`` ...).
    hardpoints : Mapping[str, ndarray]
        Read-only ``(3,)`` float arrays in mm, keys
        ``HARDPOINTS_BY_TYPE[mechanism]``; x forward, y left, z up.
        ``geometry[name]`` returns a writable copy (scipy's ``Rotation.apply``
        rejects read-only arrays).
    spin_axis : ndarray
        Read-only unit ``(3,)`` design spin axis of the wheel, pointing
        outboard; ``(0, 1, 0)`` unless the file gives one.
    mechanism : str
        One of :data:`MECHANISM_TYPES`; ``"double-wishbone"`` by default.
    rack_axis : ndarray
        Read-only unit ``(3,)`` direction in which a positive rack travel moves
        ``tie_rod_inner``; ``(0, 1, 0)`` (the vehicle's +y, to the left)
        unless the file gives one (key ``rack_axis``).
    """

    name: str
    source: str
    units_published: str
    hardpoints: Mapping[str, np.ndarray]
    spin_axis: np.ndarray = field(default_factory=lambda: _readonly([0.0, 1.0, 0.0]))
    mechanism: str = "double-wishbone"
    rack_axis: np.ndarray = field(default_factory=lambda: _readonly([0.0, 1.0, 0.0]))

    def __post_init__(self) -> None:
        if self.mechanism not in HARDPOINTS_BY_TYPE:
            raise ValueError(
                f"geometry {self.name!r}: unknown type {self.mechanism!r}; expected one of "
                f"{list(MECHANISM_TYPES)}"
            )
        names = HARDPOINTS_BY_TYPE[self.mechanism]
        missing = [k for k in names if k not in self.hardpoints]
        if missing:
            raise ValueError(
                f"geometry {self.name!r}: missing hardpoint(s) {missing} for type "
                f"{self.mechanism!r}"
            )
        extra = sorted(set(self.hardpoints) - set(names))
        if extra:
            raise ValueError(
                f"geometry {self.name!r}: unknown hardpoint(s) {extra} for type "
                f"{self.mechanism!r}; expected {list(names)}"
            )
        pts = {}
        for k in names:
            v = np.asarray(self.hardpoints[k], dtype=float)
            if v.shape != (3,) or not np.all(np.isfinite(v)):
                raise ValueError(
                    f"geometry {self.name!r}: hardpoint {k!r} must be 3 finite numbers, got {v!r}"
                )
            pts[k] = _readonly(v)
        object.__setattr__(self, "hardpoints", MappingProxyType(pts))
        for key in ("spin_axis", "rack_axis"):
            a = np.asarray(getattr(self, key), dtype=float)
            n = float(np.linalg.norm(a)) if a.shape == (3,) else math.nan
            if not (np.all(np.isfinite(a)) and n > 0.0):
                raise ValueError(
                    f"geometry {self.name!r}: {key} must be 3 finite numbers, not all zero"
                )
            object.__setattr__(self, key, _readonly(a / n))

    def __getitem__(self, name: str) -> np.ndarray:
        """Hardpoint ``name`` in mm (a writable copy)."""
        return np.array(self.hardpoints[name])


def _vector(value, where: str) -> list[float]:
    if not isinstance(value, list | tuple) or len(value) != 3:
        raise ValueError(f"{where} must be a list of 3 numbers, got {value!r}")
    out = []
    for x in value:
        # bool is an int subclass; YAML 'yes'/'no' would sneak through otherwise.
        if isinstance(x, bool) or not isinstance(x, int | float):
            raise ValueError(f"{where} must be a list of 3 numbers, got {value!r}")
        out.append(float(x))
    return out


def geometry_from_mapping(data: Mapping, origin: str = "<mapping>") -> Geometry:
    """Build a :class:`Geometry` from a parsed YAML mapping.

    Parameters
    ----------
    data : Mapping
        Content of a geometry file (see the module docstring).
    origin : str
        Used in error messages (usually the file path).

    Raises
    ------
    ValueError
        On missing or mistyped keys, unknown units or bad vectors; the message
        names the offending key.
    """
    if not isinstance(data, Mapping):
        raise ValueError(f"{origin}: top level must be a mapping, got {type(data).__name__}")
    missing = [k for k in _REQUIRED_KEYS if k not in data]
    if missing:
        raise ValueError(f"{origin}: missing required key(s) {missing}")
    for k in ("name", "source", "units"):
        if not isinstance(data[k], str) or not data[k].strip():
            raise ValueError(f"{origin}: key {k!r} must be a non-empty string, got {data[k]!r}")
    units = data["units"].strip()
    if units not in UNITS_TO_MM:
        raise ValueError(
            f"{origin}: unknown units {units!r}; expected one of {sorted(UNITS_TO_MM)}"
        )
    mechanism = data.get("type", "double-wishbone")
    if not isinstance(mechanism, str) or mechanism.strip() not in HARDPOINTS_BY_TYPE:
        raise ValueError(
            f"{origin}: unknown type {mechanism!r}; expected one of {list(MECHANISM_TYPES)}"
        )
    mechanism = mechanism.strip()
    names = HARDPOINTS_BY_TYPE[mechanism]
    raw = data["hardpoints"]
    if not isinstance(raw, Mapping):
        raise ValueError(f"{origin}: key 'hardpoints' must be a mapping of name -> [x, y, z]")
    missing = [k for k in names if k not in raw]
    if missing:
        raise ValueError(f"{origin}: missing hardpoint(s) {missing} for type {mechanism!r}")
    extra = sorted(set(raw) - set(names))
    if extra:
        raise ValueError(
            f"{origin}: unknown hardpoint(s) {extra} for type {mechanism!r}; expected {list(names)}"
        )
    scale = UNITS_TO_MM[units]
    points = {k: np.array(_vector(raw[k], f"{origin}: hardpoint {k!r}")) * scale for k in names}
    kwargs = {}
    for key in ("spin_axis", "rack_axis"):
        if key in data:
            kwargs[key] = np.array(_vector(data[key], f"{origin}: key {key!r}"))
    return Geometry(
        name=data["name"].strip(),
        source=" ".join(data["source"].split()),
        units_published=units,
        hardpoints=points,
        mechanism=mechanism,
        **kwargs,
    )


def load_geometry(path: str | Path) -> Geometry:
    """Load a suspension geometry file and convert it to millimetres.

    Parameters
    ----------
    path : str or Path
        YAML file, e.g. ``configs/suspension/hmmwv_front.yaml``.

    Returns
    -------
    Geometry
        Hardpoints in mm, vehicle frame (x forward, y left, z up).

    Raises
    ------
    ValueError
        If the file is not valid YAML or misses/mistypes a key or has unknown units.
    FileNotFoundError
        If ``path`` does not exist.
    """
    path = Path(path)
    with path.open(encoding="utf-8") as fh:
        try:
            data = yaml.safe_load(fh)
        except yaml.YAMLError as exc:
            raise ValueError(f"{path}: not valid YAML ({exc})") from exc
    return geometry_from_mapping(data, origin=str(path))
