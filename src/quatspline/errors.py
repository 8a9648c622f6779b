"""Exceptions raised by quatspline."""

from __future__ import annotations

__all__ = ["ConvergenceError"]


class ConvergenceError(RuntimeError):
    """A solver did not reach its tolerance, or diverged.

    Parameters
    ----------
    message : str
        What failed and why.
    iterations : int, optional
        Iterations (fixed-point sweeps or Newton steps) taken before giving up.
    residual : float, optional
        Residual in rad at that point (max angle between curve and data).
    history : sequence of float, optional
        Residual after each iteration, starting with the initial guess.
    """

    def __init__(self, message, iterations=None, residual=None, history=None):
        super().__init__(message)
        self.iterations = iterations
        self.residual = residual
        self.history = list(history) if history is not None else []
