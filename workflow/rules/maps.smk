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
        summary=f"{RESULTS}/maps/summary.csv",
        convergence=study_report(f"{RESULTS}/figures/map_convergence.png",
                                 "Steered corners (2-D maps)", "max error vs grid nodes",
                                 "../report/map_convergence.rst"),
        convergence_extra=[f"{RESULTS}/figures/map_convergence.{e}" for e in ("pdf", "csv")],
    benchmark:
        bench("maps_summary")
    log:
        f"{LOGS}/maps/summary.log",
    script:
        "../scripts/maps_summary.py"


rule map_figures:
    # The middle grid of the study: the heat maps of every method's error, the bump steer and
    # the recording.
    input:
        geometry=lambda w: str(geometry_path(config, w.geometry)),
        errors=f"{RESULTS}/maps/{{geometry}}/{MAP_FIGURE_GRID}/errors.csv",
        nodes=f"{RESULTS}/maps/{{geometry}}/{MAP_FIGURE_GRID}/nodes.csv",
        toe=f"{RESULTS}/maps/{{geometry}}/{MAP_FIGURE_GRID}/toe.csv",
        code=step_code("map_figures"),
    output:
        error=report(f"{RESULTS}/figures/maps/map_error_{{geometry}}.png",
                     category="Studies", subcategory="Steered corners (2-D maps)",
                     caption="../report/map_error.rst",
                     labels={"figure": "angle error over travel x rack: {geometry}"}),
        error_extra=[f"{RESULTS}/figures/maps/map_error_{{geometry}}.{e}" for e in ("pdf", "csv")],
        bump=report(f"{RESULTS}/figures/maps/bump_steer_{{geometry}}.png",
                    category="Studies", subcategory="Steered corners (2-D maps)",
                    caption="../report/bump_steer.rst",
                    labels={"figure": "bump steer: {geometry}"}),
        bump_extra=[f"{RESULTS}/figures/maps/bump_steer_{{geometry}}.{e}" for e in ("pdf", "csv")],
        # The corner along a path over the rectangle (rerun).
        recording=f"{RESULTS}/rerun/maps/{{geometry}}.rrd",
    params:
        label=lambda w: geometry_label(config, w.geometry),
        grid=MAP_FIGURE_GRID,
        maps=config.get("maps"),
    benchmark:
        bench("map_figures", "geometry")
    log:
        f"{LOGS}/maps/{{geometry}}/figures.log",
    script:
        "../scripts/map_figures.py"


localrules:
    maps_summary,


rule map_design:
    # Opt-in (maps.tolerances): a certified design costs tens of seconds per tolerance.
    input:
        geometry=lambda w: str(geometry_path(config, w.geometry)),
        code=step_code("map_design"),
    output:
        f"{RESULTS}/maps/{{geometry}}/design.csv",
    params:
        maps=config.get("maps"),
    benchmark:
        bench("map_design", "geometry")
    log:
        f"{LOGS}/maps/{{geometry}}/design.log",
    resources:
        mem_mb=2000,
        runtime=30,
    script:
        "../scripts/map_design.py"


rule map_design_figure:
    input:
        designs=[f"{RESULTS}/maps/{g}/design.csv" for g in MAP_GEOMETRIES],
        code=step_code("map_design_figure"),
    output:
        png=study_report(f"{RESULTS}/figures/map_design.png", "Steered corners (2-D maps)",
                         "grid nodes needed per tolerance", "../report/map_design.rst"),
        extra=[f"{RESULTS}/figures/map_design.{e}" for e in ("pdf", "csv")],
    benchmark:
        bench("map_design_figure")
    log:
        f"{LOGS}/maps/design_figure.log",
    script:
        "../scripts/map_design_figure.py"
