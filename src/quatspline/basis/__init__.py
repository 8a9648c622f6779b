"""The cumulative cubic B-spline basis and the curve on one segment: what fit and curve share.

* :mod:`~quatspline.basis.cumulative`: knots (the data times extended at both
  ends), the cumulative basis per segment, the interpolation weights ``a_i, b_i``;
* :mod:`~quatspline.basis.segment`: the curve and its angular derivatives (all
  orders, any link length, complex values) on one segment per point, the reference;
* :mod:`~quatspline.basis.segment_table`: the same curve (rotation, body rate)
  arranged for speed, per segment table and per point on Python floats.

Imports only :mod:`quatspline.rotations` (and numpy).
"""
