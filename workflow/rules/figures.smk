# Figures: one set per geometry, the paper geometry's copied to {RESULTS}/figures/.


rule geometry_figures:
    input:
        datapoints=lambda w: datapoints(w.geometry),
        errors=expand(f"{RESULTS}/fits/{{{{geometry}}}}/n{{n}}/errors.csv", n=NS),
        diagnostics=expand(f"{RESULTS}/fits/{{{{geometry}}}}/n{{n}}/diagnostics.csv", n=NS),
        summaries=expand(f"{RESULTS}/fits/{{{{geometry}}}}/n{{n}}/summary.csv", n=NS),
        code=lib("study/figures.py", "study/plotting.py", "study/*.mplstyle", "study/steps.py"),
    output:
        [f"{RESULTS}/figures/{{geometry}}/{f}.{e}" for f in FIGURES for e in FIGURE_FILES],
    params:
        samplings=SAMPLINGS,
        n_points=NS,
        paper_method=config["paper_method"],
        peers=config["peers"],
        peer_n=PEER_N,
        out_dir=lambda w: f"{RESULTS}/figures/{w.geometry}",
    log:
        f"{LOGS}/figures/{{geometry}}.log",
    resources:
        mem_mb=1000,
        runtime=5,
    script:
        "../scripts/geometry_figures.py"


rule paper_figures:
    input:
        [f"{RESULTS}/figures/{PAPER_GEOMETRY}/{f}.{e}" for f in FIGURES for e in FIGURE_FILES],
    output:
        [
            report(
                f"{RESULTS}/figures/{f}.{e}",
                category="Figures",
                subcategory=PAPER_GEOMETRY,
                caption=f"../report/{f}.rst",
            )
            if e == "png"
            else f"{RESULTS}/figures/{f}.{e}"
            for f in FIGURES
            for e in FIGURE_FILES
        ],
    params:
        out_dir=lambda w: f"{RESULTS}/figures",
    log:
        f"{LOGS}/figures/paper_figures.log",
    shell:
        "for f in {input}; do cp -p $f {params.out_dir}/; done 2> {log}"


rule geometries_figure:
    input:
        errors=[f"{RESULTS}/fits/{g}/n{PEER_N}/errors.csv" for g in GEOMETRIES],
        summary=f"{RESULTS}/summary.csv",
        code=lib("study/figures.py", "study/plotting.py", "study/*.mplstyle"),
    output:
        report(f"{RESULTS}/figures/geometries.png", category="Figures",
               caption="../report/geometries.rst"),
        f"{RESULTS}/figures/geometries.pdf",
        f"{RESULTS}/figures/geometries.csv",
    params:
        geometries=GEOMETRIES,
        n=PEER_N,
        paper_method=config["paper_method"],
    log:
        f"{LOGS}/figures/geometries.log",
    script:
        "../scripts/geometries_figure.py"
