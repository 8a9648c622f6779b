"""The studies themselves: the numbers behind every table, figure and claim.

Fit cases of one (geometry, n) (``case``, ``variants``, ``methods``, ``peers``,
``error_measure``, ``wheel_centre``), the convergence, robustness and solver
studies, table designs, users' tables and the benchmark table. Each returns
or writes tables (pandas); a study that has a figure of its own draws it with
:mod:`quatspline.study.plotting`. May import the library and
:mod:`quatspline.study.plotting`, nothing else of the study.
"""
