"""An FMI 2.0 FMU of an exported table: co-simulation and model exchange in one archive.

The archive holds ``modelDescription.xml``, the C sources (``sources/``: the
table's ``NAME.c`` and ``NAME.h`` and the FMI 2 interface ``NAME_fmi2.c``,
listed in ``<SourceFiles>`` so an importer, or a user on another platform, can
build them) and the Linux x86-64 binary ``binaries/linux64/NAME.so`` built with
the system C compiler against fmpy's FMI 2 headers.

Variables (value reference, causality): ``travel`` (0, input, mm), for a
steered map also ``rack`` (1, input, mm); the outputs ``qx, qy, qz, qw`` (the
unit quaternion, scalar-last), ``wx, wy, wz`` (body angular velocity per mm of
travel, rad/mm), ``ax, ay, az`` (its derivative, rad/mm2), with a wheel centre
``wc_x, wc_y, wc_z`` (mm), ``wc_dx, wc_dy, wc_dz`` (mm/mm) and ``wc_ddx, wc_ddy,
wc_ddz`` (1/mm), and with a spin axis ``camber``, ``toe`` (deg); for a map the
derivatives are the partial ones in travel at fixed rack. The archive is
reproducible: equal inputs give equal bytes (fixed member dates, a GUID hashed
from the content).
"""

from __future__ import annotations

import hashlib
import tempfile
import uuid
import zipfile
from dataclasses import dataclass
from pathlib import Path
from xml.sax.saxutils import quoteattr

from quatspline import __version__
from quatspline.export.c_fmi2 import LOG_CATEGORY, fmi2_source
from quatspline.export.c_text import literal
from quatspline.export.compiler import compile_shared, fmi2_headers, fmi_platform
from quatspline.export.files import replace_atomically

__all__ = ["UNITS", "Variable", "build_fmu", "curve_variables", "model_description"]

#: Unit name -> (SI base-unit exponents, factor to SI).
UNITS = {
    "mm": ({"m": 1}, 0.001),
    "rad/mm": ({"rad": 1, "m": -1}, 1000.0),
    "rad/mm2": ({"rad": 1, "m": -2}, 1e6),
    "mm/mm": ({}, 1.0),
    "1/mm": ({"m": -1}, 1000.0),
    "deg": ({"rad": 1}, 0.017453292519943295),
}
_DATE = (1980, 1, 1, 0, 0, 0)  # the zip members' date: reproducible archives


@dataclass(frozen=True)
class Variable:
    """One scalar Real variable of the FMU."""

    name: str
    causality: str  # "input" or "output"
    unit: str | None
    description: str
    start: float | None = None
    min: float | None = None
    max: float | None = None


def _input(name, what, grid, extrapolate=False) -> Variable:
    lo, hi = float(grid[0]), float(grid[-1])
    bounds = {} if extrapolate else {"min": lo, "max": hi}
    return Variable(name, "input", "mm", what, 0.0 if lo <= 0.0 <= hi else lo, **bounds)


def curve_variables(target, name: str) -> tuple[list[Variable], str]:
    """The variables of a table's FMU (curve or map) and the C body of its ``evaluate``."""
    if hasattr(target, "surface"):  # a map: the same outputs, at (travel, rack)
        s = target.surface
        out = [_input("travel", "wheel travel", s.travel), _input("rack", "rack travel", s.rack)]
        args, rate = "t, r", "0, "
        calls = ["    const double t = in[0], r = in[1];\n"]
    else:
        s = target.spline
        out = [_input("travel", "wheel travel", s.times, s.extrapolate)]
        args, rate = "t", ""
        calls = ["    const double t = in[0];\n"]
    calls[0] += f"    int status = {name}_rotation({args}, out), s;\n"
    q = "unit quaternion of the upright's orientation, scalar-last"
    out += [Variable(f"q{a}", "output", None, f"{q}: {a}") for a in "xyzw"]
    out += [Variable(f"w{a}", "output", "rad/mm", f"body angular velocity per mm of travel, {a}")
            for a in "xyz"]  # fmt: skip
    out += [Variable(f"a{a}", "output", "rad/mm2", f"d/dtravel of the body angular velocity, {a}")
            for a in "xyz"]  # fmt: skip
    calls += [f"    s = {name}_rate({args}, {k}, {rate}0, out + {1 + 3 * k});\n" for k in (1, 2)]
    if target.position is not None:
        for k, (suffix, unit, what) in enumerate(
            (("", "mm", "wheel centre"), ("d", "mm/mm", "d/dtravel of the wheel centre"),
             ("dd", "1/mm", "d2/dtravel2 of the wheel centre"))  # fmt: skip
        ):
            out += [Variable(f"wc_{suffix}{a}", "output", unit, f"{what}, {a}") for a in "xyz"]
            calls.append(f"    s = {name}_wheel_center({args}, {k}, {rate}out + {10 + 3 * k});\n")
    if target.spin_axis is not None:
        n = sum(v.causality == "output" for v in out)
        out += [Variable("camber", "output", "deg", "camber angle (SAE sign)"),
                Variable("toe", "output", "deg", "toe angle, toe-in positive")]  # fmt: skip
        calls.append(f"    s = {name}_alignment({args}, out + {n}, out + {n + 1});\n")
    body = calls[0] + "".join(c + "    if (!status)\n        status = s;\n" for c in calls[1:])
    return out, body + "    return status;\n"


def _attrs(**kw) -> str:
    return "".join(f" {k}={quoteattr(str(v))}" for k, v in kw.items() if v is not None)


