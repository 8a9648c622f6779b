# The maps study on all four geometries (no `geometries` key: every one of `geometries`) and
# every grid of the issue's study, 17 x 9 to 65 x 33 (an overlay: only these keys replace
# configs/config.yaml's; the `maps` block is replaced whole).
#   snakemake --cores 2 --configfile configs/runs/maps-full.yaml results/maps-full/maps/summary.csv
run: maps-full
maps:
  travel_range: [-80.0, 80.0]
  rack_range: [-60.0, 60.0]
  truth_grid: [201, 121]
  grids: [[17, 9], [33, 17], [65, 33]]
  placements: {travel: uniform, rack: uniform}
  boundaries: [[not-a-knot, not-a-knot], [natural, natural], [paper, paper]]
  peers: [bilinear-slerp, bicubic-quat, bicubic-rotvec, nested-rotationspline]
  tolerances: [1.0e-4, 1.0e-5]      # the map design (results/maps/{geometry}/design.csv)
