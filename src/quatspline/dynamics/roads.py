r"""Road profiles under the tyre: height ``r(t)`` in m against time in s.

* :class:`HalfSineBump`: ``r = h sin(pi (t - t_0) / T)`` for ``t_0 <= t <=
  t_0 + T`` with ``T = L / V`` (length over speed), else 0; the default is a
  50 mm bump 0.5 m long at 10 m/s (``T = 0.05 s``), from ``t_0 = 0.02 s``.
* :class:`SweptSine`: a linear chirp ``r = A sin(2 pi (f_0 tau + (f_1 - f_0)
  tau^2 / (2 D)))``, ``tau = t - t_0`` in ``[0, D]``, else 0; the default goes
  from 1 to 20 Hz with A = 10 mm over D = 1 s, from ``t_0 = 0``.

:data:`ROADS` holds the two defaults of the study with a suggested run length
(``duration``, s).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from types import MappingProxyType

__all__ = ["ROADS", "HalfSineBump", "SweptSine"]


@dataclass(frozen=True)
class HalfSineBump:
    """A half-sine bump crossed at constant speed.

    Attributes
    ----------
    height, length : float
        m.
    speed : float
        m/s.
    start : float
        s, when the tyre reaches the bump.
    duration : float
        s, the suggested run length.
    """

    height: float = 0.05
    length: float = 0.5
    speed: float = 10.0
    start: float = 0.02
    duration: float = 0.4
    name: str = "bump"

    def __call__(self, t: float) -> float:
        """Road height (m) at time ``t`` (s)."""
        span = self.length / self.speed
        tau = t - self.start
        if tau <= 0.0 or tau >= span:
            return 0.0
        return self.height * math.sin(math.pi * tau / span)


@dataclass(frozen=True)
class SweptSine:
    """A linear swept sine (chirp) of constant amplitude.

    Attributes
    ----------
    f0, f1 : float
        Start and end frequency, Hz.
    amplitude : float
        m.
    sweep : float
        s, the sweep's length ``D``.
    start : float
        s.
    duration : float
        s, the suggested run length.
    """

    f0: float = 1.0
    f1: float = 20.0
    amplitude: float = 0.01
    sweep: float = 1.0
    start: float = 0.0
    duration: float = 1.0
    name: str = "sweep"

    def __call__(self, t: float) -> float:
        """Road height (m) at time ``t`` (s)."""
        tau = t - self.start
        if tau <= 0.0 or tau > self.sweep:
            return 0.0
        phase = self.f0 * tau + 0.5 * (self.f1 - self.f0) * tau * tau / self.sweep
        return self.amplitude * math.sin(2.0 * math.pi * phase)


#: The study's road inputs by name.
ROADS = MappingProxyType({"bump": HalfSineBump(), "sweep": SweptSine()})
