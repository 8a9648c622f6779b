# The environment, the claims' verdicts and results/report.md.


rule environment:
    output:
        "results/environment.json",
    log:
        "logs/environment.log",
    script:
        "../scripts/environment.py"


rule report:
    input:
        summary="results/summary.csv",
        claims=config["claims"],
        errors=[f"results/fits/{g}/n{n}/errors.csv" for g in GEOMETRIES for n in NS],
        datapoints=[
            f"results/datapoints/{g}/{paper_sampling()}_n{n}.csv" for g in GEOMETRIES for n in NS
        ],
        environment="results/environment.json",
        orders="results/convergence_orders.csv",
        robustness="results/robustness.csv",
        solver_study="results/solver_study.csv",
        truth_check="results/truth_check.csv",
        code=lib("study/claims.py", "study/report.py", "study/steps.py"),
    output:
        report=report("results/report.md", category="Tables", caption="../report/report.rst"),
        claims=report("results/claims.csv", category="Tables", caption="../report/claims.rst"),
    params:
        config=config,
        cases=[[g, n] for g in GEOMETRIES for n in NS],
    log:
        "logs/report.log",
    script:
        "../scripts/report.py"


localrules:
    summary,
    paper_figures,
    environment,
    solver_study,
