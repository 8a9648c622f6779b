from pathlib import Path

import pytest

from quatspline.suspension import DoubleWishbone, load_geometry

REPO = Path(__file__).resolve().parents[2]


def model_of(name):
    return DoubleWishbone(load_geometry(REPO / "configs" / "suspension" / f"{name}.yaml"))


@pytest.fixture(scope="session")
def hmmwv():
    return model_of("hmmwv_front")


@pytest.fixture(scope="session")
def designer(hmmwv):
    from quatspline.design import Designer

    return Designer(lambda t: hmmwv.pose(t).rotation, (-80.0, 80.0), rate=hmmwv.angular_velocity)
