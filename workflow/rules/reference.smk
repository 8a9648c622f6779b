# Exact ground truth and look-up tables of each geometry, cross-checked against Exudyn.


rule reference:
    input:
        geometry=lambda w: str(geometry_path(config, w.geometry)),
        code=step_code("reference"),
    output:
        truth=f"{RESULTS}/truth/{{geometry}}.csv",
        truth_check=f"{RESULTS}/truth_check/{{geometry}}.csv",
        datapoints=[
            f"{RESULTS}/datapoints/{{geometry}}/{s}_n{n}.csv" for s in SAMPLINGS for n in NS
        ],
    params:
        travel_range=config["travel_range"],
        n_samples=config["truth_samples"],
        samplings=SAMPLINGS,
        n_points=NS,
        rtol=config["constant_angle_rtol"],
        truth_check_tol=config.get("truth_check", {}),
    priority: 5  # the truth every fit job reads: first
    benchmark:
        bench("reference", "geometry")
    log:
        f"{LOGS}/reference/{{geometry}}.log",
    resources:
        mem_mb=1000,
        runtime=5,
    script:
        "../scripts/reference.py"


rule truth_check:
    input:
        checks=[f"{RESULTS}/truth_check/{g}.csv" for g in GEOMETRIES],
        code=step_code("truth_check"),
    output:
        f"{RESULTS}/truth_check.csv",
    benchmark:
        bench("truth_check")
    log:
        f"{LOGS}/truth_check.log",
    script:
        "../scripts/truth_check.py"


localrules:
    truth_check,
