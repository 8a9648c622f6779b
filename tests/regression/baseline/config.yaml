config:
  benchmarks:
    max_time: 1.0
    min_rounds: 5
  boundaries:
  - paper
  - natural
  - clamped
  - not-a-knot
  claims: paper/claims.yaml
  compiled_solves: false
  constant_angle_rtol: 1.0e-12
  convergence:
    geometry: hmmwv_front
    n_points:
    - 9
    - 17
    - 33
    - 49
    - 65
    - 98
    - 129
    - 257
    - 513
    samples: 5000
  design:
    boundaries:
    - paper
    - clamped
    - not-a-knot
    error_samples: 2000
    figure_tol: 1.0e-07
    max_n: 6000
    skip:
    - - adaptive
      - paper
    strategies:
    - uniform
    - constant-angle
    - end-refined
    - equidistributed
    - adaptive
    tolerances:
    - 1.0e-05
    - 1.0e-06
    - 1.0e-07
    - 1.0e-08
    - 1.0e-09
  dynamics:
    dt_s:
      bump: 0.0002
      sweep: 0.0004
    durations_s:
      bump: 0.2
      sweep: 1.0
    exudyn_arm_mass_ratios:
    - 0.01
    - 0.001
    exudyn_dt_s: 0.0002
    geometries:
    - hmmwv_front
    - bmw_e90_front
    parameter_dir: configs/dynamics
    roads:
    - bump
    - sweep
    tables:
    - boundary: paper
      n: 33
      name: paper-n33
      points: constant-angle
    - boundary: clamped
      name: design-1e-7
      points: design
      strategy: equidistributed
  geometries:
  - hmmwv_front
  - sedan
  - generic
  - bmw_e90_front
  geometry_dir: configs/suspension
  interior:
    first: 3
    last_from_end: 4
  maps:
    boundaries:
    - - not-a-knot
      - not-a-knot
    - - natural
      - natural
    - - paper
      - paper
    geometries:
    - hmmwv_front
    - bmw_e90_front
    grids:
    - - 17
      - 9
    - - 33
      - 17
    peers:
    - bilinear-slerp
    - bicubic-quat
    - bicubic-rotvec
    - nested-rotationspline
    placements:
      rack: uniform
      travel: uniform
    rack_range:
    - -60.0
    - 60.0
    tolerances: []
    travel_range:
    - -80.0
    - 80.0
    truth_grid:
    - 81
    - 61
  max_iter:
    fixed-point: 2000
    newton: 50
  n_points:
  - 33
  - 49
  - 98
  paper_geometry: hmmwv_front
  paper_method:
    boundary: paper
    solver: fixed-point
    variant: nonuniform
  peers:
  - scipy-rotationspline
  - scipy-slerp
  - squad
  - quat-cubic
  - rotvec-cubic-natural
  - rotvec-cubic-not-a-knot
  robustness:
    n: 12
    seeds:
    - 0
    - 1
    spacing_ratios:
    - 1
    - 2
    - 5
    - 10
    - 100
    steps_deg:
    - 5
    - 15
    - 30
    - 45
    - 60
    - 90
    - 120
    - 150
    - 170
    - 178
  solvers:
  - fixed-point
  - newton
  tables:
  - csv: configs/tables/sedan_rig.csv
    name: sedan_rig
    truth: configs/tables/sedan_rig_truth.csv
  tol: 1.0e-14
  travel_range:
  - -80.0
  - 80.0
  truth_check:
    angle_tol_rad: 1.0e-12
    wheel_center_tol_mm: 1.0e-09
  truth_samples: 500
  variants:
  - nonuniform
  - uniform-travel
  - uniform-index
overrides: {}
