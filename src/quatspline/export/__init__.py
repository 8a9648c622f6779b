"""Tables a simulator can load: C99 source and FMI 2.0 FMUs of a fitted table.

* :func:`to_c` writes ``NAME.h`` and ``NAME.c``: self-contained C99 (libm
  only) that evaluates the curve as the library does, bit for bit
  (:mod:`~quatspline.export.c_curve`): ``NAME_rotation``, ``NAME_rate``,
  ``NAME_wheel_center`` (with a wheel centre) and ``NAME_alignment`` (with
  the spin axis that ``quatspline fit --spin-axis`` stores);
* :func:`to_fmu` builds an FMU for co-simulation and model exchange with
  those functions behind the FMI 2.0 C API (:mod:`~quatspline.export.fmu`),
  its sources inside and the Linux x86-64 binary built by the system's C
  compiler.

``quatspline export SPLINE.json --c DIR`` and ``--fmu FILE.fmu`` are the
commands. A steered map (:class:`~quatspline.QuaternionSurface`, travel x rack)
exports the same functions with ``double r`` after ``double t`` and the order
pair ``int order_t, int order_r`` (:mod:`~quatspline.export.c_surface`); its FMU
has the inputs ``travel`` and ``rack``.

Nothing half-written is left behind: the files are written under temporary
names and renamed into place when complete.
"""

from __future__ import annotations

from pathlib import Path

from quatspline.export.c_curve import curve_sources
from quatspline.export.c_surface import surface_sources
from quatspline.export.c_text import check_name, default_name
from quatspline.export.files import write_files
from quatspline.export.inputs import Curve, Surface, load, prepare

__all__ = ["c_sources", "load", "to_c", "to_fmu"]


def c_sources(spline, name: str, spin_axis=None, source: str | None = None) -> dict[str, str]:
    """``{"NAME.h": text, "NAME.c": text}`` of a curve or a map.

    Parameters
    ----------
    spline : PoseSpline, QuaternionBSpline, PoseSurface or QuaternionSurface
        The curve or map, e.g. the result of :func:`load`.
    name : str
        A C identifier, the prefix of every symbol.
    spin_axis : array_like, shape (3,), optional
        The wheel's spin axis in the upright's frame: adds ``NAME_alignment`` (camber,
        toe), overriding the one stored in the file by ``quatspline fit --spin-axis``.
    source : str, optional
        The origin named in the sources' comments (default "a spline in memory").

    Returns
    -------
    dict of str to str
        The header's and the source's text by file name.
    """
    name = check_name(name)
    target = spline if isinstance(spline, Curve | Surface) else prepare(spline, spin_axis, source)
    if isinstance(target, Surface):
        return surface_sources(target, name)
    return curve_sources(target, name)


def to_c(spline, directory, name: str | None = None, spin_axis=None,
         source: str | None = None) -> list[Path]:  # fmt: skip
    """Write ``DIRECTORY/NAME.h`` and ``DIRECTORY/NAME.c``; returns their paths.

    Parameters
    ----------
    spline : PoseSpline, QuaternionBSpline, PoseSurface or QuaternionSurface
        The curve or map, e.g. the result of :func:`load`.
    directory : str or pathlib.Path
        Where to write; created if needed.
    name : str, optional
        A C identifier, the prefix of every symbol (default ``table``).
    spin_axis : array_like, shape (3,), optional
        The wheel's spin axis in the upright's frame: adds ``NAME_alignment`` (camber,
        toe), overriding the one stored in the file by ``quatspline fit --spin-axis``.
    source : str, optional
        The origin named in the sources' comments (default "a spline in memory").

    Returns
    -------
    list of pathlib.Path
        The two files written.
    """
    texts = c_sources(spline, name or "table", spin_axis, source)
    return write_files(Path(directory), texts)


def to_fmu(spline, path, name: str | None = None, spin_axis=None,
           source: str | None = None) -> Path:  # fmt: skip
    """Build the FMU ``path`` (model identifier ``name``, default the file's stem).

    Needs a C compiler (``cc``, else ``gcc``) and fmpy (its FMI 2 headers);
    either missing is a ValueError naming what to install.

    Parameters
    ----------
    spline : PoseSpline, QuaternionBSpline, PoseSurface or QuaternionSurface
        The curve or map, e.g. the result of :func:`load`.
    path : str or pathlib.Path
        The ``.fmu`` file to write.
    name : str, optional
        The model identifier, a C identifier (default: the file's stem made one).
    spin_axis : array_like, shape (3,), optional
        The wheel's spin axis in the upright's frame: adds ``NAME_alignment`` (camber,
        toe), overriding the one stored in the file by ``quatspline fit --spin-axis``.
    source : str, optional
        The origin named in the sources' comments (default "a spline in memory").

    Returns
    -------
    pathlib.Path
        The FMU written.
    """
    from quatspline.export.fmu import build_fmu

    path = Path(path)
    name = check_name(name or default_name(path.stem))
    texts = c_sources(spline, name, spin_axis, source)
    target = spline if isinstance(spline, Curve | Surface) else prepare(spline, spin_axis, source)
    return build_fmu(target, name, texts, path)
