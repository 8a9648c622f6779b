"""The reproduction study: variants, errors, figures, claims, report, recordings.

Library code used by the Snakemake workflow (``workflow/scripts``); it does not
import Snakemake. Travel in mm, angles in rad (degrees only in figures/tables).
"""
