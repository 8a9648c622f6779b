from pathlib import Path

import pytest

from quatspline.suspension import DoubleWishbone, load_geometry

CONFIG_DIR = Path(__file__).resolve().parents[2] / "configs" / "suspension"
GEOMETRIES = ("hmmwv_front", "sedan", "generic")


@pytest.fixture(scope="session")
def geometries():
    return {name: load_geometry(CONFIG_DIR / f"{name}.yaml") for name in GEOMETRIES}


@pytest.fixture(scope="session")
def models(geometries):
    return {name: DoubleWishbone(g) for name, g in geometries.items()}


@pytest.fixture(scope="session")
def hmmwv(models):
    return models["hmmwv_front"]


@pytest.fixture(params=GEOMETRIES)
def model(request, models):
    return models[request.param]
