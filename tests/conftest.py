import numpy as np
import pytest

import ancf


@pytest.fixture
def two_bricks():
    """The paper's two-brick bar: 2 x 0.2 x 0.2 m, 12 nodes, 144 DOF."""
    return ancf.Mesh.box((2.0, 0.2, 0.2), (2, 1, 1))


@pytest.fixture
def svk():
    return ancf.SaintVenantKirchhoff(1.2e6, 0.3, 1500.0)


@pytest.fixture
def rng():
    return np.random.default_rng(1234)
