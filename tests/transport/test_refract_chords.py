"""Bent rays with ``chord_samples = k``: a velocity-Verlet chord of ``k h`` sampled at ``k`` pieces of ~ds.

Physical facts: a uniform index gives straight rays whose pieces are the straight march's segments (grad n = 0:
P' = P exactly, Born & Wolf sec. 3.2); the Verlet polygon of step ``k h`` converges to the ray at second order in
``k h`` (Verlet 1967); the batched walk (samples 8 at a time, a batch spanning chords) is the generic walk to
rounding; numba and numpy agree for every ``k``.
"""

import numpy as np
import pytest

from flamespec.errors import ValidationError
from flamespec.transport.grid import GridSpec
from flamespec.transport.march_numpy import march_numpy
from flamespec.transport.medium import Medium, MediumTables
from flamespec.transport.refractive import march_refractive, refractive_field


def _medium(shape=(6, 7, 8), seed=0, nC=2):
    rng = np.random.default_rng(seed)
    grid = GridSpec([-0.1, -0.1, 0.0], [0.1, 0.1, 0.2], shape)
    T = 300 + 1700 * rng.random(shape)
    kap = 2.0 + 3.0 * rng.random((1, 3, nC))
    em = kap * np.array([[[1.0], [20.0], [90.0]]])
    tables = MediumTables(np.array([250.0, 1000.0, 2500.0]), kap, em, ("x",),
                          channel_kind="xyz" if nC == 3 else "spectral")
    return Medium(grid, T, rng.random(shape), tables)


def _rays(n, seed=1):
    rng = np.random.default_rng(seed)
    o = np.column_stack([np.full(n, -0.5), rng.uniform(-0.12, 0.12, n), rng.uniform(-0.02, 0.22, n)])
    d = np.column_stack([np.ones(n), rng.uniform(-0.3, 0.3, n), rng.uniform(-0.3, 0.3, n)])
    return o, d / np.linalg.norm(d, axis=1, keepdims=True)


@pytest.mark.parametrize("k", [1, 3, 4, 8])
@pytest.mark.parametrize("backend", ["numpy", "numba"])
@pytest.mark.parametrize("nC", [2, 3])
def test_uniform_index_is_straight_and_matches_the_straight_march(k, backend, nC):
    """n uniform: D = 0, the chords are straight, and their pieces (k per chord, the last chord's cut at the face)
    are the straight march's segments: same radiance to rounding, exit direction = input direction."""
    if backend == "numba":
        pytest.importorskip("numba")
    med = _medium(nC=nC)
    o, d = _rays(300)
    u = np.random.default_rng(5).random(300)
    bg = [0.5, 0.25, 0.1][:nC]
    ref, Tref = march_numpy(med, o, d, offsets=u, background=bg, return_transmittance=True)
    L, T, xp, xd = march_refractive(med, np.full(med.grid.shape, 1.00027), o, d, offsets=u, background=bg,
                                    chord_samples=k, backend=backend)
    np.testing.assert_allclose(L, ref, rtol=1e-11, atol=1e-14)
    np.testing.assert_allclose(T, Tref, rtol=1e-11, atol=1e-14)
    np.testing.assert_allclose(xd, d, atol=1e-14)
    t0, t1 = med.grid.ray_box(o, d)
    hit = t1 > t0
    np.testing.assert_allclose(xp[hit], o[hit] + t1[hit, None] * d[hit], atol=1e-12)
    np.testing.assert_array_equal(xp[~hit], o[~hit])      # a ray that misses the box exits where it started


