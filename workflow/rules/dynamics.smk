# What the table buys (config block `dynamics:`): per (geometry, road) the corner's dynamics
# with the exact kinematics, every table and Exudyn, side by side in one job (so that their
# wall times compare); then one summary, the report's table and the figures over all.


rule dynamics:
    input:
        parameters=f"{DYNAMICS_DIR}/{{geometry}}.yaml",
        geometry=lambda w: str(geometry_path(config, w.geometry)),
        # The design study's tables where a table takes a design's travels.
        design=lambda w: [f"{RESULTS}/design/{w.geometry}_tables.csv"] if DYNAMICS_DESIGN else [],
        code=step_code("dynamics"),
    output:
        series=f"{RESULTS}/dynamics/{{geometry}}/{{road}}.csv",
        summary=f"{RESULTS}/dynamics/{{geometry}}/{{road}}_summary.csv",
    params:
        dynamics=config.get("dynamics"),
        travel_range=config["travel_range"],
        rtol=config["constant_angle_rtol"],
    benchmark:
        bench("dynamics", "geometry", "road")
    log:
        f"{LOGS}/dynamics/{{geometry}}/{{road}}.log",
    resources:
        mem_mb=1000,
        runtime=10,
    script:
        "../scripts/dynamics.py"


rule dynamics_summary:
    input:
        summaries=[f"{RESULTS}/dynamics/{g}/{r}_summary.csv" for g, r in DYNAMICS_CASES],
        series=[f"{RESULTS}/dynamics/{g}/{r}.csv" for g, r in DYNAMICS_CASES],
        code=step_code("dynamics_summary"),
    output:
        summary=f"{RESULTS}/dynamics/summary.csv",
        speedup=f"{RESULTS}/dynamics/speedup.csv",
        cost=study_report(f"{RESULTS}/figures/dynamics/cost.png", "What the table buys",
                          "cost per simulated second and trajectory error",
                          "../report/dynamics/cost.rst"),
        response=[report(f"{RESULTS}/figures/dynamics/response_{g}_{r}.png", category="Studies",
                         subcategory="What the table buys", caption="../report/dynamics_response.rst",
                         labels={"figure": f"travel and spring force: {g}, {r}"})
                  for g, r in DYNAMICS_CASES],
        error=[report(f"{RESULTS}/figures/dynamics/error_{g}_{r}.png", category="Studies",
                      subcategory="What the table buys", caption="../report/dynamics_error.rst",
                      labels={"figure": f"trajectory error against exact: {g}, {r}"})
               for g, r in DYNAMICS_CASES],
        extra=[f"{RESULTS}/figures/dynamics/{k}.{e}" for k in DYNAMICS_FIGURES
               for e in ("pdf", "csv")],
    params:
        cases=DYNAMICS_CASES,
        figure_dir=lambda w, output: str(Path(output.cost).parent),
    benchmark:
        bench("dynamics_summary")
    log:
        f"{LOGS}/dynamics/summary.log",
    script:
        "../scripts/dynamics_summary.py"
