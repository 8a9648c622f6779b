"""Exceptions and warnings of quatspline."""

from __future__ import annotations

__all__ = ["ConvergenceError", "CurveWarning"]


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


class CurveWarning(UserWarning):
    """A curve was returned that interpolates but is not what one would draw.

    Issued when the only interpolating curve found with the requested end
    conditions turns by more than a full turn between neighbouring control
    points (found by the last-resort multistart of the free-link solver): it
    passes through the data and meets the end conditions, verified, but spins
    between them. The message names the largest link and what to try.
    """
