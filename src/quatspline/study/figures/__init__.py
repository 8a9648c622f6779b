"""The study's figures from its tables: fit cases, designs, users' tables, corners.

Each function draws inside :func:`quatspline.study.plotting.style` and saves PNG,
PDF and the plotted data (CSV). May import :mod:`quatspline.study.studies` (for
names and constants) and the library.
"""
