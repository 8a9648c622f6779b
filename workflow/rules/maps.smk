# Steered corners (config block `maps:`): per geometry the exact truth on the travel x rack
# grid and its Exudyn cross-check, per (geometry, grid) every method fitted and measured,
# then one summary over all.


rule map_reference:
    input:
        geometry=lambda w: str(geometry_path(config, w.geometry)),
        code=step_code("map_reference"),
    output:
        truth=f"{RESULTS}/maps/{{geometry}}/truth.csv",
        truth_check=f"{RESULTS}/maps/{{geometry}}/truth_check.csv",
    params:
        maps=config.get("maps"),
        truth_check_tol=config.get("truth_check", {}),
    priority: 4  # the truth every map fit reads
    benchmark:
        bench("map_reference", "geometry")
    log:
        f"{LOGS}/maps/{{geometry}}/reference.log",
    resources:
        mem_mb=1000,
        runtime=5,
    script:
        "../scripts/map_reference.py"


rule map_fit:
    input:
        geometry=lambda w: str(geometry_path(config, w.geometry)),
        truth=f"{RESULTS}/maps/{{geometry}}/truth.csv",
        code=step_code("map_fit"),
    output:
        **{name: f"{RESULTS}/maps/{{geometry}}/{{grid}}/{name}.csv" for name in MAP_TABLES},
    params:
        maps=config.get("maps"),
        grid=lambda w: [int(v) for v in w.grid.split("x")],
    benchmark:
        bench("map_fit", "geometry", "grid")
    log:
        f"{LOGS}/maps/{{geometry}}/{{grid}}.log",
    resources:
        mem_mb=1500,
        runtime=10,
    script:
        "../scripts/map_fit.py"


rule maps_summary:
    input:
        summaries=[f"{RESULTS}/maps/{g}/{grid}/summary.csv" for g in MAP_GEOMETRIES
                   for grid in MAP_GRIDS],
        code=step_code("maps_summary"),
    output:
        f"{RESULTS}/maps/summary.csv",
    benchmark:
        bench("maps_summary")
    log:
        f"{LOGS}/maps/summary.log",
    script:
        "../scripts/maps_summary.py"


localrules:
    maps_summary,
