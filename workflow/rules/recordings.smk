# Rerun recordings: the linkage moving along travel, exact vs interpolated upright, theta_e;
# one job per geometry writes the recording of every n (the exact linkage computed once).


rule recording:
    input:
        geometry=lambda w: str(geometry_path(config, w.geometry)),
        curves=expand(case_table("curve"), n=NS, allow_missing=True),
        errors=expand(case_table("errors"), n=NS, allow_missing=True),
        datapoints=lambda w: [
            f"{RESULTS}/datapoints/{w.geometry}/{paper_sampling()}_n{n}.csv" for n in NS
        ],
        code=step_code("recording"),
    output:
        expand(f"{RESULTS}/rerun/{{geometry}}_n{{n}}.rrd", n=NS, allow_missing=True),
    params:
        n_points=NS,
        paper_method=config["paper_method"],
    benchmark:
        bench("recording", "geometry")
    log:
        f"{LOGS}/rerun/{{geometry}}.log",
    resources:
        mem_mb=1000,
        runtime=5,
    script:
        "../scripts/recording.py"
