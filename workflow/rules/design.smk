# Look-up table design for a tolerance (quatspline.design): one job per geometry, then
# the two figures over all geometries. Config block `design:`.


rule design:
    input:
        geometry=lambda w: str(geometry_path(config, w.geometry)),
        code=step_code("design"),
    output:
        results=f"{RESULTS}/design/{{geometry}}.csv",
        tables=f"{RESULTS}/design/{{geometry}}_tables.csv",
        errors=f"{RESULTS}/design/{{geometry}}_errors.csv",
        # The rerun recording of the chosen points and their errors.
        recording=f"{RESULTS}/rerun/design/{{geometry}}.rrd",
    params:
        travel_range=config["travel_range"],
        design=config.get("design"),
    benchmark:
        bench("design", "geometry")
    log:
        f"{LOGS}/design/{{geometry}}.log",
    priority: 3  # the longest jobs first (and the dynamics study's tables): the run packs better
    resources:
        mem_mb=1000,
        runtime=10,
    script:
        "../scripts/design.py"


rule design_figures:
    input:
        results=[f"{RESULTS}/design/{g}.csv" for g in GEOMETRIES],
        errors=[f"{RESULTS}/design/{g}_errors.csv" for g in GEOMETRIES],
        tables=[f"{RESULTS}/design/{g}_tables.csv" for g in GEOMETRIES],
        code=step_code("design_figures"),
    output:
        points=study_report(f"{RESULTS}/figures/design_points_vs_tolerance.png", "Table design",
                            "points needed per tolerance",
                            "../report/design_points_vs_tolerance.rst"),
        points_extra=[f"{RESULTS}/figures/design_points_vs_tolerance.{e}" for e in ("pdf", "csv")],
        errors=study_report(f"{RESULTS}/figures/design_errors.png", "Table design",
                            "error along the travel of the chosen tables",
                            "../report/design_errors.rst"),
        errors_extra=[f"{RESULTS}/figures/design_errors.{e}" for e in ("pdf", "csv")],
    params:
        figure_tol=config.get("design", {}).get("figure_tol"),
        labels={g: geometry_label(config, g) for g in GEOMETRIES},
    benchmark:
        bench("design_figures")
    log:
        f"{LOGS}/design/figures.log",
    script:
        "../scripts/design_figures.py"
