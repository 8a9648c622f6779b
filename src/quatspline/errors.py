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
    stages : sequence of str, optional
        Where several stages were tried (Newton with shortest-arc links, free
        links, path following, ...): one line per stage, what it was and why
        it stopped. The message itself stays short.
    """

    def __init__(self, message, iterations=None, residual=None, history=None, stages=None):
        super().__init__(message)
        self.iterations = iterations
        self.residual = residual
        self.history = list(history) if history is not None else []
        self.stages = list(stages) if stages is not None else []


class CurveWarning(UserWarning):
    """A curve was returned that interpolates but is not what one would draw.

    Issued when a fitted curve swings far from its data: more than
    max(10 degrees, half the largest data step) away from the shortest arc
    between neighbouring data rotations
    (:attr:`quatspline.QuaternionBSpline.max_swing`; the message names the
    interval), and when the only curve found with the requested end
    conditions came from the last-resort multistart of the free-link solver
    (the message names its largest link). Such a curve passes through the
    data and meets the end conditions, verified, but oscillates or spins
    between them.
    """
