# Rerun recordings: the linkage moving along travel, exact vs interpolated upright, theta_e.


rule recording:
    input:
        geometry=lambda w: str(geometry_path(config, w.geometry)),
        curve=case_table("curve"),
        errors=case_table("errors"),
        datapoints=lambda w: f"results/datapoints/{w.geometry}/{paper_sampling()}_n{w.n}.csv",
        code=lib("study/recording.py", "suspension/*.py"),
    output:
        "results/rerun/{geometry}_n{n}.rrd",
    params:
        paper_method=config["paper_method"],
    log:
        "logs/rerun/{geometry}_n{n}.log",
    resources:
        mem_mb=1000,
        runtime=5,
    script:
        "../scripts/recording.py"
