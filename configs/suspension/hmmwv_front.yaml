# HMMWV front double wishbone, left front corner (the default geometry).
# Numbers stored exactly as published (inches); converted to mm on load (1 in = 25.4 mm).
# Chrono point names: SPINDLE, UCA_F, UCA_B, UCA_U, LCA_F, LCA_B, LCA_U, TIEROD_C, TIEROD_U.
name: hmmwv_front
label: HMMWV front (Chrono)                # in figure titles and the report
description: >
  Stand-in for the paper's double-wishbone geometry (Blundell & Harty 2004, Fig. 1,
  not available). Rigid upright, fixed steering rack.
source: >
  Project Chrono, src/chrono_models/vehicle/hmmwv/suspension/HMMWV_DoubleWishbone.cpp,
  HMMWV_DoubleWishboneFront::getLocation (values multiplied by in2m there),
  github.com/projectchrono/chrono, BSD-3-Clause licence.
licence: BSD-3-Clause (Project Chrono)
frame: vehicle frame, x forward, y left, z up
units: in
hardpoints:
  wheel_center:     [-1.59, 35.815, -1.035]      # SPINDLE
  upper_arm_front:  [-1.8864, 17.5575, 9.6308]   # UCA_F
  upper_arm_rear:   [-10.5596, 18.8085, 7.6992]  # UCA_B
  upper_ball_joint: [-2.088, 28.17, 8.484]       # UCA_U
  lower_arm_front:  [8.79, 12.09, 0]             # LCA_F
  lower_arm_rear:   [-8.79, 12.09, 0]            # LCA_B
  lower_ball_joint: [-1.40, 30.965, -4.65]       # LCA_U
  tie_rod_inner:    [-9.855, 17.655, 2.135]      # TIEROD_C
  tie_rod_outer:    [-6.922, 32.327, -0.643]     # TIEROD_U
# The source gives no spindle-axis point; Chrono builds the spindle with its
# spin axis along the chassis y axis (zero static camber and toe).
spin_axis: [0, 1, 0]