@pytest.mark.parametrize("k", [1, 2, 4, 5])
@pytest.mark.parametrize("t_min", [0.0, 0.3])
def test_numba_equals_numpy_for_every_chord(k, t_min):
    """Bent rays through a strongly graded index (visibly bent): the same pieces, chords and records in both back
    ends (batched walk without termination, generic walk with it)."""
    pytest.importorskip("numba")
    med = _medium(seed=2, nC=3)
    field = refractive_field(1.0 + 0.05 * np.random.default_rng(3).random(med.grid.shape), med.grid)
    o, d = _rays(200, seed=4)
    u = np.random.default_rng(6).random(200)
    kw = dict(offsets=u, chord_samples=k, t_min_transmittance=t_min, background=[1.0, 2.0, 3.0])
    a = march_refractive(med, field, o, d, backend="numpy", **kw)
    b = march_refractive(med, field, o, d, backend="numba", **kw)
    np.testing.assert_allclose(b[0], a[0], rtol=1e-12)
    np.testing.assert_allclose(b[1], a[1], rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(b[2], a[2], rtol=0, atol=1e-14)
    np.testing.assert_allclose(b[3], a[3], rtol=0, atol=1e-12)
    assert np.max(np.abs(b[3] - d)) > 1e-3


@pytest.mark.parametrize("nC", [3, 12])
def test_batched_walk_equals_generic_walk(nC):
    """Samples taken 8 at a time (batches spanning chords) or one at a time: the same radiance to rounding and the
    same exit records."""
    pytest.importorskip("numba")
    from flamespec.transport.refractive_numba import march_refractive_numba

    med = _medium(seed=7, nC=nC)
    field = refractive_field(1.0 + 0.05 * np.random.default_rng(8).random(med.grid.shape), med.grid)
    o, d = _rays(300, seed=9)
    u = np.random.default_rng(10).random(300)
    t0, t1 = med.grid.ray_box(o, d)
    ds = 0.5 * float(med.grid.spacing.min())
    for k in (1, 4):
        runs = [march_refractive_numba(med, field, o, d, t0, t1, u, ds, np.zeros(nC), 0.0, 10_000, chord_samples=k,
                                       batched=b) for b in (False, True)]
        np.testing.assert_allclose(runs[1][0], runs[0][0], rtol=1e-14, atol=1e-300)
        np.testing.assert_allclose(runs[1][1], runs[0][1], rtol=1e-14)
        np.testing.assert_array_equal(runs[1][2], runs[0][2])
        np.testing.assert_array_equal(runs[1][3], runs[0][3])


def test_chord_error_is_second_order_in_the_chord():
    """n = n0 + a y (D = a n y-hat is linear, so trilinear interpolation holds it exactly), rays leaving through the
    face x = 1: the exit point and direction of the chord-k march against the closed form converge as O((k h)^2)
    (velocity Verlet; the ray leaves with the P of the Verlet step cut at the face), for k = 1 ... 16."""
    a = 0.05
    grid = GridSpec([-1.0, -1.0, -0.1], [1.0, 1.0, 0.1], (4, 81, 3))
    y = grid.voxel_centres(1)
    n = np.broadcast_to(1.0 + a * y[None, :, None], grid.shape).copy()
    tables = MediumTables([250.0, 2500.0], np.zeros((1, 2, 1)), np.zeros((1, 2, 1)), ("none",))
    med = Medium(grid, np.full(grid.shape, 300.0), np.zeros((1,) + grid.shape), tables)
    field = refractive_field(n, grid)
    rng = np.random.default_rng(0)
    o = np.column_stack([np.full(20, -1.5), rng.uniform(-0.3, 0.3, 20), np.zeros(20)])
    d = np.column_stack([np.ones(20), rng.uniform(-0.2, 0.2, 20), np.zeros(20)])
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    # closed form in the parameter t (dt = ds/n; Sharma, Kumar & Ghatak 1982): x = x0 + n0 d_x t (D_x = 0), and
    # Y = y + 1/a obeys Y'' = a^2 Y: Y = Y0 cosh(a t) + (n0 d_y / a) sinh(a t), Y0 = n0 / a, n0 = n(entry)
    t0, _ = grid.ray_box(o, d)
    r0 = o + t0[:, None] * d
    n0 = 1.0 + a * r0[:, 1]
    t = (1.0 - r0[:, 0]) / (n0 * d[:, 0])
    y_exit = n0 / a * np.cosh(a * t) + n0 * d[:, 1] / a * np.sinh(a * t) - 1.0 / a
    P = np.column_stack([n0 * d[:, 0], n0 * np.sinh(a * t) + n0 * d[:, 1] * np.cosh(a * t)])
    dy_exit = P[:, 1] / np.linalg.norm(P, axis=1)
    err_p, err_d = [], []
    for k in (1, 2, 4, 8, 16):
        _, _, xp, xd = march_refractive(med, field, o, d, offsets=np.zeros(20), step_fraction=0.25, chord_samples=k,
                                        backend="numpy")
        np.testing.assert_allclose(xp[:, 0], 1.0, rtol=0, atol=1e-15)
        err_p.append(np.abs(xp[:, 1] - y_exit).max())
        err_d.append(np.abs(xd[:, 1] - dy_exit).max())
    for err in (np.array(err_p), np.array(err_d)):
        np.testing.assert_allclose(err[1:] / err[:-1], 4.0, rtol=0.15)
    assert err_p[0] < 1e-6 and err_d[0] < 1e-8     # the chord-1 march is close to the ray ...
    assert np.max(np.abs(dy_exit - d[:, 1])) > 0.05   # ... which is visibly bent


def test_chord_samples_must_be_a_positive_integer():
    med = _medium()
    o, d = _rays(4)
    for k in (0, -1, 2.5):
        with pytest.raises(ValidationError):
            march_refractive(med, np.full(med.grid.shape, 1.0003), o, d, chord_samples=k, backend="numpy")
