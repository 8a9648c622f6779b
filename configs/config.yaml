# The study grid of the reproduction pipeline (validated by workflow/schemas/config.schema.yaml).
# Travel in mm, angles in rad; degrees only in figures and tables.

geometry_dir: configs/suspension
geometries: [hmmwv_front, sedan, generic, bmw_e90_front]
# paper_geometry: the paper's stand-in, its figures also go to results/figures/; default:
# the first of `geometries` (so `--config geometries=[sedan]` alone runs one geometry)

travel_range: [-80.0, 80.0]          # mm, vertical wheel-centre travel
truth_samples: 500                   # the paper's exact comparison set
n_points: [33, 49, 98]               # data points per look-up table
constant_angle_rtol: 1.0e-12         # spread of the angle between successive points

# Variants of the paper's method (QuaternionBSpline):
#   nonuniform     constant-angle data points, knots = travel (the paper's method)
#   uniform-travel uniformly spaced data points, knots = travel (Kim et al.'s uniform case)
#   uniform-index  constant-angle data points, knots = point index (uniform formulas on
#                  non-uniform data), evaluated through the piecewise-linear travel -> index map
variants: [nonuniform, uniform-travel, uniform-index]
boundaries: [paper, natural, clamped, not-a-knot]
# Newton for every boundary; fixed-point (eq. 14) wherever it applies (boundary "paper").
solvers: [fixed-point, newton]
tol: 1.0e-14                         # rad, solver tolerance
max_iter:
  fixed-point: 2000
  newton: 50
# The fits on numba's compiled solves (quatspline.fit.compiled; needs the `fast` extra):
# the same curves as the numpy path, to rounding. Off by default: the study's cost is its exact
# truth, not its fits, and numba's first compilation on a clean clone (about 50 s of CPU,
# docs/benchmarks.md) is not repaid here.
compiled_solves: false

# The paper's method, as plotted in its Figs. 3 and 4.
paper_method: {variant: nonuniform, boundary: paper, solver: fixed-point}

# "interior" = between data point `first` and data point n - `last_from_end`
# (outside the first and last k = 4 points, the paper's words).
interior: {first: 3, last_from_end: 4}

# Peer methods as further variants (same data points, truth and theta_e).
peers: [scipy-rotationspline, scipy-slerp, squad, quat-cubic, rotvec-cubic-natural, rotvec-cubic-not-a-knot]

convergence:             # on `geometry`, default: paper_geometry
  n_points: [9, 17, 33, 49, 65, 98, 129, 257, 513]
  samples: 5000      # ~10x the largest n, so the sampled max error is the true max

robustness:
  steps_deg: [5, 15, 30, 45, 60, 90, 120, 150, 170, 178]
  spacing_ratios: [1, 2, 5, 10, 100]
  n: 12
  seeds: [0, 1]
# The opt-in timing run (`snakemake --cores 2 benchmarks`): time per benchmark, s.
benchmarks: {max_time: 1.0, min_rounds: 5}

claims: paper/claims.yaml

# Cross-check of the exact truth against the Exudyn multibody model (every geometry, at the
# truth samples); a larger difference stops the pipeline. Skipped if exudyn is not installed.
truth_check: {angle_tol_rad: 1.0e-12, wheel_center_tol_mm: 1.0e-9}
# Look-up table design for a tolerance (quatspline.design): the smallest certified table
# per strategy x end condition x tolerance, on every geometry. The paper's method is
# constant-angle points with boundary paper. `skip`: (strategy, boundary) pairs left out
# of the pipeline (python-adaptive's points with the paper's ends need ~4000 points and
# ~30 s at 1e-9 rad; the library designs them). Boundary natural behaves like paper.
design:
  tolerances: [1.0e-5, 1.0e-6, 1.0e-7, 1.0e-8, 1.0e-9]   # rad, max angle error
  strategies: [uniform, constant-angle, end-refined, equidistributed, adaptive]
  boundaries: [paper, clamped, not-a-knot]
  skip: [[adaptive, paper]]
  figure_tol: 1.0e-7       # rad: the tables and errors of design_errors
  max_n: 6000              # largest table searched
  error_samples: 2000      # travels of results/design/{geometry}_errors.csv
