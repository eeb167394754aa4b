"""Bent rays through a graded refractive index (ray equation d/ds(n dr/ds) = grad n; Born & Wolf sec. 3.2)."""

import numpy as np
import pytest

from flamespec.errors import ValidationError
from flamespec.optics.refractive_index import refractive_index_grid
from flamespec.transport.grid import GridSpec
from flamespec.transport.medium import Medium, MediumTables
from flamespec.transport.refractive import (
    integrate_ray,
    interpolate_force,
    march_refractive,
    refractive_field,
    refractive_index_gradient,
)


def _linear_field(a=0.05, n0=1.0, shape=(4, 81, 3)):
    grid = GridSpec([-1.0, -1.0, -0.1], [1.0, 1.0, 0.1], shape)
    y = grid.voxel_centres(1)
    n = np.broadcast_to(n0 + a * y[None, :, None], shape).copy()
    return grid, refractive_field(n, grid)


def _analytic(a, n0, r0, d0, t):
    """Closed form for n = n0 + a y in the parameter t (dt = ds/n): y'' = a n = a^2 (y + n0/a), x'' = z'' = 0.

    Y = y + n0/a obeys Y(t) = Y0 cosh(a t) + (Y0'/a) sinh(a t), Y0 = n(y0)/a, Y0' = n(y0) d_y; x = x0 + n(y0) d_x t.
    (Sharma, Kumar & Ghatak 1982, Appl. Opt. 21, 984, the t-parametrised ray equation.)
    """
    nn = n0 + a * r0[1]
    Y0 = nn / a
    Y = Y0 * np.cosh(a * t) + nn * d0[1] / a * np.sinh(a * t)
    return np.stack([r0[0] + nn * d0[0] * t, Y - n0 / a, r0[2] + nn * d0[2] * t], axis=-1)


def test_linear_gradient_force_is_exact():
    """Central/one-sided 2nd-order differences are exact for a linear n; D = n grad n is linear in y, so its
    trilinear interpolation is exact too."""
    a, n0 = 0.05, 1.0
    grid, f = _linear_field(a, n0)
    pts = np.array([[0.1, -0.3, 0.0], [-0.5, 0.7, 0.01]])
    np.testing.assert_allclose(interpolate_force(f, pts)[:, 1], a * (n0 + a * pts[:, 1]), rtol=1e-12)
    np.testing.assert_allclose(interpolate_force(f, pts)[:, [0, 2]], 0.0, atol=0)


def test_linear_gradient_matches_analytic_path_and_second_order():
    a, n0 = 0.05, 1.0
    grid, f = _linear_field(a, n0)
    r0 = np.array([-0.8, -0.2, 0.0])
    d0 = np.array([1.0, 0.3, 0.0])
    d0 /= np.linalg.norm(d0)
    t_end = 1.4
    errs = []
    for m in (14, 28, 56, 112):
        h = t_end / m
        pos, P = integrate_ray(f, r0[None], d0[None], h, m)
        exact = _analytic(a, n0, r0, d0, h * np.arange(m + 1))
        errs.append(np.max(np.linalg.norm(pos[:, 0] - exact, axis=1)))
        # translation invariance along x: P_x = n dx/ds is conserved exactly (D_x = 0)
        assert P[0, 0] == pytest.approx((n0 + a * r0[1]) * d0[0], rel=1e-14)
    errs = np.array(errs)
    # small steps: position error below 1e-4 relative to the path length
    assert errs[-1] / t_end < 1e-4
    # second order: halving the step divides the error by ~4
    ratios = errs[:-1] / errs[1:]
    np.testing.assert_allclose(ratios, 4.0, rtol=0.05)
    # and the bending is real (the straight line is far off): deflection ~ a L^2 / 2
    straight = r0 + (n0 + a * r0[1]) * d0 * t_end
    assert np.linalg.norm(_analytic(a, n0, r0, d0, t_end) - straight) > 100 * errs[-1]


def test_uniform_index_gives_straight_rays():
    grid = GridSpec([0, 0, 0], [1, 1, 1], (5, 5, 5))
    f = refractive_field(np.full((5, 5, 5), 1.0003), grid)
    assert np.all(f.force == 0.0)
    d = np.array([[0.6, 0.8, 0.0]])
    pos, P = integrate_ray(f, [[0.1, 0.1, 0.5]], d, 0.01, 50)
    np.testing.assert_array_equal(P, 1.0003 * d)   # direction never changes
    t = 0.01 * 1.0003 * np.arange(51)
    np.testing.assert_allclose(pos[:, 0], np.array([0.1, 0.1, 0.5]) + t[:, None] * d[0], atol=1e-14)


