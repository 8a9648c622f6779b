"""Pick the mechanism class of a geometry from its ``type:``.

>>> from quatspline.suspension import load_model
>>> load_model("configs/suspension/bmw_e90_front.yaml")  # doctest: +SKIP
MacPhersonStrut('bmw_e90_front', travel ...)
"""

from __future__ import annotations

from pathlib import Path
from types import MappingProxyType

from quatspline.suspension.geometry import Geometry, load_geometry
from quatspline.suspension.kinematics import DoubleWishbone, SuspensionCorner
from quatspline.suspension.macpherson import MacPhersonStrut

__all__ = ["MODEL_CLASSES", "load_model", "model_for"]

#: Mechanism class of each geometry ``type:``.
MODEL_CLASSES = MappingProxyType({cls.MECHANISM: cls for cls in (DoubleWishbone, MacPhersonStrut)})


def model_for(geometry: Geometry) -> SuspensionCorner:
    """The exact model of ``geometry``: :class:`DoubleWishbone` or :class:`MacPhersonStrut`.

    Parameters
    ----------
    geometry : Geometry
        The corner's hardpoints; its ``mechanism`` (the file's ``type:``) picks the class.

    Returns
    -------
    SuspensionCorner
        The model, with ``pose``, ``state``, rates and alignment angles.

    Raises
    ------
    ValueError
        For a degenerate geometry (see the classes).
    """
    return MODEL_CLASSES[geometry.mechanism](geometry)


def load_model(path: str | Path) -> SuspensionCorner:
    """:func:`model_for` of :func:`~quatspline.suspension.geometry.load_geometry` ``(path)``.

    Parameters
    ----------
    path : str or pathlib.Path
        A geometry YAML file (``configs/suspension/*.yaml``).

    Returns
    -------
    SuspensionCorner
        :class:`DoubleWishbone` or :class:`MacPhersonStrut`, as the file's ``type:`` says.
    """
    return model_for(load_geometry(path))
