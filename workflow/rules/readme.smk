# The README's copies of the headline figure, the claims table and the corner drawing (`snakemake --cores 1 readme`,
# not part of `all`): docs/readme/ from the full grid's results/, and the table into README.md
# between its claims-table markers; and the figures the docs' pages show, into docs/figures/.
# The regression tests check that they match results/.
DOCS_FIGURES = [
    "boundary_conditions",
    "design_errors",
    "design_points_vs_tolerance",
    "map_convergence",
]


rule readme:
    input:
        claims="results/claims.csv",
        figure="results/figures/fig3_error.png",
        corner=f"results/figures/{PAPER_GEOMETRY}/corner.png",
        docs_figures=[f"results/figures/{f}.png" for f in DOCS_FIGURES],
        code=step_code("readme"),
    output:
        figure="docs/readme/fig3_error.png",
        claims="docs/readme/claims.md",
        corner="docs/readme/corner.png",
        # the figures the docs' pages show (docs/figures/)
        docs_figures=[f"docs/figures/{f}.png" for f in DOCS_FIGURES],
    benchmark:
        bench("readme")
    log:
        "logs/readme.log",
    script:
        "../scripts/readme.py"
