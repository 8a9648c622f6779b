# Users' look-up tables (config key `tables`): the variants that apply to one set of points,
# figures, and the error check (estimated from the table; measured too with a truth).


rule user_table:
    input:
        table=lambda w: TABLES[w.table]["csv"],
        truth=lambda w: TABLES[w.table].get("truth") or [],
        code=step_code("user_table"),
    output:
        **{k: f"{RESULTS}/tables/{{table}}/{k}.csv" for k in TABLE_CASE_TABLES},
    params:
        entry=lambda w: TABLES[w.table],
        grid={
            "variants": config["variants"],
            "boundaries": config["boundaries"],
            "solvers": config["solvers"],
            "peers": config["peers"],
        },
        tol=config["tol"],
        max_iter=config["max_iter"],
        interior=config["interior"],
    wildcard_constraints:
        table=TABLE_NAMES,
    benchmark:
        bench("user_table", "table")
    log:
        f"{LOGS}/tables/{{table}}.log",
    resources:
        mem_mb=1000,
        runtime=5,
    script:
        "../scripts/user_table.py"


rule user_table_figures:
    input:
        table=lambda w: TABLES[w.table]["csv"],
        truth=lambda w: TABLES[w.table].get("truth") or [],
        diagnostics=f"{RESULTS}/tables/{{table}}/diagnostics.csv",
        code=step_code("user_table_figures"),
    output:
        [
            report(
                f"{RESULTS}/figures/tables/{{table}}/{f}.{e}",
                category="Your tables",
                subcategory="{table}",
                caption=f"../report/table_{f}.rst",
            )
            if e == "png"
            else f"{RESULTS}/figures/tables/{{table}}/{f}.{e}"
            for f in TABLE_FIGURES
            for e in FIGURE_FILES
        ],
    params:
        entry=lambda w: TABLES[w.table],
        boundaries=config["boundaries"],
        out_dir=lambda w: f"{RESULTS}/figures/tables/{w.table}",
    wildcard_constraints:
        table=TABLE_NAMES,
    benchmark:
        bench("user_table_figures", "table")
    log:
        f"{LOGS}/tables/{{table}}_figures.log",
    script:
        "../scripts/user_table_figures.py"


rule user_table_error_figures:
    input:
        table=lambda w: TABLES[w.table]["csv"],
        errors=f"{RESULTS}/tables/{{table}}/errors.csv",
        code=step_code("user_table_error_figures"),
    output:
        [f"{RESULTS}/figures/tables/{{table}}/{f}.{e}" for f in TABLE_ERROR_FIGURES
         for e in FIGURE_FILES],
    params:
        entry=lambda w: TABLES[w.table],
        paper_method=config["paper_method"],
        peers=config["peers"],
        out_dir=lambda w: f"{RESULTS}/figures/tables/{w.table}",
    wildcard_constraints:
        table=TRUTH_TABLE_NAMES,
    benchmark:
        bench("user_table_error_figures", "table")
    log:
        f"{LOGS}/tables/{{table}}_error_figures.log",
    script:
        "../scripts/user_table_error_figures.py"


rule user_tables_check:
    input:
        data=[f"{RESULTS}/tables/{t}/check.csv" for t in TABLES],
        code=step_code("user_tables_check"),
    output:
        report(f"{RESULTS}/tables.csv", category="Tables", caption="../report/tables.rst"),
    benchmark:
        bench("user_tables_check")
    log:
        f"{LOGS}/tables/check.log",
    script:
        "../scripts/user_tables_check.py"
