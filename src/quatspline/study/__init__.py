"""The reproduction study: the studies, their figures, recordings and report.

* :mod:`~quatspline.study.studies`: what is measured (fit cases, variants, peers,
  convergence, robustness, solvers, designs, user tables, benchmarks);
* :mod:`~quatspline.study.figures`, :mod:`~quatspline.study.recordings`,
  :mod:`~quatspline.study.report`: what is shown (figures, rerun recordings,
  claims, Markdown and HTML report);
* :mod:`~quatspline.study.steps`: the one door of ``workflow/scripts`` (functions of
  paths and values); :mod:`~quatspline.study.config` and
  :mod:`~quatspline.study.regression` check the config and compare outputs with baselines;
  :mod:`~quatspline.study.plotting`: the shared style and deterministic writing.

Library code (no Snakemake import); may import every library package.
Travel in mm, angles in rad (degrees only in figures and tables).
"""
