# Beyond the paper: convergence order, solver robustness, solver study, benchmarks (opt-in).


rule convergence:
    input:
        geometry=str(geometry_path(config, config["convergence"]["geometry"])),
        code=step_code("convergence"),
    output:
        table=f"{RESULTS}/convergence.csv",
        orders=f"{RESULTS}/convergence_orders.csv",
        figure=study_report(f"{RESULTS}/figures/convergence.png", "Convergence order",
                            "error vs n, every method", "../report/convergence.rst"),
        extra=[f"{RESULTS}/figures/convergence.pdf", f"{RESULTS}/figures/convergence.csv"],
    params:
        n_points=config["convergence"]["n_points"],
        travel_range=config["travel_range"],
        n_samples=config["convergence"]["samples"],
        interior=config["interior"],
    benchmark:
        bench("convergence")
    log:
        f"{LOGS}/studies/convergence.log",
    resources:
        mem_mb=2000,
        runtime=10,
    script:
        "../scripts/convergence.py"


rule robustness:
    input:
        code=step_code("robustness"),
    output:
        table=f"{RESULTS}/robustness.csv",
        figure=study_report(f"{RESULTS}/figures/robustness.png", "Solver robustness",
                            "where the solvers converge", "../report/robustness.rst"),
        extra=[f"{RESULTS}/figures/robustness.pdf", f"{RESULTS}/figures/robustness.csv"],
    params:
        **config["robustness"],
    benchmark:
        bench("robustness")
    log:
        f"{LOGS}/studies/robustness.log",
    priority: 3  # the longest single job: first, beside the design jobs
    resources:
        mem_mb=2000,
        runtime=10,
    script:
        "../scripts/robustness.py"


rule solver_study:
    input:
        summary=f"{RESULTS}/summary.csv",
        diagnostics=[f"{RESULTS}/fits/{g}/n{n}/diagnostics.csv" for g in GEOMETRIES for n in NS],
        code=step_code("solver_study"),
    output:
        f"{RESULTS}/solver_study.csv",
    params:
        cases=[[g, n] for g in GEOMETRIES for n in NS],
    benchmark:
        bench("solver_study")
    log:
        f"{LOGS}/studies/solver_study.log",
    script:
        "../scripts/solver_study.py"


rule run_benchmarks:
    # Opt-in (`snakemake --cores 2 benchmarks`): timings are not reproducible.
    input:
        code=lib("run_benchmarks", *CORE),
        tests=str(Path(workflow.basedir) / "tests" / "benchmarks"),
    output:
        f"{RESULTS}/benchmarks/benchmarks.json",
    benchmark:
        bench("run_benchmarks")
    log:
        f"{LOGS}/studies/benchmarks.log",
    params:
        max_time=config["benchmarks"]["max_time"],
        min_rounds=config["benchmarks"]["min_rounds"],
    threads: 2  # the whole machine, so nothing else runs beside the timings
    resources:
        runtime=30,
    # The suite times the default path (compiled where numba is installed) and its numpy
    # twins itself, whatever the pipeline's compiled_solves (QUATSPLINE_COMPILED of the jobs).
    shell:
        "QUATSPLINE_COMPILED=1 python -m pytest {input.tests} --benchmark-only -q "
        "-p no:cacheprovider "
        "--benchmark-max-time={params.max_time} --benchmark-min-rounds={params.min_rounds} "
        "--benchmark-json={output} > {log} 2>&1"


rule benchmarks:
    input:
        data=f"{RESULTS}/benchmarks/benchmarks.json",
        code=step_code("benchmarks"),
    output:
        table=f"{RESULTS}/benchmarks.csv",
        figure=multiext(f"{RESULTS}/figures/benchmarks", ".png", ".pdf", ".csv"),
    benchmark:
        bench("benchmarks")
    log:
        f"{LOGS}/studies/benchmarks_table.log",
    script:
        "../scripts/benchmarks.py"
