# The small grid of the Slurm test (tests/slurm/run.sh): one geometry, n = 33, small studies.
geometries: [hmmwv_front]
n_points: [33]
convergence: {geometry: hmmwv_front, n_points: [9, 17, 33], samples: 400}
robustness: {steps_deg: [10, 170], spacing_ratios: [1, 10], n: 8, seeds: [0]}
