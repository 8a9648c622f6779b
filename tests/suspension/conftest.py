from pathlib import Path

import pytest

from quatspline.suspension import DoubleWishbone, load_geometry, load_model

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


# Every mechanism: the double wishbones and the MacPherson strut (model_for picks the class).
ALL_GEOMETRIES = (*GEOMETRIES, "bmw_e90_front")


@pytest.fixture(scope="session")
def all_models():
    return {name: load_model(CONFIG_DIR / f"{name}.yaml") for name in ALL_GEOMETRIES}


@pytest.fixture(params=ALL_GEOMETRIES)
def any_model(request, all_models):
    return all_models[request.param]


@pytest.fixture(scope="session")
def strut(all_models):
    return all_models["bmw_e90_front"]
