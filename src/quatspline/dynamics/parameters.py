"""Corner parameters: one YAML file per geometry (``configs/dynamics/``), SI inside.

File layout (every key required unless marked optional; an unknown key is a
``ValueError`` naming it)::

    geometry: hmmwv_front          # configs/suspension/<geometry>.yaml (or a path)
    source: "where the numbers come from"   # free text
    notes: "..."                   # optional free text
    gravity_m_per_s2: 9.81         # optional, default 9.81
    body:                          # upright + wheel, one rigid body
      mass_kg: 84.0
      centre_of_mass_mm: null      # optional: null = the wheel centre, else [x, y, z]
                                   # at the design pose, vehicle frame, mm
      inertia_kg_m2: [[..], [..], [..]]   # about the centre of mass, upright frame
    spring:                        # coil-over: spring and damper on one line
      chassis_point_mm: [x, y, z]  # vehicle frame
      upright_point: lower_ball_joint   # a hardpoint moving with the upright, or [x, y, z] mm
      rate_N_per_mm: 40.0
      damping_N_s_per_mm: 4.0
    tyre:
      rate_N_per_mm: 350.0
      static_load_N: 6400.0        # tyre force at the design pose on a flat road

Conversions on load: mm -> m (x 1e-3), N/mm -> N/m (x 1e3), N s/mm -> N s/m
(x 1e3); the inertia is in kg m^2 as given. The upright frame is the body
frame of the kinematics: the vehicle axes (x forward, y left, z up) carried
by the upright from its design pose, so the inertia is the tensor in the
vehicle axes at the design pose. The wheel's spin is not modelled: the
inertia is that of the non-spinning parts plus the wheel's diametral
moments (the spin-axis moment of the wheel belongs to the free spin).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import yaml

__all__ = ["CornerParameters", "load_parameters", "parameters_from_mapping"]

_TOP = {"geometry", "source", "notes", "gravity_m_per_s2", "body", "spring", "tyre"}
_BODY = {"mass_kg", "centre_of_mass_mm", "inertia_kg_m2"}
_SPRING = {"chassis_point_mm", "upright_point", "rate_N_per_mm", "damping_N_s_per_mm"}
_TYRE = {"rate_N_per_mm", "static_load_N"}
_REPO = Path(__file__).resolve().parents[3]


@dataclass(frozen=True)
class CornerParameters:
    """A corner's inertia, spring, damper and tyre, in SI.

    Attributes
    ----------
    name : str
        The parameter set's name (the geometry's).
    geometry : Path
        The suspension geometry file.
    mass : float
        Upright and wheel, kg.
    centre_of_mass : ndarray (3,) or None
        Design-pose centre of mass, mm, vehicle frame (None: the wheel centre).
    inertia : ndarray (3, 3)
        About the centre of mass, upright frame, kg m^2 (symmetric positive definite).
    spring_chassis : ndarray (3,)
        Chassis end of the coil-over, mm.
    spring_upright : str or ndarray (3,)
        Upright end: a hardpoint name (its design position) or a point in mm.
    spring_rate, damping : float
        N/m and N s/m along the coil-over.
    tyre_rate : float
        N/m, vertical.
    static_tyre_load : float
        N, tyre force at the design pose.
    gravity : float
        m/s^2, along -z.
    source : str
        Where the numbers come from.
    """

    name: str
    geometry: Path
    mass: float
    centre_of_mass: np.ndarray | None
    inertia: np.ndarray
    spring_chassis: np.ndarray
    spring_upright: str | np.ndarray
    spring_rate: float
    damping: float
    tyre_rate: float
    static_tyre_load: float
    gravity: float = 9.81
    source: str = ""

    def model(self):
        """The exact suspension model of :attr:`geometry` (built once per parameter set).

        The model is read-only after construction, so the exact source, the
        tables' corners and the Exudyn model of one parameter set share it
        (its travel -> angle table costs ~0.2 s to build).
        """
        model = self.__dict__.get("_model")
        if model is None:
            from quatspline.suspension import load_model

            model = load_model(self.geometry)
            object.__setattr__(self, "_model", model)  # a cache, not a field
        return model

    def upright_point(self, model) -> np.ndarray:
        """Design-pose position (mm) of the coil-over's upright end on ``model``'s geometry."""
        if isinstance(self.spring_upright, str):
            moving = model._MOVING
            if self.spring_upright not in moving:
                raise ValueError(
                    f"spring.upright_point: {self.spring_upright!r} is not a point of the "
                    f"upright of {model.geometry.name!r} (one of {', '.join(moving)})"
                )
            p = np.array(model.geometry[self.spring_upright], dtype=float)
        else:
            p = np.array(self.spring_upright, dtype=float)
        if np.linalg.norm(p - self.spring_chassis) <= 1e-6:
            raise ValueError("spring.chassis_point_mm: the coil-over has zero length")
        return p


def _keys(data, allowed, where):
    if not isinstance(data, Mapping):
        raise ValueError(f"{where}: expected a mapping, got {type(data).__name__}")
    unknown = sorted(set(data) - allowed)
    if unknown:
        allowed_keys = ", ".join(sorted(allowed))
        raise ValueError(f"{where}{unknown[0]}: unknown key (allowed: {allowed_keys})")


def _number(data, key, where, positive=True, minimum=None):
    if key not in data:
        raise ValueError(f"{where}{key}: missing")
    try:
        x = float(data[key])
    except (TypeError, ValueError):
        raise ValueError(f"{where}{key}: not a number ({data[key]!r})") from None
    if not math.isfinite(x) or (positive and x <= 0.0) or (minimum is not None and x < minimum):
        need = "positive" if positive else f">= {minimum}"
        raise ValueError(f"{where}{key}: must be finite and {need}, got {x!r}")
    return x


def _point(value, key):
    try:
        p = np.array(value, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{key}: not a point [x, y, z] ({value!r})") from None
    if p.shape != (3,) or not np.all(np.isfinite(p)):
        raise ValueError(f"{key}: not a finite point [x, y, z] ({value!r})")
    return p


def parameters_from_mapping(data: Mapping, origin: str = "<mapping>") -> CornerParameters:
    """:class:`CornerParameters` from a parsed YAML mapping (layout in the module docstring).

    Parameters
    ----------
    data : Mapping
        The parsed file: ``geometry``, ``body``, ``spring``, ``tyre`` (units
        as in the module docstring).
    origin : str
        Where it came from, for the messages.

    Returns
    -------
    CornerParameters
        In SI units.

    Raises
    ------
    ValueError
        Naming the key: unknown or missing keys, a non-positive mass or rate,
        a negative damping, an inertia that is not symmetric positive
        definite, a zero-length coil-over (checked against the geometry by
        :class:`~quatspline.dynamics.corner.CornerDynamics`).
    """
    _keys(data, _TOP, "")
    for part in ("geometry", "body", "spring", "tyre"):
        if part not in data:
            raise ValueError(f"{part}: missing")
    body, spring, tyre = data["body"], data["spring"], data["tyre"]
    _keys(body, _BODY, "body.")
    _keys(spring, _SPRING, "spring.")
    _keys(tyre, _TYRE, "tyre.")
    mass = _number(body, "mass_kg", "body.")
    com = body.get("centre_of_mass_mm")
    com = None if com is None else _point(com, "body.centre_of_mass_mm")
    if "inertia_kg_m2" not in body:
        raise ValueError("body.inertia_kg_m2: missing")
    try:
        inertia = np.array(body["inertia_kg_m2"], dtype=float)
    except (TypeError, ValueError):
        raise ValueError("body.inertia_kg_m2: not a 3 x 3 matrix of numbers") from None
    if inertia.shape == (3,):
        inertia = np.diag(inertia)
    if inertia.shape != (3, 3) or not np.all(np.isfinite(inertia)):
        raise ValueError(f"body.inertia_kg_m2: not a finite 3 x 3 matrix (shape {inertia.shape})")
    if not np.allclose(inertia, inertia.T, rtol=0.0, atol=1e-12 * np.abs(inertia).max()):
        raise ValueError("body.inertia_kg_m2: not symmetric")
    if np.linalg.eigvalsh(inertia).min() <= 0.0:
        raise ValueError("body.inertia_kg_m2: not positive definite")
    chassis = _point(spring.get("chassis_point_mm"), "spring.chassis_point_mm")
    upright = spring.get("upright_point")
    if upright is None:
        raise ValueError("spring.upright_point: missing")
    if not isinstance(upright, str):
        upright = _point(upright, "spring.upright_point")
        if np.linalg.norm(upright - chassis) <= 1e-6:
            raise ValueError("spring.chassis_point_mm: the coil-over has zero length")
    geometry = Path(str(data["geometry"]))
    if geometry.suffix != ".yaml":
        geometry = _REPO / "configs" / "suspension" / f"{geometry}.yaml"
    return CornerParameters(
        name=geometry.stem,
        geometry=geometry,
        mass=mass,
        centre_of_mass=com,
        inertia=inertia,
        spring_chassis=chassis,
        spring_upright=upright,
        spring_rate=1e3 * _number(spring, "rate_N_per_mm", "spring."),
        damping=1e3 * _number(spring, "damping_N_s_per_mm", "spring.", False, 0.0),
        tyre_rate=1e3 * _number(tyre, "rate_N_per_mm", "tyre."),
        static_tyre_load=_number(tyre, "static_load_N", "tyre."),
        gravity=_number(data, "gravity_m_per_s2", "") if "gravity_m_per_s2" in data else 9.81,
        source=str(data.get("source", "")),
    )


def load_parameters(path: str | Path) -> CornerParameters:
    """Read a corner's parameter file (:func:`parameters_from_mapping`); errors name the file.

    Parameters
    ----------
    path : str or pathlib.Path
        A YAML file such as ``configs/dynamics/hmmwv_front.yaml``.

    Returns
    -------
    CornerParameters
        In SI units.

    Raises
    ------
    ValueError
        Naming the file and the key.
    """
    path = Path(path)
    with path.open(encoding="utf-8") as fh:
        data = yaml.safe_load(fh)
    try:
        return parameters_from_mapping(data, str(path))
    except ValueError as err:
        raise ValueError(f"{path}: {err}") from None
