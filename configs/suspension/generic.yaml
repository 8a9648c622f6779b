# Chrono "Generic DoubleWishbone", left front corner.
# Numbers stored exactly as published (metres); converted to mm on load.
name: generic
label: Generic front (Chrono)                # in figure titles and the report
description: Chrono generic-vehicle front double wishbone. Rigid upright, fixed steering rack.
source: >
  Project Chrono, data/vehicle/generic/suspension/DoubleWishbone.json
  (keys "Upper Control Arm", "Lower Control Arm", "Tierod", "Spindle" COM),
  github.com/projectchrono/chrono, BSD-3-Clause licence.
licence: BSD-3-Clause (Project Chrono)
frame: vehicle frame, x forward, y left, z up
notes: >
  Chrono revisions differ in the upper-arm front x: +0.160 (e.g. commit c9b2e70f,
  used here, as specified in the issue) and -0.160 (e.g. commit 38a8035b).
units: m
hardpoints:
  wheel_center:     [-0.040, 1.100, -0.026]    # Spindle COM
  upper_arm_front:  [0.160, 0.539, 0.243]      # Upper Control Arm, Location Chassis Front
  upper_arm_rear:   [-0.339, 0.587, 0.249]     # Upper Control Arm, Location Chassis Back
  upper_ball_joint: [-0.088, 0.808, 0.243]     # Upper Control Arm, Location Upright
  lower_arm_front:  [0.199, 0.479, -0.206]     # Lower Control Arm, Location Chassis Front
  lower_arm_rear:   [-0.279, 0.539, -0.200]    # Lower Control Arm, Location Chassis Back
  lower_ball_joint: [-0.040, 0.898, -0.265]    # Lower Control Arm, Location Upright
  tie_rod_inner:    [-0.279, 0.479, -0.026]    # Tierod, Location Chassis
  tie_rod_outer:    [-0.220, 0.898, -0.026]    # Tierod, Location Upright
# The file's "Camber Angle (deg)" and "Toe Angle (deg)" are 0: spin axis along y.
spin_axis: [0, 1, 0]
