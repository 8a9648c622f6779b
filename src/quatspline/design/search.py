"""The smallest number of points that meets a tolerance, every candidate certified.

:func:`smallest_n` brackets the answer and closes the bracket: from the
certified errors of the candidates so far it predicts the ``n`` needed with
the error model ``e ~ C (n - 1)**-p`` (``p`` measured from the last two
candidates, else a guess), evaluates that ``n``, and repeats until it holds a
passing ``n`` whose predecessor ``n - 1`` fails; inside the bracket it
alternates this prediction with bisection, so it closes in ``O(log)`` steps
even where the model is poor. The error need not be monotone in ``n`` (moved
points, end effects): the result is the smallest passing ``n`` the search
found with ``n - 1`` certified failing (or ``n`` = the minimum).
"""

from __future__ import annotations

import math

__all__ = ["ToleranceNotMet", "smallest_n"]


class ToleranceNotMet(ValueError):
    """The tolerance needs more points than allowed.

    Parameters
    ----------
    message : str
        What was asked and what was reached.
    tol : float
        The tolerance (rad).
    max_n : int
        Most points allowed.
    best_error : float
        Smallest certified error reached (rad), at ``best_n`` points.
    best_n : int
        Points of that table.

    Attributes
    ----------
    tol, max_n, best_error, best_n
        The parameters of the same names.
    """

    def __init__(self, message, tol, max_n, best_error, best_n):
        super().__init__(message)
        self.tol, self.max_n, self.best_error, self.best_n = tol, max_n, best_error, best_n


def _predict(n, err, tol, order):
    """``n`` with ``err * ((n - 1) / (m - 1))**order = tol``."""
    return 1.0 + (n - 1) * (err / tol) ** (1.0 / order)


def _order(history, default):
    """Convergence order measured from the two most recent evaluations, in [1, 8]."""
    if len(history) >= 2:
        (n1, e1), (n2, e2) = list(history.items())[-2:]
        if e1 > 0 and e2 > 0:
            p = -math.log(e2 / e1) / math.log((n2 - 1) / (n1 - 1))
            if math.isfinite(p):
                return min(max(p, 1.0), 8.0)
    return default


def smallest_n(evaluate, tol, n_min, n_max, n_start=17, order=4.0, what=""):
    """Smallest ``n`` in ``[n_min, n_max]`` with ``evaluate(n)[0] <= tol``.

    Parameters
    ----------
    evaluate : callable
        ``evaluate(n) -> (certified_error, payload)``; called at most once per ``n``.
    tol : float
        Target (rad).
    n_min, n_max : int
        Search range.
    n_start : int
        First candidate (clipped to the range).
    order : float
        Assumed convergence order until two candidates measure it.
    what : str
        Name of the design in the error message.

    Returns
    -------
    n, payload, history
        ``history`` maps every evaluated ``n`` to its certified error.

    Raises
    ------
    ToleranceNotMet
        If even ``n_max`` points miss ``tol`` (the message gives the best
        error reached).
    """
    history: dict[int, float] = {}
    payloads = {}

    def ev(n):
        if n not in history:
            err, payload = evaluate(n)
            history[n], payloads[n] = float(err), payload
        return history[n]

    lo, hi = None, None  # largest failing, smallest passing
    n = min(max(int(n_start), n_min), n_max)
    bisect_next = False
    while True:
        if ev(n) <= tol:
            hi = n if hi is None else min(hi, n)
        else:
            lo = n if lo is None else max(lo, n)
        if hi is not None and (hi == n_min or (lo is not None and hi - lo == 1)):
            return hi, payloads[hi], history
        p = _order(history, order)
        if hi is None:
            if lo >= n_max:
                best = min(history, key=history.get)
                raise ToleranceNotMet(
                    f"tol {tol:.3g} rad needs more than max_n = {n_max} points{what}; best "
                    f"achieved: {history[best]:.3g} rad at n = {best}",
                    tol,
                    n_max,
                    history[best],
                    best,
                )
            guess = math.ceil(_predict(lo, history[lo], tol, p) * 1.05)
            n = min(max(guess, lo + 1), n_max)
        elif lo is None:
            guess = math.floor(_predict(hi, history[hi], tol, p))
            n = min(max(guess, n_min), hi - 1)
        else:
            if bisect_next:
                n = (lo + hi) // 2
            else:
                guess = round(_predict(lo, history[lo], tol, p))
                n = min(max(guess, lo + 1), hi - 1)
            bisect_next = not bisect_next
