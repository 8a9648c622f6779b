"""Writing the exported files whole or not at all: temporary names, then renames."""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

__all__ = ["replace_atomically", "write_files"]


def _fail(path, err: OSError) -> ValueError:
    return ValueError(f"cannot write {path}: {err.strerror or err}")


def write_files(directory: Path, texts: dict[str, str]) -> list[Path]:
    """Write ``{file name: text}`` into ``directory`` (created if missing); the paths.

    Each file goes to a temporary name in the directory first; only when all
    are written are they renamed into place, so an error leaves no partial file
    (and a failed rename removes the set's files already renamed: never one of
    the pair without the other).
    Raises ValueError (one line) when the directory cannot be written.
    """
    temps: list[tuple[str, Path]] = []
    renamed: list[Path] = []
    try:
        directory.mkdir(parents=True, exist_ok=True)
        for name, text in texts.items():
            fd, tmp = tempfile.mkstemp(prefix=f".{name}.", suffix=".tmp", dir=directory)
            temps.append((tmp, directory / name))
            with os.fdopen(fd, "w", encoding="utf-8", newline="\n") as fh:
                fh.write(text)
            os.chmod(tmp, 0o644)
        for tmp, final in temps:
            os.replace(tmp, final)
            renamed.append(final)
    except OSError as err:
        for path in [Path(tmp) for tmp, _ in temps] + renamed:
            path.unlink(missing_ok=True)
        raise _fail(directory, err) from None
    return [final for _, final in temps]


def replace_atomically(path: Path, write) -> Path:
    """Call ``write(tmp_path)`` on a temporary file beside ``path``, then rename it to ``path``.

    On any error the temporary file is removed; OSError becomes a one-line ValueError.
    """
    tmp = None
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, name = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
        os.close(fd)
        tmp = Path(name)
        write(tmp)
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    except OSError as err:
        raise _fail(path, err) from None
    finally:
        if tmp is not None:
            tmp.unlink(missing_ok=True)
    return path
