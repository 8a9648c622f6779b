# Corner dynamics of the Chrono generic front double wishbone (quatspline.dynamics.parameters).
# Units are in the key names; converted to SI on load (mm -> m, N/mm -> N/m, N s/mm -> N s/m).
geometry: generic
source: >
  Project Chrono (BSD-3-Clause), data/vehicle/generic/: suspension/DoubleWishbone.json at
  commit c9b2e70f (as configs/suspension/generic.yaml; spindle 14.705 kg with diametral
  moment 0.04117 kg m^2, upright 19.450 kg at (-0.040, 0.880, -0.026) m with moments
  0.1656, 0.1934, 0.04367 kg m^2; spring 369149 N/m between (-0.064, 0.659, 0.094) m and
  (-0.040, 0.718, -0.206) m on the lower arm; shock 22459 N s/m between (-0.088, 0.599,
  0.393) m and that arm point), wheel/WheelSimple.json (45 kg, 0.113 kg m^2),
  tire/FialaTire.json (35 kg, diametral moment 3.0 kg m^2, vertical stiffness 310000 N/m),
  chassis/Chassis.json (2086.52 kg). Assumed (no source at hand): the chassis mass split
  evenly over the four corners, so the static wheel load is (2086.52 / 4 + 114.155) kg *
  9.81 m/s^2 = 6237 N.
notes: >
  Simplification as for hmmwv_front: Chrono's spring and shock sit on the lower arm; the
  reduced model has massless arms and a coil-over from Chrono's spring chassis point to the
  lower ball joint. Rate and damping are scaled so that the wheel rate and wheel damping at
  the design pose equal Chrono's: the motion ratio dl/ds is -0.4996 for Chrono's spring,
  -0.4994 for its shock and -0.7073 for this coil-over, so 369.149 N/mm * (0.4996 /
  0.7073)^2 = 184.2 N/mm (wheel rate 92.1 N/mm) and 22.459 N s/mm * (0.4994 / 0.7073)^2 =
  11.20 N s/mm. Mass 114.155 kg (spindle, upright, wheel, tyre), centre of mass 37.5 mm
  inboard of the wheel centre (the upright's 220 mm offset); inertia about it in the
  vehicle axes at the design pose: x and z the diametral moments of tyre, wheel and
  spindle plus the upright's and the parallel-axis terms (0.781 kg m^2), y the upright's
  only (the spin moments belong to the free wheel spin, which is not modelled).
body:
  mass_kg: 114.155
  centre_of_mass_mm: [-40.0, 1062.52, -26.0]
  inertia_kg_m2: [[4.101, 0.0, 0.0], [0.0, 0.1934, 0.0], [0.0, 0.0, 3.979]]
spring:
  chassis_point_mm: [-64.0, 659.0, 94.0]
  upright_point: lower_ball_joint
  rate_N_per_mm: 184.2
  damping_N_s_per_mm: 11.20
tyre:
  rate_N_per_mm: 310.0
  static_load_N: 6237.0
