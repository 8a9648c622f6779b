"""Fit rates of QuaternionBSpline on hard data (issue #9's robustness targets).

Two families, every end condition, each fit verified by evaluating the curve at
the data (max angle <= 1e-12 rad):

* random rotations (``Rotation.random(n, random_state=seed)``, steps up to
  180 degrees), n = 4, 10, 50, at times ``arange(n)`` and at random spacings
  with neighbour ratio <= 3;
* smooth paths of equal steps (30 to 170 degrees about a slowly wandering axis),
  n = 20, on uniform and smoothly graded knots (spacing growing 8 % per step).

Clamped ends take rates (0.1, 0, 0) and (0, 0.1, 0) rad per unit time for the
random rotations, the natural curve's own end rates for the paths. Prints one
Markdown table per family: fits / seeds, fits that came with a
``CurveWarning``, and the median and largest CPU time per fit.

Usage (from the repository root, with the project's venv)::

    python tools/fit_rates.py --seeds 50      # about 5 minutes on 2 cores
"""

from __future__ import annotations

import argparse
import time
import warnings

import numpy as np
from scipy.spatial.transform import Rotation

from quatspline import ConvergenceError, CurveWarning, QuaternionBSpline, angle_between

BOUNDARIES = ("paper", "natural", "clamped", "not-a-knot")
CURVE_TOL = 1e-12  # rad


def random_case(n, seed, spacing):
    """Times and random rotations: ``arange(n)`` or random spacings (neighbour ratio <= 3)."""
    r = Rotation.random(n, random_state=seed)
    if spacing == "arange":
        return np.arange(float(n)), r
    rng = np.random.default_rng(1000 + seed)
    steps = np.exp(rng.uniform(0.0, np.log(3.0), n - 1))
    return np.concatenate([[0.0], np.cumsum(steps)]), r


def equal_step_case(deg, seed, knots, n=20):
    """Times and a path of equal ``deg``-degree steps about a slowly wandering axis."""
    rng = np.random.default_rng(seed)
    ph = rng.uniform(0.0, 2.0 * np.pi, 3)
    rots = [Rotation.identity()]
    for k in range(n - 1):
        v = np.array(
            [np.sin(0.4 * k + ph[0]), 0.5 * np.cos(0.3 * k + ph[1]), np.cos(0.5 * k + ph[2])]
        )
        rots.append(rots[-1] * Rotation.from_rotvec(np.radians(deg) * v / np.linalg.norm(v)))
    if knots == "uniform":
        t = np.arange(float(n))
    else:
        t = np.concatenate([[0.0], np.cumsum(np.exp(0.08 * np.arange(n - 1)))])
    return t, Rotation.concatenate(rots)


def fit(t, r, boundary, rates):
    """(fitted and verified, warned, CPU seconds)."""
    t0 = time.process_time()
    ok = warned = False
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", CurveWarning)
        try:
            kw = {}
            if boundary == "clamped":
                kw = rates(t, r)
            s = QuaternionBSpline(t, r, boundary=boundary, **kw)
            ok = bool(np.max(angle_between(s(t), r)) <= CURVE_TOL)
        except ConvergenceError:
            pass
        warned = any(issubclass(w.category, CurveWarning) for w in caught)
    return ok, warned, time.process_time() - t0


def _fixed_rates(t, r):
    return {"start_rate": [0.1, 0.0, 0.0], "end_rate": [0.0, 0.1, 0.0]}


def _natural_rates(t, r):
    s = QuaternionBSpline(t, r, boundary="natural")
    return {"start_rate": s(t[0], 1), "end_rate": s(t[-1], 1)}


def _row(label, results):
    ok = sum(r[0] for r in results)
    warned = sum(r[1] for r in results)
    times = [r[2] for r in results]
    return (
        f"| {label} | {ok}/{len(results)} | {warned} | "
        f"{1e3 * np.median(times):.0f} ms | {max(times):.1f} s |"
    )


def main(argv=None):
    """Print the two tables."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=50, help="seeds per case (default 50)")
    args = parser.parse_args(argv)
    header = "| case | fits | CurveWarning | median | max |\n|---|---|---|---|---|"
    print("Random rotations\n\n" + header)
    for n in (4, 10, 50):
        for spacing in ("arange", "random"):
            for b in BOUNDARIES:
                res = [
                    fit(*random_case(n, seed, spacing), b, _fixed_rates)
                    for seed in range(args.seeds)
                ]
                print(_row(f"n = {n}, {spacing} times, {b}", res), flush=True)
    seeds = max(1, args.seeds // 5)
    print("\nEqual steps, n = 20\n\n" + header)
    for deg in (30, 60, 90, 120, 150, 170):
        for knots in ("uniform", "graded"):
            for b in BOUNDARIES:
                res = [
                    fit(*equal_step_case(deg, seed, knots), b, _natural_rates)
                    for seed in range(seeds)
                ]
                print(_row(f"{deg} deg, {knots} knots, {b}", res), flush=True)


if __name__ == "__main__":
    main()
