# Beyond the paper: convergence order, solver robustness, solver study, benchmarks (opt-in).


rule convergence:
    input:
        geometry=str(geometry_path(config, config["convergence"]["geometry"])),
        code=lib(*CORE, "study/convergence.py", "study/methods.py", "study/peers.py",
                 "study/errors.py", "suspension/*.py"),
    output:
        table="results/convergence.csv",
        orders="results/convergence_orders.csv",
        figure=report("results/figures/convergence.png", category="Figures",
                      caption="../report/convergence.rst"),
        extra=["results/figures/convergence.pdf", "results/figures/convergence.csv"],
    params:
        n_points=config["convergence"]["n_points"],
        travel_range=config["travel_range"],
        n_samples=config["convergence"]["samples"],
        interior=config["interior"],
    log:
        "logs/studies/convergence.log",
    resources:
        mem_mb=2000,
        runtime=10,
    script:
        "../scripts/convergence.py"


rule robustness:
    input:
        code=lib(*CORE, "study/robustness.py", "study/solver_study.py"),
    output:
        table="results/robustness.csv",
        figure=report("results/figures/robustness.png", category="Figures",
                      caption="../report/robustness.rst"),
        extra=["results/figures/robustness.pdf", "results/figures/robustness.csv"],
    params:
        **config["robustness"],
    log:
        "logs/studies/robustness.log",
    resources:
        mem_mb=2000,
        runtime=10,
    script:
        "../scripts/robustness.py"


rule solver_study:
    input:
        summary="results/summary.csv",
        diagnostics=[f"results/fits/{g}/n{n}/diagnostics.csv" for g in GEOMETRIES for n in NS],
        code=lib("study/solver_study.py"),
    output:
        report("results/solver_study.csv", category="Tables", caption="../report/solver_study.rst"),
    params:
        cases=[[g, n] for g in GEOMETRIES for n in NS],
    log:
        "logs/studies/solver_study.log",
    script:
        "../scripts/solver_study.py"


rule run_benchmarks:
    # Opt-in (`snakemake --cores 2 benchmarks`): timings are not reproducible.
    input:
        code=lib(*CORE),
        tests="tests/benchmarks",
    output:
        "results/benchmarks/benchmarks.json",
    log:
        "logs/studies/benchmarks.log",
    threads: 2  # the whole machine, so nothing else runs beside the timings
    resources:
        runtime=30,
    shell:
        "python -m pytest {input.tests} --benchmark-only -q -p no:cacheprovider "
        "--benchmark-json={output} > {log} 2>&1"


rule benchmarks:
    input:
        "results/benchmarks/benchmarks.json",
    output:
        table="results/benchmarks.csv",
        figure=multiext("results/figures/benchmarks", ".png", ".pdf", ".csv"),
    log:
        "logs/studies/benchmarks_table.log",
    script:
        "../scripts/benchmarks.py"
