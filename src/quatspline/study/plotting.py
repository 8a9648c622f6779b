"""Shared figure style and deterministic saving.

Every figure of the study is drawn inside :func:`style` and written with
:func:`save_figure`: PNG and PDF without timestamps or version metadata, plus
the arrays it plots as a CSV beside it (same stem), so figures can be
regression-tested as data.
"""

from __future__ import annotations

import contextlib
from importlib import resources
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import pandas as pd  # noqa: E402

from quatspline.study.csv_output import write_csv  # noqa: E402

__all__ = ["STYLE", "style", "save_figure"]

STYLE = str(resources.files("quatspline.study") / "quatspline.mplstyle")


@contextlib.contextmanager
def style():
    """Matplotlib context with the project's style (and no user rc leaking in)."""
    with plt.style.context(["default", STYLE]):
        yield


def save_figure(fig, stem, data: pd.DataFrame | None = None) -> list[Path]:
    """Save ``fig`` as ``stem.png`` and ``stem.pdf`` (and ``stem.csv`` from ``data``).

    Metadata that would change between runs (software version, dates) is
    removed, so equal inputs give byte-identical files.
    """
    stem = Path(stem)
    stem.parent.mkdir(parents=True, exist_ok=True)
    png, pdf = stem.with_suffix(".png"), stem.with_suffix(".pdf")
    fig.savefig(png, metadata={"Software": None})
    fig.savefig(
        pdf, metadata={"Creator": None, "Producer": None, "CreationDate": None, "ModDate": None}
    )
    plt.close(fig)
    out = [png, pdf]
    if data is not None:
        write_csv(data, stem.with_suffix(".csv"))
        out.append(stem.with_suffix(".csv"))
    return out
