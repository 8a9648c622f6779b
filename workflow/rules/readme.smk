# The README's copies of the headline figure, the claims table and the corner drawing (`snakemake --cores 1 readme`,
# not part of `all`): docs/readme/ from the full grid's results/, and the table into README.md
# between its claims-table markers. The regression tests check that they match results/.


rule readme:
    input:
        claims="results/claims.csv",
        figure="results/figures/fig3_error.png",
        corner=f"results/figures/{PAPER_GEOMETRY}/corner.png",
        code=step_code("readme"),
    output:
        figure="docs/readme/fig3_error.png",
        claims="docs/readme/claims.md",
        corner="docs/readme/corner.png",
    benchmark:
        bench("readme")
    log:
        "logs/readme.log",
    script:
        "../scripts/readme.py"
