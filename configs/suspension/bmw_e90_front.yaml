# BMW E90 (330i 2006) front MacPherson strut, left front corner.
# Numbers stored exactly as published (metres); converted to mm on load.
# Chrono point names: SPINDLE, LCA_F, LCA_B, LCA_U, SHOCK_C, SHOCK_U, TIEROD_C, TIEROD_U.
name: bmw_e90_front
label: BMW E90 front strut (Chrono)     # in figure titles and the report
type: macpherson
description: >
  Second mechanism of the study: a MacPherson strut. The strut axis (SHOCK_U -> SHOCK_C at
  the design pose) is fixed in the upright and passes through the chassis top mount
  SHOCK_C; the lower control arm turns about LCA_F-LCA_B with a ball joint at LCA_U; the
  tie rod has a fixed length with the steering rack held fixed. Rigid upright.
source: >
  Project Chrono, src/chrono_models/vehicle/bmw/BMW_E90_MacPhersonStrut.cpp,
  BMW_E90_MacPhersonStrut::getLocation (SI units; vehicle parameters from SAE Paper
  2007-01-0818 there), github.com/projectchrono/chrono, BSD-3-Clause licence.
licence: BSD-3-Clause (Project Chrono)
frame: vehicle frame, x forward, y left, z up
units: m
hardpoints:
  wheel_center:     [0, 0.750062, 0]                  # SPINDLE
  lower_arm_front:  [0.27051, 0.34544, -0.05969]      # LCA_F
  lower_arm_rear:   [-0.04318, 0.37338, -0.12573]     # LCA_B
  lower_ball_joint: [0.02794, 0.66294, -0.10414]      # LCA_U
  strut_top:        [-0.08382, 0.54102, 0.46863]      # SHOCK_C
  strut_lower:      [-0.00508, 0.61976, -0.00127]     # SHOCK_U
  tie_rod_inner:    [-0.2, 0.2, -0.05]                # TIEROD_C
  tie_rod_outer:    [-0.2, 0.574803759, -0.00127]     # TIEROD_U
# The source gives no spindle-axis point; Chrono builds the spindle with its
# spin axis along the chassis y axis (zero static camber and toe).
spin_axis: [0, 1, 0]
