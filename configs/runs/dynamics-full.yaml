# What the table buys on every geometry with a corner parameter file (configs/dynamics/),
# the roads' whole suggested runs (the bump 0.4 s, its settling included; the sweep 1 s) and
# more tables: the paper's method at n = 33 and 98, and two designs at design.figure_tol
# (1e-7 rad). An overlay: only these keys replace configs/config.yaml's (nested keys merge;
# the `tables` list is replaced whole). About 8 minutes on 2 cores (the four geometries'
# design jobs for the designed tables' travels, then the eight cases, ~1 min each):
#   snakemake --cores 2 results/dynamics-full/dynamics/summary.csv \
#       --configfile configs/runs/dynamics-full.yaml
run: dynamics-full
dynamics:
  geometries: [hmmwv_front, sedan, generic, bmw_e90_front]   # every configs/dynamics/*.yaml
  roads: [bump, sweep]
  durations_s: {bump: 0.4, sweep: 1.0}
  # Finer steps than the default: the 98-point table's effect (~1e-7 mm) and the stiff sedan's
  # need them for the halving check (at the default steps they move 1-14 %). Measured here:
  # every effect moves < 1 % but the 98-point table's on the bump of sedan and generic
  # (1.1-1.2 %, a 3e-8..7e-8 mm effect at the bump's kinks; the job log warns).
  dt_s: {bump: 1.0e-4, sweep: 1.0e-4}
  tables:
    - {name: paper-n33, points: constant-angle, n: 33, boundary: paper}
    - {name: paper-n98, points: constant-angle, n: 98, boundary: paper}
    - {name: design-1e-7, points: design, strategy: equidistributed, boundary: clamped}
    - {name: design-1e-7-end-refined, points: design, strategy: end-refined, boundary: paper}
  exudyn_arm_mass_ratios: [0.01, 0.001]
  exudyn_dt_s: 1.0e-4
