# Every variant of the grid for every n of one geometry: one job (one interpreter start).


rule fit_case:
    input:
        truth=f"{RESULTS}/truth/{{geometry}}.csv",
        datapoints=lambda w: datapoints(w.geometry),
        code=step_code("fit_case"),
    output:
        **{name: expand(case_table(name), n=NS, allow_missing=True) for name in CASE_TABLES},
    params:
        samplings=SAMPLINGS,
        n_points=NS,
        grid={
            "variants": config["variants"],
            "boundaries": config["boundaries"],
            "solvers": config["solvers"],
            "peers": config["peers"],
        },
        tol=config["tol"],
        max_iter=config["max_iter"],
        interior=config["interior"],
        paper_method=config["paper_method"],
    benchmark:
        bench("fit_case", "geometry")
    log:
        f"{LOGS}/fit_case/{{geometry}}.log",
    resources:
        mem_mb=1000,
        runtime=10,
    script:
        "../scripts/fit_case.py"


rule summary:
    input:
        data=[f"{RESULTS}/fits/{g}/n{n}/summary.csv" for g in GEOMETRIES for n in NS],
        code=step_code("summary"),
    output:
        f"{RESULTS}/summary.csv",
    benchmark:
        bench("summary")
    log:
        f"{LOGS}/summary.log",
    script:
        "../scripts/summary.py"
