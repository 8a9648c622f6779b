"""C99 text pieces shared by the exported sources: literals, arrays, identifiers.

Every double is written as Python's shortest round-trip ``repr`` (``0.1``,
``-3.5e-05``), which a correctly rounding compiler (gcc, clang, MSVC since
2019) reads back to the same bits; the tests parse the generated arrays and
compare them bit for bit with the spline's.
"""

from __future__ import annotations

import math
import re
import textwrap

import numpy as np

__all__ = ["C_KEYWORDS", "array", "check_name", "default_name", "literal"]

_IDENTIFIER = re.compile(r"[A-Za-z][A-Za-z0-9_]*\Z")
_MAX_NAME = 48  # the longest symbol is NAME_wheel_center_coefficients: 79 characters
#: C99 keywords (a NAME is only ever a prefix, but a bare keyword would confuse readers).
C_KEYWORDS = frozenset(
    "auto break case char const continue default do double else enum extern float for goto "
    "if inline int long register restrict return short signed sizeof static struct switch "
    "typedef union unsigned void volatile while _Bool _Complex _Imaginary".split()
)


def literal(x) -> str:
    """The C literal of one finite double, exact (shortest round-trip repr)."""
    x = float(x)
    if not math.isfinite(x):
        raise ValueError(f"cannot write the non-finite value {x!r} as a C literal")
    return repr(x)


def _initializer(a: np.ndarray) -> str:
    if a.ndim == 1:
        return "{" + ", ".join(literal(v) for v in a.tolist()) + "}"
    return "{" + ", ".join(_initializer(x) for x in a) + "}"


def array(declaration: str, values, width: int = 100) -> str:
    """``declaration = {...};`` for a float array of any rank, one outer row per line.

    ``declaration`` is the left-hand side, e.g. ``"const double s_times[S_N]"``.
    """
    a = np.asarray(values, dtype=float)
    rows = [a] if a.ndim == 1 else list(a)
    lines = [declaration + " = {"]
    for k, row in enumerate(rows):
        text = (_initializer(row) if a.ndim > 1 else _initializer(row)[1:-1]) + (
            "," if k < len(rows) - 1 else ""
        )
        lines += textwrap.wrap(text, width, initial_indent="    ", subsequent_indent="     ",
                               break_long_words=False, break_on_hyphens=False)  # fmt: skip
    lines.append("};")
    return "\n".join(lines)


def check_name(name: str) -> str:
    """``name`` if it can prefix the exported C symbols, else ValueError (one line)."""
    if not isinstance(name, str) or not _IDENTIFIER.match(name):
        raise ValueError(
            f"--name {name!r} is not a C identifier: use letters, digits and '_', starting "
            "with a letter (e.g. sedan_front)"
        )
    if len(name) > _MAX_NAME:
        raise ValueError(f"--name {name!r} is longer than {_MAX_NAME} characters")
    if name in C_KEYWORDS:
        raise ValueError(f"--name {name!r} is a C keyword; choose another prefix")
    return name


def default_name(stem: str) -> str:
    """A file stem made a C identifier: other characters become '_', a leading digit gets 't'."""
    name = re.sub(r"[^A-Za-z0-9_]", "_", stem).strip("_") or "table"
    if not name[0].isalpha():
        name = "t" + name
    name = name[:_MAX_NAME].rstrip("_")
    return name + "_table" if name in C_KEYWORDS else name


def macro(x: float) -> str:
    """A C literal safe inside a macro (parenthesised when negative)."""
    text = literal(x)
    return f"({text})" if text.startswith("-") else text


def fill(text: str, values: dict) -> str:
    """``text`` with every ``@KEY@`` replaced by ``values[KEY]``."""
    for key, value in values.items():
        text = text.replace(f"@{key}@", value)
    return text


# NAME_alignment of a curve (ARGS "t") or a map ("t, r"): camber and toe (deg) of the
# spin axis rotated by NAME_rotation, the formulas of quatspline.suspension's alignment.
ALIGN_BODY = r"""
int @N@_alignment(@PARAMS@, double *camber_deg, double *toe_deg)
{
    double q[4], a[3];
    const double deg = 180.0 / 3.141592653589793;
    const double *a0 = @N@_spin_axis;
    const int status = @N@_rotation(@ARGS@, q);
    if (status != @N@_OK) {
        *camber_deg = *toe_deg = NAN;
        return status;
    }
    {
        const double x = q[0], y = q[1], z = q[2], w = q[3];
        a[0] = (1 - 2 * (y * y + z * z)) * a0[0] + 2 * (x * y - z * w) * a0[1]
               + 2 * (x * z + y * w) * a0[2];
        a[1] = 2 * (x * y + z * w) * a0[0] + (1 - 2 * (x * x + z * z)) * a0[1]
               + 2 * (y * z - x * w) * a0[2];
        a[2] = 2 * (x * z - y * w) * a0[0] + 2 * (y * z + x * w) * a0[1]
               + (1 - 2 * (x * x + y * y)) * a0[2];
    }
    *camber_deg = atan2(-a[2], hypot(a[0], a[1])) * deg;
    *toe_deg = atan2(a[0], a[1]) * deg;
    return status;
}
"""
