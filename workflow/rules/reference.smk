# Exact ground truth and look-up tables of each geometry.


rule reference:
    input:
        geometry=lambda w: str(geometry_path(config, w.geometry)),
        code=lib("suspension/*.py", "study/steps.py", "study/plotting.py"),
    output:
        truth=f"{RESULTS}/truth/{{geometry}}.csv",
        datapoints=[
            f"{RESULTS}/datapoints/{{geometry}}/{s}_n{n}.csv" for s in SAMPLINGS for n in NS
        ],
    params:
        travel_range=config["travel_range"],
        n_samples=config["truth_samples"],
        samplings=SAMPLINGS,
        n_points=NS,
        rtol=config["constant_angle_rtol"],
    log:
        f"{LOGS}/reference/{{geometry}}.log",
    resources:
        mem_mb=1000,
        runtime=5,
    script:
        "../scripts/reference.py"
