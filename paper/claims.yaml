# Checkable claims of Houdek, Verlinden & Hajzman, "Non-uniform quaternion spline
# interpolation in vehicle kinematics" (seed paper), as data. Each claim names a
# check implemented in quatspline.study.report.claims and the thresholds of its verdict:
# "reproduced" within `reproduced`, "partly" within `partly`, otherwise "not".
# All checks use the paper's method (config key paper_method) on each geometry;
# theta_e = error angle / mean angle between successive data points.
source: ../shared/seeds/000_c66baac3e57d3873.txt
claims:
  - id: zero_error_at_data_points
    quote: "Figs. 3 and 4 show that we successfully achieved interpolation property, i.e., zero error at data points."
    check: datapoint_error
    # max theta_e at the data points; 1e-10 relative is ~1e-13 rad at these spacings.
    reproduced: 1.0e-10
    partly: 1.0e-6
  - id: largest_error_near_the_ends
    quote: "Whatever the number of interpolation points the highest interpolation error intervals are always given by the first and last k data points (k = 4 is the order of the interpolation)."
    check: argmax_outside_interior
    # fraction of (geometry, n) cases whose largest error lies outside the interior
    reproduced: 1.0
    partly: 0.5
  - id: interior_error_roughly_constant
    quote: "the maximum interpolation error theta_e remains approximately constant inside the interpolated interval"
    check: interior_flatness
    # ratio of the largest to the smallest per-interval max theta_e inside the interior
    reproduced: 3.0
    partly: 10.0
  - id: interior_level_n33
    quote: "for 33 data points (members of look-up table) we achieved theta_e ~ 1e-4"
    check: interior_level
    n: 33
    expected: 1.0e-4
    # verdict on the factor between measured and expected interior max theta_e
    reproduced: 2.0
    partly: 10.0
  - id: interior_level_n49
    quote: "for 49 data points theta_e = 3 x 10^-5"
    check: interior_level
    n: 49
    expected: 3.0e-5
    reproduced: 2.0
    partly: 10.0
  - id: interior_level_n98
    quote: "for 98 data points theta_e is equal to zero inside the interpolated interval"
    check: interior_below
    n: 98
    # "zero at plot scale": on a linear axis that reaches at least the n = 33 level
    # (the paper's Fig. 4), a curve below 2 % of it looks like zero (reproduced);
    # below 10 % it is a thin line near zero (partly).
    reference_n: 33
    reproduced: 0.02
    partly: 0.1
  - id: c2_continuity
    quote: "As far as the proposed interpolation fulfils C2 continuity"
    check: c2_continuity
    # max jump of angular velocity and acceleration at the knots, relative to their size
    reproduced: 1.0e-10
    partly: 1.0e-6
  - id: fixed_point_converges
    quote: "the proposed iterative method, Eq. (14), is utilized to solve this system. For the initial guess, q_i = Q_i is considered."
    check: fixed_point_converges
    # fraction of the grid's fixed-point fits that converged to tol
    reproduced: 1.0
    partly: 0.5
