"""Optional compiled solves (numba): the same fits, faster at table sizes.

With numba installed (``pip install "quatspline[fast]"``) the Newton and
fixed-point solves of :mod:`quatspline.fit` run through
:mod:`quatspline.fit.compiled_kernels`: the same equations, steps and stopping
rules, as compiled loops. Without numba, or with the environment variable
``QUATSPLINE_COMPILED=0``, the numpy reference paths run. Both give the same
curves to rounding (tested). A compiled Newton solve whose step reaches a
link near pi raises the numpy path's :class:`~quatspline.errors.ConvergenceError`
from its own steps (the free-link solver takes over); one that fails otherwise
(a singular or stagnating step) is rerun on the numpy path, which raises the
documented error. The free-link Newton
(:mod:`quatspline.fit.free_links_kernels`) runs compiled in every stage of
the free-link solver. A failed fixed point raises the same error as the numpy
path from the compiled history.

numba is imported at the first solve, never by ``import quatspline``. The
compiled code is cached on disk (numba's ``cache=True``), so only the first
fit on a machine pays the compilation (a few seconds).
"""

from __future__ import annotations

import functools
import os

import numpy as np

__all__ = ["enabled", "free_link_kernels", "kernels", "newton_arguments"]

ENV = "QUATSPLINE_COMPILED"
_KINDS = {"paper": 0, "natural": 1, "clamped": 2, "not-a-knot": 3}


@functools.cache
def _load(free_links: bool = False):
    # Written-out imports (not importlib): the study's source graph reads them.
    try:
        if free_links:
            from quatspline.fit import free_links_kernels as module
        else:
            from quatspline.fit import compiled_kernels as module
    except ImportError:  # numba not installed
        return None
    return module


def _switched_on() -> bool:
    return os.environ.get(ENV, "1").strip() != "0"


def free_link_kernels():
    """The compiled free-link Newton module, or None (as :func:`kernels`)."""
    return _load(free_links=True) if _switched_on() else None


def kernels():
    """The compiled kernels module, or None (numba missing, or ``QUATSPLINE_COMPILED=0``)."""
    return _load() if _switched_on() else None


def enabled() -> bool:
    """Whether fits use the compiled kernels."""
    return kernels() is not None


def newton_arguments(start, end):
    """The ``ends`` tuple of :func:`quatspline.fit.compiled_kernels.newton` (fixed dtypes)."""
    kind = _KINDS[start.kind]
    targets = np.zeros((2, 4))
    beta = np.zeros((2, 2, 4, 3))
    offs = np.zeros((2, 2), dtype=np.int64)
    target_h = np.zeros((2, 3))
    target_scale = np.zeros(2)
    deps = np.zeros((2, 5), dtype=np.int64)
    npts = order = ndeps = 0
    width = start.width
    if start.kind == "paper":
        targets[0], targets[1] = start.target, end.target
    else:
        for side, cond in enumerate((start, end)):
            points = cond._points
            npts = len(points)
            for p, (bt, off, order) in enumerate(points):
                beta[side, p, : order + 1] = bt[:, 0, :]
                offs[side, p] = off
            d = cond.depends
            ndeps = d.size
            deps[side, :ndeps] = d
            if cond.kind == "clamped":
                target_h[side] = cond.target * cond._h_ref
                target_scale[side] = cond._target_scale
    return (kind, targets, beta, offs, npts, order, target_h, target_scale, deps, ndeps, width)
