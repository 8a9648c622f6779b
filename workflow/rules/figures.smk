# Figures: one set per geometry, the paper geometry's copied to results/figures/.


rule geometry_figures:
    input:
        datapoints=lambda w: datapoints(w.geometry),
        errors=expand("results/fits/{{geometry}}/n{n}/errors.csv", n=NS),
        diagnostics=expand("results/fits/{{geometry}}/n{n}/diagnostics.csv", n=NS),
        summaries=expand("results/fits/{{geometry}}/n{n}/summary.csv", n=NS),
        code=lib("study/figures.py", "study/plotting.py", "study/*.mplstyle", "study/steps.py"),
    output:
        [f"results/figures/{{geometry}}/{f}.{e}" for f in FIGURES for e in FIGURE_FILES],
    params:
        samplings=SAMPLINGS,
        n_points=NS,
        paper_method=config["paper_method"],
        peers=config["peers"],
        peer_n=PEER_N,
        out_dir=lambda w: f"results/figures/{w.geometry}",
    log:
        "logs/figures/{geometry}.log",
    resources:
        mem_mb=1000,
        runtime=5,
    script:
        "../scripts/geometry_figures.py"


rule paper_figures:
    input:
        [f"results/figures/{PAPER_GEOMETRY}/{f}.{e}" for f in FIGURES for e in FIGURE_FILES],
    output:
        [
            report(
                f"results/figures/{f}.{e}",
                category="Figures",
                subcategory=PAPER_GEOMETRY,
                caption=f"../report/{f}.rst",
            )
            if e == "png"
            else f"results/figures/{f}.{e}"
            for f in FIGURES
            for e in FIGURE_FILES
        ],
    log:
        "logs/figures/paper_figures.log",
    shell:
        "for f in {input}; do cp -p $f results/figures/; done 2> {log}"


rule geometries_figure:
    input:
        errors=[f"results/fits/{g}/n{PEER_N}/errors.csv" for g in GEOMETRIES],
        summary="results/summary.csv",
        code=lib("study/figures.py", "study/plotting.py", "study/*.mplstyle"),
    output:
        report("results/figures/geometries.png", category="Figures",
               caption="../report/geometries.rst"),
        "results/figures/geometries.pdf",
        "results/figures/geometries.csv",
    params:
        geometries=GEOMETRIES,
        n=PEER_N,
        paper_method=config["paper_method"],
    log:
        "logs/figures/geometries.log",
    script:
        "../scripts/geometries_figure.py"
