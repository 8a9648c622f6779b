# The environment, the config the results come from, the claims' verdicts and results/report.md.


rule config_record:
    output:
        f"{RESULTS}/config.yaml",
    params:
        config=config,
        overrides=CONFIG_OVERRIDES,
    benchmark:
        bench("config_record")
    log:
        f"{LOGS}/config.log",
    script:
        "../scripts/config_record.py"


rule environment:
    output:
        f"{RESULTS}/environment.json",
    benchmark:
        bench("environment")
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
        truth_check=f"{RESULTS}/truth_check.csv",
        design=[f"{RESULTS}/design/{g}.csv" for g in GEOMETRIES] if config.get("design") else [],
        tables=[f"{RESULTS}/tables.csv"] if TABLES else [],
        maps=[f"{RESULTS}/maps/summary.csv"] if MAP_GEOMETRIES else [],
        dynamics=[f"{RESULTS}/dynamics/summary.csv"] if DYNAMICS_CASES else [],
        code=step_code("report"),
    output:
        report=report(f"{RESULTS}/report.md", category="Tables", caption="../report/report.rst",
                      labels={"table": "The reproduction report (markdown, download)"}),
        claims=f"{RESULTS}/claims.csv",
    params:
        config=config,
        overrides=CONFIG_OVERRIDES,
        cases=[[g, n] for g in GEOMETRIES for n in NS],
    benchmark:
        bench("report")
    log:
        f"{LOGS}/report.log",
    script:
        "../scripts/report.py"


localrules:
    config_record,
    rule_costs,
    report_tables,
    report_landing,
    summary,
    paper_figures,
    environment,
    solver_study,


rule rule_costs:
    input:
        done=costed_outputs(),
        code=step_code("rule_costs"),
    output:
        RULE_COSTS,
    params:
        bench_dir=lambda w, output: str(Path(output[0]).parent / "rules"),
        exclude=REPORT_RULES,
        jobs=lambda w: costed_jobs(),  # after parsing: every rule is defined
    log:
        f"{LOGS}/report/rule_costs.log",
    script:
        "../scripts/rule_costs.py"


rule report_tables:
    # The tables as HTML pages: the report shows HTML inline, CSV only as a download.
    input:
        tables=[f"{RESULTS}/{t}.csv" for t in REPORT_TABLES],
        code=step_code("report_tables"),
    output:
        [
            report(f"{RESULTS}/report/tables/{t}.html", category="Tables",
                   labels={"table": title})
            for t, title in REPORT_TABLES.items()
        ],
    params:
        titles=list(REPORT_TABLES.values()),
        intros=[table_intro(t) for t in REPORT_TABLES],
    benchmark:
        bench("report_tables")
    log:
        f"{LOGS}/report/tables.log",
    script:
        "../scripts/report_tables.py"


rule report_landing:
    # The generated part of the report's landing page (workflow/report/workflow.rst).
    input:
        claims=f"{RESULTS}/claims.csv",
        figures=[f"{RESULTS}/figures/{f}.png" for f in HEADLINE_FIGURES
                 if f != "peers" or config["peers"]],
        captions=[f"{workflow.basedir}/workflow/report/{f}.rst" for f in HEADLINE_FIGURES
                  if f != "peers" or config["peers"]],
        costs=RULE_COSTS,
        code=step_code("report_landing"),
    output:
        f"{RESULTS}/report/landing.rst",
    params:
        config=config,
        overrides=CONFIG_OVERRIDES,
    benchmark:
        bench("report_landing")
    log:
        f"{LOGS}/report/landing.log",
    script:
        "../scripts/report_landing.py"
