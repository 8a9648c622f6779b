# Corner dynamics of the Chrono sedan front double wishbone (quatspline.dynamics.parameters).
# Units are in the key names; converted to SI on load (mm -> m, N/mm -> N/m, N s/mm -> N s/m).
geometry: sedan
source: >
  Project Chrono (BSD-3-Clause), data/vehicle/sedan/: suspension/Sedan_DoubleWishbone.json
  (spindle 1.103 kg, upright 1.397 kg with moments 0.0138, 0.0146, 0.00283 kg m^2; spring
  500000 N/m and damping 10000 N s/m between the chassis point (-0.04, 0.52, 0.23) m and
  (0.0, 0.62, -0.27) m on the lower arm), wheel/Sedan_Wheel.json (13.2 kg, 0.100 kg m^2),
  tire/Sedan_TMeasyTire.json (11.5 kg, diametral moment 0.156 kg m^2, vertical stiffness
  411121 N/m), chassis/Sedan_Chassis.json (1250 kg). Assumed (no source at hand): the
  chassis mass split evenly over the four corners, so the static wheel load is
  (1250 / 4 + 27.2) kg * 9.81 m/s^2 = 3332 N.
notes: >
  Simplification as for hmmwv_front: Chrono's spring and shock sit on the lower arm (its
  Shock entry repeats the spring's numbers; read here as the one damper); the reduced model
  has massless arms and a coil-over from Chrono's spring chassis point to the lower ball
  joint. Rate and damping are scaled so that the wheel rate and wheel damping at the
  design pose equal Chrono's: the motion ratio dl/ds is -0.5194 for Chrono's spring and
  -0.8316 for this coil-over, so 500 N/mm * (0.5194 / 0.8316)^2 = 195.0 N/mm (wheel rate
  134.9 N/mm) and 10 N s/mm * 0.3900 = 3.90 N s/mm. Mass 27.2 kg (spindle, upright, wheel,
  tyre); centre of mass at the wheel centre (the upright, 5 % of the mass, sits 56 mm
  inboard: a 3 mm shift, 0.004 kg m^2, left out); inertia about it in the vehicle axes at
  the design pose: x and z the diametral moments of tyre, wheel and spindle plus the
  upright's, y the upright's only (the spin moments belong to the free wheel spin, which
  is not modelled).
body:
  mass_kg: 27.2
  centre_of_mass_mm: null
  inertia_kg_m2: [[0.2703, 0.0, 0.0], [0.0, 0.0146, 0.0], [0.0, 0.0, 0.2593]]
spring:
  chassis_point_mm: [-40.0, 520.0, 230.0]
  upright_point: lower_ball_joint
  rate_N_per_mm: 195.0
  damping_N_s_per_mm: 3.90
tyre:
  rate_N_per_mm: 411.121
  static_load_N: 3332.0
