# Corner dynamics of the HMMWV front double wishbone (quatspline.dynamics.parameters).
# Units are in the key names; converted to SI on load (mm -> m, N/mm -> N/m, N s/mm -> N s/m).
geometry: hmmwv_front
source: >
  Project Chrono, src/chrono_models/vehicle/hmmwv/suspension/HMMWV_DoubleWishbone.cpp
  (BSD-3-Clause): upright 19.450 kg and spindle 14.705 kg, spring 167062 N/m between
  SPRING_C (4.095, 20.07, 7.775) in on the chassis and SPRING_A on the lower arm, shock
  midstroke slopes 71.50 (compression) and 128.25 (rebound) lbf s/in. Assumed (no source
  at hand): 50 kg for the 37x12.5R16.5 wheel and tyre, its inertia, the tyre's 350 N/mm and
  the static wheel load 6600 N (a 2.36 t vehicle with 57 % on the front axle).
notes: >
  Simplification: Chrono's spring and shock sit on the lower arm; the reduced model has
  massless arms and a coil-over on the upright, so its upright end is the lower ball
  joint and its chassis end Chrono's SPRING_C. Rate and damping are scaled so that the
  wheel rate and wheel damping at the design pose equal Chrono's: the motion ratio
  dl/ds is -0.4517 for Chrono's spring (-0.4539 for its shock) and -0.5324 for this
  coil-over, so 167062 N/m * (0.4517 / 0.5324)^2 = 120.2 N/mm (wheel rate 34.1 N/mm) and
  the mean midstroke damping 17.49 N s/mm * (0.4539 / 0.5324)^2 = 12.7 N s/mm (wheel
  damping 3.6 N s/mm). Centre of mass at the wheel centre; inertia about it in the vehicle
  axes at the design pose: the wheel's diametral moments (50 kg, 0.47 m radius, about
  3 kg m^2) plus the upright's (Chrono 0.1656, 0.1934, 0.04367 kg m^2); the wheel's spin
  moment is left out (the wheel turns freely; spin is not modelled).
body:
  mass_kg: 84.155
  centre_of_mass_mm: null
  inertia_kg_m2: [[3.2, 0.0, 0.0], [0.0, 0.5, 0.0], [0.0, 0.0, 3.1]]
spring:
  chassis_point_mm: [104.013, 509.778, 197.485]
  upright_point: lower_ball_joint
  rate_N_per_mm: 120.2
  damping_N_s_per_mm: 12.7
tyre:
  rate_N_per_mm: 350.0
  static_load_N: 6600.0
