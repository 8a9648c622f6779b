# The environment, the claims' verdicts and results/report.md.


rule environment:
    output:
        f"{RESULTS}/environment.json",
    log:
        f"{LOGS}/environment.log",
    script:
        "../scripts/environment.py"


rule report:
    input:
        summary=f"{RESULTS}/summary.csv",
        claims=config["claims"],
        errors=[f"{RESULTS}/fits/{g}/n{n}/errors.csv" for g in GEOMETRIES for n in NS],
        datapoints=[
            f"{RESULTS}/datapoints/{g}/{paper_sampling()}_n{n}.csv" for g in GEOMETRIES for n in NS
        ],
        environment=f"{RESULTS}/environment.json",
        orders=f"{RESULTS}/convergence_orders.csv",
        robustness=f"{RESULTS}/robustness.csv",
        solver_study=f"{RESULTS}/solver_study.csv",
        tables=[f"{RESULTS}/tables.csv"] if TABLES else [],
        code=lib("study/claims.py", "study/report.py", "study/steps.py"),
    output:
        report=report(f"{RESULTS}/report.md", category="Tables", caption="../report/report.rst"),
        claims=report(f"{RESULTS}/claims.csv", category="Tables", caption="../report/claims.rst"),
    params:
        config=config,
        cases=[[g, n] for g in GEOMETRIES for n in NS],
    log:
        f"{LOGS}/report.log",
    script:
        "../scripts/report.py"


localrules:
    summary,
    paper_figures,
    environment,
    solver_study,
