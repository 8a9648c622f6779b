# Figures: one set per geometry, the paper geometry's copied to {RESULTS}/figures/.


rule geometry_figures:
    input:
        datapoints=lambda w: datapoints(w.geometry),
        errors=expand(f"{RESULTS}/fits/{{{{geometry}}}}/n{{n}}/errors.csv", n=NS),
        diagnostics=expand(f"{RESULTS}/fits/{{{{geometry}}}}/n{{n}}/diagnostics.csv", n=NS),
        summaries=expand(f"{RESULTS}/fits/{{{{geometry}}}}/n{{n}}/summary.csv", n=NS),
        geometry=lambda w: str(geometry_path(config, w.geometry)),
        code=step_code("geometry_figures"),
    output:
        figures=[
            figure_report(p, f) if e == "png" else p
            for f in FIGURES
            for e in FIGURE_FILES
            for p in [f"{RESULTS}/figures/{{geometry}}/{f}.{e}"]
        ],
        # The hardpoints of the geometry file, labelled.
        corner=figure_report(f"{RESULTS}/figures/{{geometry}}/corner.png", "corner"),
        corner_files=[f"{RESULTS}/figures/{{geometry}}/corner.{e}" for e in ("pdf", "csv")],
    params:
        label=lambda w: geometry_label(config, w.geometry),
        samplings=SAMPLINGS,
        n_points=NS,
        paper_method=config["paper_method"],
        peers=config["peers"],
        peer_n=PEER_N,
        out_dir=lambda w: f"{RESULTS}/figures/{w.geometry}",
    benchmark:
        bench("geometry_figures", "geometry")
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
        # In the report under the paper geometry's category and on the landing page.
        [f"{RESULTS}/figures/{f}.{e}" for f in FIGURES for e in FIGURE_FILES],
    params:
        out_dir=lambda w, output: str(Path(output[0]).parent),
    benchmark:
        bench("paper_figures")
    log:
        f"{LOGS}/figures/paper_figures.log",
    shell:
        "for f in {input}; do cp -p $f {params.out_dir}/; done 2> {log}"


rule geometries_figure:
    input:
        errors=[f"{RESULTS}/fits/{g}/n{PEER_N}/errors.csv" for g in GEOMETRIES],
        summary=f"{RESULTS}/summary.csv",
        code=step_code("geometries_figure"),
    output:
        study_report(f"{RESULTS}/figures/geometries.png", "Across geometries",
                     "the paper's method on every geometry", "../report/geometries.rst"),
        f"{RESULTS}/figures/geometries.pdf",
        f"{RESULTS}/figures/geometries.csv",
    params:
        geometries=GEOMETRIES,
        n=PEER_N,
        paper_method=config["paper_method"],
        labels={g: geometry_label(config, g) for g in GEOMETRIES},
        first=PAPER_GEOMETRY,
    benchmark:
        bench("geometries_figure")
    log:
        f"{LOGS}/figures/geometries.log",
    script:
        "../scripts/geometries_figure.py"
