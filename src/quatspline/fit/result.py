"""The result of a solve: control points and the convergence record."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

__all__ = ["SolveResult"]


@dataclass
class SolveResult:
    """Control points and diagnostics of a solve."""

    controls: np.ndarray
    iterations: int
    history: list = field(default_factory=list)
    converged: bool = True
