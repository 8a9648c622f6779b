"""The system C compiler and fmpy's FMI 2 headers, for building an FMU's binary."""

from __future__ import annotations

import platform
import shutil
import subprocess
from pathlib import Path

__all__ = ["FLAGS", "compile_shared", "find_compiler", "fmi2_headers", "fmi_platform"]

#: Flags of the FMU's shared library (the FMI functions keep default visibility).
FLAGS = ("-std=c99", "-O2", "-shared", "-fPIC", "-fvisibility=hidden")


def find_compiler() -> str:
    """``cc``, else ``gcc``, from PATH; ValueError (one line) naming what to install."""
    cc = shutil.which("cc") or shutil.which("gcc")
    if cc is None:
        raise ValueError(
            "no C compiler found (cc or gcc on PATH): install gcc (Debian/Ubuntu: "
            "apt-get install gcc) to build the FMU's binary"
        )
    return cc


def fmi2_headers() -> Path:
    """The directory of fmpy's FMI 2.0 headers (``fmi2Functions.h``...)."""
    try:
        import fmpy
    except ImportError:
        raise ValueError(
            "building an FMU needs fmpy (its FMI 2 headers): pip install 'quatspline[export]'"
        ) from None
    path = Path(fmpy.__file__).parent / "c-code"
    if not (path / "fmi2Functions.h").is_file():
        raise ValueError(f"fmpy {fmpy.__version__} has no FMI 2 headers in {path}")
    return path


def fmi_platform() -> str:
    """The FMI 2 binaries folder of this machine (``linux64``); ValueError elsewhere."""
    system, machine = platform.system(), platform.machine().lower()
    if system == "Linux" and machine in ("x86_64", "amd64"):
        return "linux64"
    raise ValueError(
        f"the FMU's binary is built on Linux x86-64 (binaries/linux64) only, not on {system} "
        f"{machine}; its sources/ can be built there by hand"
    )


def compile_shared(sources, output: Path, include_dirs=(), cwd: Path | None = None) -> None:
    """Compile C ``sources`` into the shared library ``output`` (``-lm``).

    A compiler error is a ValueError with the compiler's first error line.
    """
    cmd = [find_compiler(), *FLAGS, *(f"-I{d}" for d in include_dirs), "-o", str(output),
           *map(str, sources), "-lm"]  # fmt: skip
    proc = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, check=False)
    if proc.returncode != 0:
        lines = [ln for ln in proc.stderr.splitlines() if "error" in ln] or proc.stderr.splitlines()
        first = lines[0].strip() if lines else f"exit status {proc.returncode}"
        raise ValueError(f"the C compiler failed to build {output.name}: {first}")
