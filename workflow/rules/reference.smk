# Exact ground truth and look-up tables of each geometry, cross-checked against Exudyn.


rule reference:
    input:
        geometry=lambda w: str(geometry_path(config, w.geometry)),
        code=lib("suspension/*.py", "engines/*.py", "study/steps.py", "study/plotting.py"),
    output:
        truth="results/truth/{geometry}.csv",
        truth_check="results/truth_check/{geometry}.csv",
        datapoints=[
            f"results/datapoints/{{geometry}}/{s}_n{n}.csv" for s in SAMPLINGS for n in NS
        ],
    params:
        travel_range=config["travel_range"],
        n_samples=config["truth_samples"],
        samplings=SAMPLINGS,
        n_points=NS,
        rtol=config["constant_angle_rtol"],
        truth_check_tol=config.get("truth_check", {}),
    log:
        "logs/reference/{geometry}.log",
    resources:
        mem_mb=1000,
        runtime=5,
    script:
        "../scripts/reference.py"


rule truth_check:
    input:
        checks=[f"results/truth_check/{g}.csv" for g in GEOMETRIES],
        code=lib("engines/truth_check.py", "study/steps.py"),
    output:
        "results/truth_check.csv",
    log:
        "logs/truth_check.log",
    script:
        "../scripts/truth_check.py"


localrules:
    truth_check,
