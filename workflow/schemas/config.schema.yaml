$schema: https://json-schema.org/draft/2020-12/schema
title: quatspline study configuration
type: object
additionalProperties: false
properties:
  run:
    type: string
    pattern: "^[A-Za-z0-9][A-Za-z0-9_.-]*$"
    description: >
      name of a partial or variant run; its outputs go to results/{run}/ (and logs/{run}/)
      instead of results/, so a partial run never overwrites the full grid
  geometry_dir: {type: string, description: folder with the geometry YAML files}
  geometries:
    type: array
    minItems: 1
    uniqueItems: true
    items: {type: string, pattern: "^[A-Za-z0-9_-]+$"}
  paper_geometry:
    type: string
    description: >
      the geometry standing in for the paper's; one of geometries (default: the first)
  travel_range:
    type: array
    minItems: 2
    maxItems: 2
    items: {type: number}
  truth_samples: {type: integer, minimum: 10}
  n_points:
    type: array
    minItems: 1
    uniqueItems: true
    items: {type: integer, minimum: 2}
  constant_angle_rtol: {type: number, exclusiveMinimum: 0}
  variants:
    type: array
    minItems: 1
    uniqueItems: true
    items: {enum: [nonuniform, uniform-travel, uniform-index]}
  boundaries:
    type: array
    minItems: 1
    uniqueItems: true
    items: {enum: [paper, natural, clamped, not-a-knot]}
  solvers:
    type: array
    minItems: 1
    uniqueItems: true
    items: {enum: [fixed-point, newton]}
  tol: {type: number, exclusiveMinimum: 0}
  compiled_solves:
    type: boolean
    description: >-
      fit with numba's compiled solves (quatspline.fit.compiled, the `fast` extra) instead
      of the numpy path; the same curves (default false: the one-time compilation costs
      more than the study's fits save)
  max_iter:
    type: object
    additionalProperties: false
    properties:
      fixed-point: {type: integer, minimum: 1}
      newton: {type: integer, minimum: 1}
    required: [fixed-point, newton]
  paper_method:
    type: object
    additionalProperties: false
    properties:
      variant: {enum: [nonuniform, uniform-travel, uniform-index]}
      boundary: {enum: [paper, natural, clamped, not-a-knot]}
      solver: {enum: [fixed-point, newton]}
    required: [variant, boundary, solver]
  interior:
    type: object
    additionalProperties: false
    properties:
      first: {type: integer, minimum: 0}
      last_from_end: {type: integer, minimum: 1}
    required: [first, last_from_end]
  peers:
    type: array
    uniqueItems: true
    items:
      enum: [scipy-rotationspline, scipy-slerp, squad, quat-cubic, rotvec-cubic-natural, rotvec-cubic-not-a-knot]
  convergence:
    type: object
    additionalProperties: false
    properties:
      geometry: {type: string, description: one of geometries (default paper_geometry)}
      n_points:
        type: array
        minItems: 3
        items: {type: integer, minimum: 5}
      samples: {type: integer, minimum: 10}
    required: [n_points, samples]
  robustness:
    type: object
    additionalProperties: false
    properties:
      steps_deg:
        type: array
        minItems: 1
        items: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 180}
      spacing_ratios:
        type: array
        minItems: 1
        items: {type: number, minimum: 1}
      n: {type: integer, minimum: 4}
      seeds:
        type: array
        minItems: 1
        items: {type: integer, minimum: 0}
    required: [steps_deg, spacing_ratios, n, seeds]
  benchmarks:
    type: object
    additionalProperties: false
    description: the opt-in timing run (`snakemake --cores 2 benchmarks`, tests/benchmarks)
    properties:
      max_time:
        type: number
        exclusiveMinimum: 0
        description: pytest-benchmark --benchmark-max-time per benchmark, s (its default 1.0)
      min_rounds:
        type: integer
        minimum: 1
        description: pytest-benchmark --benchmark-min-rounds (its default 5)
    required: [max_time, min_rounds]
  design:
    type: object
    additionalProperties: false
    description: look-up table design for a tolerance (quatspline.design)
    properties:
      tolerances:
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: number, exclusiveMinimum: 0}
      strategies:
        type: array
        minItems: 1
        uniqueItems: true
        items: {enum: [uniform, constant-angle, end-refined, equidistributed, adaptive]}
      boundaries:
        type: array
        minItems: 1
        uniqueItems: true
        items: {enum: [paper, natural, clamped, not-a-knot]}
      skip:
        type: array
        items:
          type: array
          minItems: 2
          maxItems: 2
          prefixItems:
            - {enum: [uniform, constant-angle, end-refined, equidistributed, adaptive]}
            - {enum: [paper, natural, clamped, not-a-knot]}
      figure_tol: {type: number, exclusiveMinimum: 0}
      max_n: {type: integer, minimum: 4}
      error_samples: {type: integer, minimum: 10}
    required: [tolerances, strategies, boundaries, skip, figure_tol, max_n, error_samples]
  maps:
    type: object
    additionalProperties: false
    description: >
      the 2-D study of steered corners (travel x rack maps): quatspline.QuaternionSurface
      against the interpolants simulators use, on the exact steered truth
    properties:
      geometries:
        type: array
        minItems: 1
        uniqueItems: true
        description: >
          geometries of the maps study, each a geometry file; those not in `geometries` are
          skipped (default: every one of `geometries`)
        items: {type: string, pattern: "^[A-Za-z0-9_-]+$"}
      travel_range:
        type: array
        minItems: 2
        maxItems: 2
        description: "[min, max] wheel travel of the maps, mm"
        items: {type: number}
      rack_range:
        type: array
        minItems: 2
        maxItems: 2
        description: "[min, max] rack travel of the maps, mm (every geometry must reach it)"
        items: {type: number}
      truth_grid:
        type: array
        minItems: 2
        maxItems: 2
        description: "[travel, rack] samples of the exact truth (uniform, ends included)"
        items: {type: integer, minimum: 5}
      grids:
        type: array
        minItems: 1
        uniqueItems: true
        description: "[travel points, rack points] of each map fitted"
        items:
          type: array
          minItems: 2
          maxItems: 2
          items: {type: integer, minimum: 2}
      placements:
        type: object
        additionalProperties: false
        description: >
          grid placement per axis: uniform, or (travel only) constant-angle, computed on the
          line rack = 0 so that the points form a tensor grid
        properties:
          travel: {enum: [uniform, constant-angle]}
          rack: {enum: [uniform]}
        required: [travel, rack]
      boundaries:
        type: array
        minItems: 1
        uniqueItems: true
        description: "[travel, rack] end-condition pairs of the surface"
        items:
          type: array
          minItems: 2
          maxItems: 2
          prefixItems:
            - {enum: [paper, natural, clamped, not-a-knot]}
            - {enum: [paper, natural, not-a-knot]}
      peers:
        type: array
        uniqueItems: true
        description: the peer interpolants compared on the same grids
        items: {enum: [bilinear-slerp, bicubic-quat, bicubic-rotvec, nested-rotationspline]}
      tolerances:
        type: array
        uniqueItems: true
        description: tolerances (rad) of the map design (quatspline.design.design_map)
        items: {type: number, exclusiveMinimum: 0}
    required: [travel_range, rack_range, truth_grid, grids, placements, boundaries, peers,
               tolerances]
  dynamics:
    type: object
    additionalProperties: false
    description: >
      what the table buys: a corner's dynamics (quatspline.dynamics) driven by the exact
      kinematics, by tables and Exudyn's full multibody corner
    properties:
      geometries:
        type: array
        uniqueItems: true
        description: >
          geometries of the dynamics study, each with a parameter file; those not in
          `geometries` are skipped (default: every one of `geometries` with a parameter file;
          [] = no dynamics study)
        items: {type: string, pattern: "^[A-Za-z0-9_-]+$"}
      parameter_dir:
        type: string
        description: folder of the corners' parameter files, {geometry}.yaml (quatspline.dynamics)
      roads:
        type: array
        minItems: 1
        uniqueItems: true
        description: road inputs (quatspline.dynamics.ROADS), one job per geometry and road
        items: {enum: [bump, sweep]}
      durations_s:
        type: object
        additionalProperties: false
        description: run length per road, s
        properties:
          bump: {type: number, exclusiveMinimum: 0}
          sweep: {type: number, exclusiveMinimum: 0}
      dt_s:
        type: object
        additionalProperties: false
        description: fixed RK4 step per road, s (every run is repeated at dt/2, the halving check)
        properties:
          bump: {type: number, exclusiveMinimum: 0}
          sweep: {type: number, exclusiveMinimum: 0}
      tables:
        type: array
        minItems: 1
        description: >
          the tables (kinematics table:NAME): the exact poses at constant-angle travels (n) or
          at a design study's table (strategy, boundary at design.figure_tol), fitted
        items:
          type: object
          additionalProperties: false
          properties:
            name: {type: string, pattern: "^[A-Za-z0-9_.-]+$"}
            points: {enum: [constant-angle, design]}
            n: {type: integer, minimum: 4}
            strategy: {enum: [uniform, constant-angle, end-refined, equidistributed, adaptive]}
            boundary: {enum: [paper, natural, clamped, not-a-knot]}
          required: [name, points, boundary]
      exudyn_arm_mass_ratios:
        type: array
        uniqueItems: true
        description: Exudyn's arm mass over the corner's mass per run ([] = no Exudyn run)
        items: {type: number, exclusiveMinimum: 0, maximum: 1}
      exudyn_dt_s:
        type: number
        exclusiveMinimum: 0
        description: Exudyn's generalized-alpha step, s (must divide every dt_s)
    required: [parameter_dir, roads, durations_s, dt_s, tables, exudyn_arm_mass_ratios,
               exudyn_dt_s]
  claims: {type: string}
  truth_check:
    type: object
    description: tolerances of the Exudyn cross-check of the truth (optional)
    additionalProperties: false
    properties:
      angle_tol_rad: {type: number, exclusiveMinimum: 0}
      wheel_center_tol_mm: {type: number, exclusiveMinimum: 0}
  tables:
    type: array
    description: users' look-up tables (see configs/config.yaml)
    items:
      type: object
      additionalProperties: false
      properties:
        name: {type: string, pattern: "^[A-Za-z0-9_-]+$"}
        csv: {type: string}
        truth: {type: string}
        options:
          type: object
          additionalProperties: false
          properties:
            time_column: {type: string}
            orientation: {enum: [quaternion, matrix, euler]}
            columns: {type: array, items: {type: string}}
            scalar_first: {type: boolean}
            euler: {type: string}
            degrees: {type: boolean}
      required: [name, csv]
required: [geometry_dir, geometries, travel_range, truth_samples, n_points,
           constant_angle_rtol, variants, boundaries, solvers, tol, max_iter, paper_method,
           interior, peers, convergence, robustness, claims]
