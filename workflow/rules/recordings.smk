# Rerun recordings: the linkage moving along travel, exact vs interpolated upright, theta_e.


rule recording:
    input:
        geometry=lambda w: str(geometry_path(config, w.geometry)),
        curve=case_table("curve"),
        errors=case_table("errors"),
        datapoints=lambda w: f"{RESULTS}/datapoints/{w.geometry}/{paper_sampling()}_n{w.n}.csv",
        code=step_code("recording"),
    output:
        f"{RESULTS}/rerun/{{geometry}}_n{{n}}.rrd",
    params:
        paper_method=config["paper_method"],
    benchmark:
        bench("recording", "geometry", "n")
    log:
        f"{LOGS}/rerun/{{geometry}}_n{{n}}.log",
    resources:
        mem_mb=1000,
        runtime=5,
    script:
        "../scripts/recording.py"


rule design_recording:
    input:
        tables=f"{RESULTS}/design/{{geometry}}_tables.csv",
        errors=f"{RESULTS}/design/{{geometry}}_errors.csv",
        code=step_code("design_recording"),
    output:
        f"{RESULTS}/rerun/design/{{geometry}}.rrd",
    benchmark:
        bench("design_recording", "geometry")
    log:
        f"{LOGS}/rerun/design_{{geometry}}.log",
    resources:
        mem_mb=1000,
        runtime=5,
    script:
        "../scripts/design_recording.py"
