"""A test medium shared by the lit-scene estimator tests: an emitting cube with a hot corner."""

import numpy as np

from flamespec.transport.grid import GridSpec
from flamespec.transport.medium import Medium, MediumTables

#: Emission coefficient of the hot voxels per unit weight [XYZ channel units].
J = np.array([1.0, 2.0, 3.0])
#: Side of the cube [m].
S = 0.1


def emitter_cube(kappa, shape=(6, 6, 6)):
    """A cube of side S, emission j = J, kappa constant, with a hot spot (temperature gradient) in one corner."""
    grid = GridSpec([-S / 2] * 3, [S / 2] * 3, shape)
    kap = np.full((1, 2, 3), kappa)
    tables = MediumTables([300.0, 2000.0], kap, np.array([[0.05 * J, J]]), ("x",), channel_kind="xyz")
    T = np.full(shape, 300.0)
    T[3:, 3:, 2:] = 2000.0
    return Medium(grid, T, np.ones(shape), tables)
