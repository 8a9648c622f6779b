"""Rerun recordings: a fit case's corner moving along travel, a table design, the time panel.

Written with rerun-sdk on an integer ``travel_um`` timeline; each carries its
blueprint. May import the library and :mod:`quatspline.study.studies`.
"""
