"""A test medium shared by the lit-scene estimator tests: an emitting cube with a hot corner."""

import numpy as np

from flamespec.render.geometry import Scene, box_mesh, quad_mesh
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


def closed_room(albedo=0.5, shape=(4, 4, 4)):
    """A uniform, nearly transparent emitting cube of side S (power P = 4 pi J S^3) in a closed 2 m box of ``albedo``.

    Returns ``(medium, scene, expected)``: the flux the walls return with two bounces, a P (1 + a + a^2) per channel.
    """
    grid = GridSpec([-S / 2] * 3, [S / 2] * 3, shape)
    tables = MediumTables([250.0, 2500.0], np.full((1, 2, 3), 1e-6), np.tile(J, (1, 2, 1)), ("x",), channel_kind="xyz")
    med = Medium(grid, np.full(shape, 1000.0), np.ones(shape), tables)
    scene = Scene([box_mesh([2.0, 2.0, 2.0], albedo=albedo)], 3)
    return med, scene, albedo * 4 * np.pi * J * S ** 3 * sum(albedo ** k for k in range(3))


def assert_room_flux(tracer, scene, expected, n=20000, seed=3):
    """The walls' returned flux (area x pi x mean outgoing radiance at n uniform wall points) equals ``expected``
    within 4 standard errors, and the standard error is below 5 %."""
    rng = np.random.default_rng(seed)
    p, nrm, alb = scene.sample_points(n, rng)
    flux = scene.total_area * np.pi * tracer.surface_radiance(p, -nrm, alb, rng)
    mean, err = flux.mean(axis=0), flux.std(axis=0) / np.sqrt(n)
    assert np.all(np.abs(mean - expected) < 4 * err), (mean / expected, err / expected)
    assert np.all(err / expected < 0.05)


def floor_and_wall():
    """A floor 2 cm below the emitter cube and a wall 0.15 m beside it facing it (albedo 0.6), and four points on them.

    Returns ``(scene, points, normals, albedo)``: two points on the floor, two on the wall.
    """
    floor = quad_mesh([-1, -1, -S / 2 - 0.02], [2, 0, 0], [0, 2, 0], albedo=0.6)
    wall = quad_mesh([-1, 0.15, -S / 2 - 0.02], [2, 0, 0], [0, 0, 1.0], albedo=0.6)     # normal -y (toward the cube)
    wall = type(wall)(wall.vertices, wall.faces[:, ::-1], 0.6, wall.uv, None, None, None, "wall")
    z = -S / 2 - 0.02
    pts = np.array([[0.03, -0.05, z], [0.2, -0.1, z], [0.0, 0.15 - 1e-9, 0.0], [0.1, 0.15 - 1e-9, 0.2]])
    nrm = np.array([[0, 0, 1.0], [0, 0, 1.0], [0, -1.0, 0], [0, -1.0, 0]])
    return Scene([floor, wall], 3), pts, nrm, np.full((4, 3), 0.6)
