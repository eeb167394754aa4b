"""A random test medium shared by the march tests: two absorbers, tables on 17 T nodes, random fields."""

import numpy as np

from flamespec.transport.grid import GridSpec
from flamespec.transport.medium import Medium, MediumTables


def random_medium(nC, shape=(9, 8, 10), seed=0):
    """Two absorbers with random kappa/emission tables over 300-2500 K and random T and weight fields."""
    rng = np.random.default_rng(seed)
    g = GridSpec([-0.1, -0.1, 0.0], [0.1, 0.1, 0.2], shape)
    Tg = np.linspace(300.0, 2500.0, 17)
    tab = MediumTables(Tg, 20.0 * rng.random((2, 17, nC)), 5.0 * rng.random((2, 17, nC)), ("a", "b"))
    return Medium(g, 300.0 + 2200.0 * rng.random(shape), rng.random((2, *shape)), tab)
