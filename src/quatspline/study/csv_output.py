"""Deterministic CSV files: every table of the study is written by :func:`write_csv`."""

from __future__ import annotations

from pathlib import Path

import pandas as pd

__all__ = ["write_csv"]


def write_csv(df: pd.DataFrame, path) -> None:
    """Write a CSV deterministically: ``%.17g`` floats (doubles round-trip), no index, LF ends."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    df.to_csv(path, index=False, float_format="%.17g", lineterminator="\n")
