"""Rotation maths: quaternion and SO(3) kernels, fast ``Rotation`` objects, input checks.

* :mod:`~quatspline.rotations.quaternion`: quaternion and SO(3) kernels on arrays
  (scalar-last ``(x, y, z, w)``); :mod:`~quatspline.rotations.quaternion_floats`, the
  same functions on Python floats, one quaternion at a time (also compiled by numba);
* :mod:`~quatspline.rotations.so3_functions`: functions of one rotation vector as
  polynomials in its cross-product matrix (the Jacobian factors of a fit);
* :mod:`~quatspline.rotations.scipy_rotations`: fast ``scipy`` ``Rotation`` construction;
* :mod:`~quatspline.rotations.validation`: the checks of the public API's input.

The ground floor: imports only numpy, scipy and :mod:`quatspline.errors`.
"""
