"""The fit: control points such that the curve interpolates the data and meets its ends.

:func:`quatspline.fit.solve.solve` is the one entry point; it chooses the path
(eq. 14, shortest-arc Newton compiled or numpy, free links and their fallbacks).
The equations: :mod:`~quatspline.fit.interpolation` (eq. 11, residual and Jacobian;
``interpolation_fast`` beside it) and :mod:`~quatspline.fit.end_conditions`.
The solvers: :mod:`~quatspline.fit.fixed_point`, :mod:`~quatspline.fit.newton`,
:mod:`~quatspline.fit.free_links`, and the compiled loops
(:mod:`~quatspline.fit.compiled`, :mod:`~quatspline.fit.compiled_kernels`).
Imports only :mod:`quatspline.basis`, :mod:`quatspline.rotations` and :mod:`quatspline.errors`.
"""
