"""Multibody engines in the loop: independent rebuilds of the suspension corners.

:mod:`quatspline.engines.exudyn` rebuilds a corner from its geometry in the
Exudyn multibody code and solves poses at given travels; the pipeline's
reference step cross-checks the exact truth against it
(:mod:`quatspline.engines.truth_check`). Exudyn is an optional dependency
(the ``study`` extra), imported only when an engine model is built.
"""
