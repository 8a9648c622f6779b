# The small grid of the Slurm test (tests/slurm/run.sh): one geometry, n = 33, small studies.
# Outputs in results/small/ (a config other than configs/config.yaml needs a run name).
run: small
geometries: [hmmwv_front]
n_points: [33]
convergence: {geometry: hmmwv_front, n_points: [9, 17, 33], samples: 400}
robustness: {steps_deg: [10, 170], spacing_ratios: [1, 10], n: 8, seeds: [0]}
design:       # two tolerances, three strategies (the full grid designs five of each)
  tolerances: [1.0e-6, 1.0e-7]
  strategies: [constant-angle, end-refined, equidistributed]
  boundaries: [paper, not-a-knot]
  figure_tol: 1.0e-7
  max_n: 1000
  error_samples: 500
maps:         # one small grid on a coarse truth (the full grid: configs/config.yaml)
  travel_range: [-80.0, 80.0]
  rack_range: [-60.0, 60.0]
  truth_grid: [41, 25]
  grids: [[9, 5]]
  placements: {travel: uniform, rack: uniform}
  boundaries: [[not-a-knot, not-a-knot], [paper, paper]]
  peers: [bilinear-slerp, bicubic-quat, bicubic-rotvec, nested-rotationspline]
  tolerances: []
dynamics:     # none (tests/workflow/test_dynamics_pipeline.py runs a tiny one)
  geometries: []
