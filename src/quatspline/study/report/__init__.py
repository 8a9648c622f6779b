"""The report: the paper's claims with verdicts, ``report.md``, the HTML pages, the landing.

Reads the studies' results; may import :mod:`quatspline.study.studies` and
:mod:`quatspline.study.figures` (captions, names), never a script or a rule.
"""