# Steered corners (2-D maps, travel x rack): quatspline.QuaternionSurface against the
# interpolants simulators use today, on the exact steered truth of each geometry (the
# tie-rod inner point moved along `rack_axis`). Every geometry must reach the whole
# rectangle (checked before any job). results/maps/, figures map_*, bump_steer_*.
maps:
  # Those not in `geometries` are skipped; without the key: all of `geometries`. Two corners
  # (a double wishbone and the strut, as in `dynamics`) keep the study inside its 30 s of the
  # 2-core run; all four: configs/runs/maps-full.yaml.
  geometries: [hmmwv_front, bmw_e90_front]
  travel_range: [-80.0, 80.0]        # mm
  rack_range: [-60.0, 60.0]          # mm
  # exact samples, travel x rack (2 mm; configs/runs/maps-full.yaml: 201 x 121, 1 mm)
  truth_grid: [81, 61]
  # The 65 x 33 grid as well: configs/runs/maps-full.yaml (another ~20 s on 2 cores).
  grids: [[17, 9], [33, 17]]
  placements: {travel: uniform, rack: uniform}
  boundaries: [[not-a-knot, not-a-knot], [natural, natural], [paper, paper]]
  peers: [bilinear-slerp, bicubic-quat, bicubic-rotvec, nested-rotationspline]
  # Map design per tolerance (rad; quatspline.design.design_map against uniform points with
  # the paper's ends): opt-in, ~30-60 s per geometry; configs/runs/maps-full.yaml has it.
  tolerances: []
# Users' own look-up tables: a name, a CSV in any layout `quatspline fit` reads (`options`:
# time_column, orientation, columns, scalar_first, euler, degrees) and an optional dense
# truth CSV (travel, qx..qw or r11..r33, optional wc_x..wc_z). They run through the variants
# that apply to one set of points (nonuniform, uniform-index), every boundary (clamped only
# with end-rate columns), solver and peer; results in results/tables/{name}/, figures in
# results/figures/tables/{name}/, the error check in results/tables.csv and the report.
# Without `truth` the report shows the error estimated from the table alone.
# The example, made by `python -m quatspline.study.studies.example_table configs/tables`: the sedan's
# exact model at 40 Chebyshev-Lobatto travels as rotation matrices and wheel centres.
tables:
  - name: sedan_rig
    csv: configs/tables/sedan_rig.csv
    truth: configs/tables/sedan_rig_truth.csv
# What the table buys (issue #25): a corner's dynamics (quatspline.dynamics, one DOF, the
# wheel travel; parameters in `parameter_dir`/{geometry}.yaml) driven by the exact
# kinematics, by each table and, as the reduction's check, Exudyn's full multibody corner
# with light arms. One job per (geometry, road): results/dynamics/{geometry}/{road}.csv (the
# time series) and results/dynamics/summary.csv (errors against exact, wall time per
# simulated second side by side in one process); figures in results/figures/dynamics/.
# Every reduced run is repeated at dt/2: the tables' effect must move < 1 % (the note).
# Every geometry with a parameter file: configs/runs/dynamics-full.yaml.
dynamics:
  # One double wishbone and the strut; those not in `geometries` are skipped (so that
  # `--config geometries=[sedan]` runs the rest of the study alone); [] = none. Without the
  # key: every one of `geometries` with a parameter file (configs/runs/dynamics-full.yaml).
  geometries: [hmmwv_front, bmw_e90_front]
  parameter_dir: configs/dynamics
  roads: [bump, sweep]       # quatspline.dynamics.ROADS: the 50 mm half-sine bump, the 1-20 Hz sweep
  durations_s: {bump: 0.2, sweep: 1.0}       # run length per road
  dt_s: {bump: 2.0e-4, sweep: 4.0e-4}        # RK4 step per road (the bump's kinks need the finer)
  # Tables: the exact poses at the table's travels (over `travel_range`), fitted. `points`:
  # constant-angle (n points, the paper's placement) or design (the design study's table
  # at design.figure_tol of `strategy` and `boundary`, results/design/{geometry}_tables.csv).
  tables:
    - {name: paper-n33, points: constant-angle, n: 33, boundary: paper}
    - {name: design-1e-7, points: design, strategy: equidistributed, boundary: clamped}
  exudyn_arm_mass_ratios: [0.01, 0.001]      # arm mass / corner mass; [] = no Exudyn run
  exudyn_dt_s: 2.0e-4                        # generalized-alpha step (divides every dt_s)
