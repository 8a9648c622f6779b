"""Multibody engines in the loop: independent rebuilds of the suspension corners.

:mod:`quatspline.engines.exudyn` rebuilds a corner from its geometry in the
Exudyn multibody code and solves poses at given travels; the pipeline's
reference step cross-checks the exact truth against it
(:mod:`quatspline.engines.truth_check`);
:mod:`quatspline.engines.exudyn_dynamics` is the corner's full multibody
dynamics (arms with mass, spring, damper, tyre), the check of the reduced
model of :mod:`quatspline.dynamics`. Exudyn is an optional dependency
(the ``study`` extra), imported only when an engine model is built.
"""
