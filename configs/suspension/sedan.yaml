# Chrono "Sedan DoubleWishbone", left front corner.
# Numbers stored exactly as published (metres); converted to mm on load.
name: sedan
label: Sedan front (Chrono)                # in figure titles and the report
description: Chrono sedan front double wishbone. Rigid upright, fixed steering rack.
source: >
  Project Chrono, data/vehicle/sedan/suspension/Sedan_DoubleWishbone.json
  (keys "Upper Control Arm", "Lower Control Arm", "Tierod", "Spindle" COM),
  github.com/projectchrono/chrono, BSD-3-Clause licence.
licence: BSD-3-Clause (Project Chrono)
frame: vehicle frame, x forward, y left, z up
units: m
hardpoints:
  wheel_center:     [0, 0.7979, -0.1199]       # Spindle COM
  upper_arm_front:  [-0.100, 0.470, 0.105]     # Upper Control Arm, Location Chassis Front
  upper_arm_rear:   [-0.250, 0.510, 0.110]     # Upper Control Arm, Location Chassis Back
  upper_ball_joint: [-0.040, 0.695, 0.105]     # Upper Control Arm, Location Upright
  lower_arm_front:  [0.2, 0.42, -0.27]         # Lower Control Arm, Location Chassis Front
  lower_arm_rear:   [-0.2, 0.47, -0.265]       # Lower Control Arm, Location Chassis Back
  lower_ball_joint: [0, 0.77, -0.32]           # Lower Control Arm, Location Upright
  tie_rod_inner:    [-0.2, 0.42, -0.12]        # Tierod, Location Chassis
  tie_rod_outer:    [-0.15, 0.77, -0.12]       # Tierod, Location Upright
# The file's "Camber Angle (deg)" and "Toe Angle (deg)" are 0: spin axis along y.
spin_axis: [0, 1, 0]
