"""Export a fitted spline for a simulator: C99 source and header, or an FMI 2.0 FMU.

--c DIR writes DIR/NAME.h and DIR/NAME.c: self-contained C99 (libm only)
with NAME_rotation(t, q), NAME_rate(t, order, frame, v), NAME_wheel_center(t,
order, c) when the file has the wheel centre and NAME_alignment(t, &camber,
&toe) when it has the spin axis (`quatspline fit --spin-axis X Y Z`); they
return the library's numbers to the last bit and 0, or NaN and a non-zero
status for NaN or a travel outside the range (see NAME.h). NAME defaults to
the file's stem made a C identifier.

--fmu FILE.fmu builds an FMI 2.0 FMU for co-simulation and model exchange:
input travel (mm), outputs qx,qy,qz,qw, wx,wy,wz (rad/mm, body frame), ax,ay,az
(rad/mm2), wc_x.. (mm), wc_dx.. (mm/mm), wc_ddx.. (1/mm), camber, toe (deg);
its C sources inside and the Linux x86-64 binary built with the system C
compiler (needs gcc or cc, and fmpy: pip install 'quatspline[export]').

A steered map (a file `quatspline fit` wrote from a travel x rack table)
exports the same functions with the rack r after t and the order as a pair
(order_t, order_r), and an FMU with the inputs travel and rack.

Examples:
  quatspline export sedan.json --c build/ --name sedan
  quatspline export sedan.json --fmu sedan.fmu
"""

from __future__ import annotations

from pathlib import Path

from quatspline.cli import CommandError

ORDER = 50


def add_arguments(parser) -> None:
    """Options of ``quatspline export``."""
    parser.add_argument("spline", metavar="SPLINE.json", help="a file written by `quatspline fit`")
    parser.add_argument("--c", metavar="DIR", dest="c_dir",
                        help="write DIR/NAME.c and DIR/NAME.h (DIR is created if needed)")
    parser.add_argument("--fmu", metavar="FILE.fmu", help="build an FMI 2.0 FMU")
    parser.add_argument("--name", metavar="NAME",
                        help="C prefix of the functions and the FMU's model identifier "
                        "(default: the spline file's stem made a C identifier)")  # fmt: skip


def run(args) -> int:
    """Load the spline, write the C files and/or the FMU; one line per output."""
    from quatspline.export import load, to_c, to_fmu
    from quatspline.export.c_text import check_name, default_name

    if args.c_dir is None and args.fmu is None:
        raise CommandError("nothing to do: give --c DIR and/or --fmu FILE.fmu")
    path = Path(args.spline)
    if not path.is_file():
        raise CommandError(f"{path}: no such file")
    name = check_name(args.name) if args.name is not None else default_name(path.stem)
    if args.fmu is not None and Path(args.fmu).suffix != ".fmu":
        raise CommandError(f"--fmu {args.fmu}: an FMU's file name ends in .fmu")
    try:
        pose = load(path)
    except ValueError as exc:
        msg = str(exc)
        raise CommandError(msg if msg.startswith(str(path)) else f"{path}: {msg}") from None
    if args.c_dir is not None:
        files = to_c(pose, args.c_dir, name, source=path.name)
        print(f"{', '.join(map(str, files))}: {_summary(pose)}")
    if args.fmu is not None:
        fmu = to_fmu(pose, args.fmu, name, source=path.name)
        print(f"{fmu}: FMI 2.0 FMU {name} (co-simulation and model exchange), {_summary(pose)}")
    return 0


def _summary(pose) -> str:
    s = pose.orientation
    if hasattr(s, "rack"):
        t, r = s.travel, s.rack
        parts = [f"{t.size} x {r.size} map, travel [{t[0]:g}, {t[-1]:g}] mm, rack "
                 f"[{r[0]:g}, {r[-1]:g}] mm"]  # fmt: skip
    else:
        parts = [f"{len(s.times)} points, travel [{s.times[0]:g}, {s.times[-1]:g}] mm"]
    if getattr(s, "extrapolate", False):
        parts.append("extrapolating")
    if pose.has_position:
        parts.append("wheel centre")
    if isinstance(pose.metadata, dict) and pose.metadata.get("spin_axis") is not None:
        parts.append("camber and toe")
    return ", ".join(parts)