def _medium(shape=(6, 7, 8), seed=0):
    rng = np.random.default_rng(seed)
    grid = GridSpec([-0.1, -0.1, 0.0], [0.1, 0.1, 0.2], shape)
    T = 300 + 1700 * rng.random(shape)
    Tg = np.array([250.0, 1000.0, 2500.0])
    kap = np.array([[[1.0, 2.0], [3.0, 1.0], [5.0, 4.0]]])
    em = kap * np.array([[[1.0], [20.0], [90.0]]])
    tables = MediumTables(Tg, kap, em, ("x",), channel_kind="spectral")
    return Medium(grid, T, rng.random(shape), tables), T


def test_hot_core_bends_rays_towards_cold_air():
    """A hot (low-n) column: a ray passing beside it bends away from it, towards the denser air."""
    grid = GridSpec([-0.1, -0.1, -0.1], [0.1, 0.1, 0.1], (40, 40, 4))
    x, y = grid.voxel_centres(0), grid.voxel_centres(1)
    T = 300 + 1700 * np.exp(-(x[:, None, None] ** 2 + y[None, :, None] ** 2) / 0.03 ** 2) * np.ones((1, 1, 4))
    n = refractive_index_grid(T, 101325.0, exaggerate=100.0)
    tables = MediumTables([250.0, 2500.0], np.zeros((1, 2, 1)), np.zeros((1, 2, 1)), ("none",))
    med = Medium(grid, T, np.zeros((1, 40, 40, 4)), tables)
    o = np.array([[-0.5, 0.03, 0.0]])
    d = np.array([[1.0, 0.0, 0.0]])
    _, _, xp, xd = march_refractive(med, n, o, d, jitter=False, step_fraction=0.25)
    assert xd[0, 1] > 1e-4          # deflected towards +y, away from the hot core at y = 0
    assert xp[0, 0] == pytest.approx(0.1)


def test_refractive_index_grid_gladstone_dale_and_exaggeration():
    """n - 1 scales as p/T (Gladstone & Dale 1863) above Ciddor's range; exaggerate multiplies n - 1."""
    T = np.full((2, 2, 2), 1000.0)
    T[0] = 2000.0
    n = refractive_index_grid(T, 101325.0)
    assert (n[1, 0, 0] - 1) / (n[0, 0, 0] - 1) == pytest.approx(2.0, rel=1e-9)
    n10 = refractive_index_grid(T, 101325.0, exaggerate=10.0)
    np.testing.assert_allclose(n10 - 1, 10 * (n - 1), rtol=1e-12)
    # air at 373.15 K (Ciddor range end), about 2.1e-4 at 550 nm: 1000 K is 373.15/1000 of it
    assert 0.5e-4 < n[1, 0, 0] - 1 < 1.0e-4


def test_gradient_exact_for_quadratic():
    """The 2nd-order stencils (central inside, one-sided at faces) are exact for quadratics (Fornberg 1988)."""
    grid = GridSpec([0, 0, 0], [1, 2, 3], (5, 6, 7))
    x, y, z = (grid.voxel_centres(i) for i in range(3))
    X, Y, Z = np.meshgrid(x, y, z, indexing="ij")
    n = 1 + 0.01 * X ** 2 + 0.02 * Y * Z
    g = refractive_index_gradient(n, grid)
    np.testing.assert_allclose(g[..., 0], 0.02 * X, atol=1e-13)
    np.testing.assert_allclose(g[..., 1], 0.02 * Z, atol=1e-13)
    np.testing.assert_allclose(g[..., 2], 0.02 * Y, atol=1e-13)


def test_errors():
    grid = GridSpec([0, 0, 0], [1, 1, 1], (2, 2, 2))
    with pytest.raises(ValidationError):
        refractive_index_gradient(np.ones((3, 3, 3)), grid)
    with pytest.raises(ValidationError):
        refractive_index_grid(np.ones((2, 2, 2)) * 300.0)     # no pressure
    with pytest.raises(ValidationError):
        refractive_index_grid(np.zeros((2, 2, 2)), 1e5)