def model_description(name: str, guid: str, variables: list[Variable], sources: list[str],
                      description: str) -> str:  # fmt: skip
    """The FMI 2.0 ``modelDescription.xml`` text."""
    files = "".join(f"\n      <File{_attrs(name=f)}/>" for f in sources)
    kinds = (
        f"  <ModelExchange{_attrs(modelIdentifier=name)} completedIntegratorStepNotNeeded="
        f'"true">\n    <SourceFiles>{files}\n    </SourceFiles>\n  </ModelExchange>\n'
        f"  <CoSimulation{_attrs(modelIdentifier=name)} canHandleVariableCommunicationStepSize="
        f'"true">\n    <SourceFiles>{files}\n    </SourceFiles>\n  </CoSimulation>\n'
    )
    used = list(dict.fromkeys(v.unit for v in variables if v.unit is not None))
    units = ""
    for u in used:
        exponents, factor = UNITS[u]
        base = _attrs(**{k: str(e) for k, e in exponents.items()},
                      factor=None if factor == 1.0 else literal(factor))  # fmt: skip
        units += f"    <Unit{_attrs(name=u)}>\n      <BaseUnit{base}/>\n    </Unit>\n"
    scalars, unknowns = "", ""
    inputs = [k + 1 for k, v in enumerate(variables) if v.causality == "input"]
    deps = " ".join(map(str, inputs))
    for k, v in enumerate(variables):
        real = _attrs(
            unit=v.unit,
            min=None if v.min is None else literal(v.min),
            max=None if v.max is None else literal(v.max),
            start=None if v.start is None else literal(v.start),
        )
        scalars += (
            f"    <!-- {k + 1} -->\n    <ScalarVariable{_attrs(name=v.name, valueReference=k)}"
            f"{_attrs(causality=v.causality)} variability=\"continuous\""
            f"{_attrs(description=v.description)}>\n      <Real{real}/>\n    </ScalarVariable>\n"
        )
        if v.causality == "output":
            unknowns += f"      <Unknown index=\"{k + 1}\" dependencies=\"{deps}\"/>\n"
    return (
        '<?xml version="1.0" encoding="UTF-8"?>\n<fmiModelDescription\n  fmiVersion="2.0"\n'
        f"  modelName={quoteattr(name)}\n  guid={quoteattr(guid)}\n"
        f"  description={quoteattr(description)}\n"
        f"  generationTool={quoteattr('quatspline ' + __version__)}\n"
        '  variableNamingConvention="flat"\n  numberOfEventIndicators="0">\n'
        + kinds
        + f"  <UnitDefinitions>\n{units}  </UnitDefinitions>\n"
        + f"  <LogCategories>\n    <Category name=\"{LOG_CATEGORY}\" description=\"errors: an "
        "input the table refuses, a call in the wrong state\"/>\n  </LogCategories>\n"
        + f"  <ModelVariables>\n{scalars}  </ModelVariables>\n"
        + f"  <ModelStructure>\n    <Outputs>\n{unknowns}    </Outputs>\n"
        + f"    <InitialUnknowns>\n{unknowns}    </InitialUnknowns>\n  </ModelStructure>\n"
        + "</fmiModelDescription>\n"
    )


def _guid(*parts: str) -> str:
    digest = hashlib.sha256("\0".join(parts).encode("utf-8")).digest()
    return "{" + str(uuid.UUID(bytes=digest[:16], version=5)) + "}"


def fmu_files(target, name: str, table_sources: dict[str, str]) -> dict[str, str]:
    """The FMU's text members: ``modelDescription.xml`` and ``sources/*``."""
    variables, evaluate = curve_variables(target, name)
    inputs = [(v.name, v.start) for v in variables if v.causality == "input"]
    n_out = len(variables) - len(inputs)
    glue = f"{name}_fmi2.c"
    guid = _guid(__version__, name, *table_sources.values(), repr(variables), evaluate)
    sources = dict(table_sources)
    sources[glue] = fmi2_source(name, glue, guid, inputs, n_out, evaluate)
    if hasattr(target, "surface"):
        t, r = target.surface.travel, target.surface.rack
        what = (f"surface look-up map of wheel travel x rack travel ({t.size} x {r.size}, travel "
                f"[{t[0]:g}, {t[-1]:g}] mm, rack [{r[0]:g}, {r[-1]:g}] mm)")  # fmt: skip
    else:
        t = target.spline.times
        what = f"B-spline look-up table of wheel travel ({t.size} points, [{t[0]:g}, {t[-1]:g}] mm)"
    description = f"Quaternion {what} from {target.source}"
    xml = model_description(name, guid, variables, [f"{name}.c", glue], description)
    return {"modelDescription.xml": xml} | {f"sources/{k}": v for k, v in sources.items()}


def build_fmu(target, name: str, table_sources: dict[str, str], path: Path) -> Path:
    """Write the FMU ``path``: its text members and the binary compiled here."""
    folder = fmi_platform()
    headers = fmi2_headers()
    members = fmu_files(target, name, table_sources)
    with tempfile.TemporaryDirectory(prefix="quatspline-fmu-") as tmp:
        work = Path(tmp)
        for member, text in members.items():
            if member.startswith("sources/"):
                (work / member[len("sources/") :]).write_text(text, encoding="utf-8")
        binary = work / f"{name}.so"
        c_files = [m[len("sources/") :] for m in members if m.endswith(".c")]
        compile_shared(c_files, binary, [headers], cwd=work)
        blob = binary.read_bytes()

    def write(tmp_path: Path) -> None:
        with zipfile.ZipFile(tmp_path, "w") as zf:
            for member, data in [*members.items(), (f"binaries/{folder}/{name}.so", blob)]:
                info = zipfile.ZipInfo(member, date_time=_DATE)
                info.compress_type = zipfile.ZIP_DEFLATED
                info.external_attr = 0o644 << 16
                zf.writestr(info, data)

    return replace_atomically(Path(path), write)
