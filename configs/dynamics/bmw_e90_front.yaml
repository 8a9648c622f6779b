# Corner dynamics of the BMW E90 front MacPherson strut (quatspline.dynamics.parameters).
# Units are in the key names; converted to SI on load (mm -> m, N/mm -> N/m, N s/mm -> N s/m).
geometry: bmw_e90_front
source: >
  Project Chrono, src/chrono_models/vehicle/bmw/BMW_E90_MacPhersonStrut.cpp (BSD-3-Clause;
  vehicle data from SAE Paper 2007-01-0818 there): spindle 9.962 kg, strut 13.5 kg,
  upright 13.51 kg, spring 29770 N/m and damping coefficient 4352.49 N s/m between
  SPRING_C = SHOCK_C (the strut top) and SPRING_U = SHOCK_U (the strut's lower point),
  static wheel load 560 kg (5494 N). Assumed (no source at hand): 22 kg for the 17 in
  wheel and 225/45 R17 tyre, its inertia, and the tyre's 250 N/mm.
notes: >
  The coil-over is along the strut, from strut_top to strut_lower, as in Chrono; Chrono's
  damper is degressive (linear coefficient 4352.49 N s/m, exponent 1.3), here linear
  with that coefficient. Centre of mass at the wheel centre; inertia about it in the
  vehicle axes at the design pose: the wheel's diametral moments (22 kg, 0.31 m radius,
  about 0.8 kg m^2) plus the upright's (Chrono 0.0138, 0.0146, 0.00283 kg m^2) and an
  allowance for the strut body; the wheel's spin moment is left out (the wheel turns
  freely; spin is not modelled).
body:
  mass_kg: 58.972
  centre_of_mass_mm: null
  inertia_kg_m2: [[0.9, 0.0, 0.0], [0.0, 0.15, 0.0], [0.0, 0.0, 0.85]]
spring:
  chassis_point_mm: [-83.82, 541.02, 468.63]
  upright_point: strut_lower
  rate_N_per_mm: 29.77
  damping_N_s_per_mm: 4.35249
tyre:
  rate_N_per_mm: 250.0
  static_load_N: 5494.0
