# Rerun recordings: the linkage moving along travel, exact vs interpolated upright, theta_e.


rule recording:
    input:
        geometry=lambda w: str(geometry_path(config, w.geometry)),
        curve=case_table("curve"),
        errors=case_table("errors"),
        code=lib("study/recording.py", "suspension/*.py"),
    output:
        f"{RESULTS}/rerun/{{geometry}}_n{{n}}.rrd",
    log:
        f"{LOGS}/rerun/{{geometry}}_n{{n}}.log",
    resources:
        mem_mb=1000,
        runtime=5,
    script:
        "../scripts/recording.py"
