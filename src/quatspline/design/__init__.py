"""Look-up table design for a tolerance: how many points, where, which end conditions.

>>> from quatspline.design import design_table
>>> table = design_table(source, (t0, t1), tol)  # doctest: +SKIP

``source(travel) -> Rotation`` is the exact orientation against travel (mm),
e.g. ``model.rotation`` for a suspension model. The result
is the smallest table (``n`` points, both range ends included) whose
:class:`~quatspline.QuaternionBSpline` stays within ``tol`` rad of the source
everywhere on the range, with the maximum error *certified* interval by
interval (:mod:`.certify`), not read off a fixed grid.

Modules: :mod:`.source` (validated source, end rates), :mod:`.placement`
(uniform, constant-angle, end-refined, equidistributed, python-adaptive
points), :mod:`.certify` (the located maximum error), :mod:`.search` (the
smallest ``n``, every candidate certified), :mod:`.table` (:class:`Designer`,
:func:`design_table`), :mod:`.map` (two-input maps: :func:`design_map`,
:class:`MapDesigner`, :func:`certify_map`). Conventions: travel in mm, angles in rad, rates in the
body frame (rad/mm), quaternions scalar-last ``(x, y, z, w)``.
"""

from quatspline.design.certify import Certificate, certify_max_error, error_along
from quatspline.design.map import (
    AUTO_MAP_PLACEMENTS,
    DesignMap,
    MapCandidate,
    MapCertificate,
    MapDesigner,
    certify_map,
    design_map,
)
from quatspline.design.search import ToleranceNotMet
from quatspline.design.source import Source
from quatspline.design.table import (
    AUTO_BOUNDARIES,
    AUTO_STRATEGIES,
    DEFAULT_MAX_N,
    STRATEGIES,
    Designer,
    DesignTable,
    design_table,
)

__all__ = [
    "AUTO_BOUNDARIES",
    "AUTO_MAP_PLACEMENTS",
    "AUTO_STRATEGIES",
    "DEFAULT_MAX_N",
    "STRATEGIES",
    "Certificate",
    "DesignMap",
    "DesignTable",
    "Designer",
    "MapCandidate",
    "MapCertificate",
    "MapDesigner",
    "Source",
    "ToleranceNotMet",
    "certify_map",
    "certify_max_error",
    "design_map",
    "design_table",
    "error_along",
]
