"""The batched three-channel walk (flamespec.transport.walk_batch) against the numpy reference and the formulas
it is built from: same segments, same table interval, same thin/thick choice of P&P eq. 3, same stopping sample."""

import numpy as np
import pytest

from flamespec.transport import interp, rte
from flamespec.transport.grid import GridSpec
from flamespec.transport.march_numpy import march_numpy, prepare_march
from flamespec.transport.medium import Medium, MediumTables
from flamespec.transport.ray_order import locality_order

nbm = pytest.importorskip("flamespec.transport.march_numba")
from flamespec.transport.kernels import default_factory  # noqa: E402


def _medium(seed, n_absorbers, grid_kind, shape=(9, 8, 7), nT=17, kappa_scale=30.0, empty=2, n_channels=3):
    rng = np.random.default_rng(seed)
    if grid_kind == "uniform_T":
        Tg = np.linspace(300.0, 3000.0, nT)
    elif grid_kind == "uniform_inv_T":
        Tg = 1.0 / np.linspace(1.0 / 300.0, 1.0 / 3000.0, nT)
    else:
        Tg = np.sort(np.r_[300.0, rng.uniform(300.0, 3000.0, nT - 2), 3000.0])
    kap = rng.uniform(0.0, kappa_scale, (n_absorbers, nT, n_channels)) * (0.1 + rng.random(n_channels))
    em = rng.uniform(0.0, 5.0, (n_absorbers, nT, n_channels))
    tab = MediumTables(Tg, kap, em, [f"a{i}" for i in range(n_absorbers)], "xyz" if n_channels == 3 else "spectral")
    grid = GridSpec((-1.0, -1.0, -1.0), (1.0, 1.5, 1.0), shape)
    W = rng.uniform(0.0, 1.5, (n_absorbers, *shape))
    W[:, :, :, :empty] = 0.0   # empty space for the skipping
    return Medium(grid, rng.uniform(Tg[0], Tg[-1], shape), W, tab)


def _rays(seed, n=3000):
    rng = np.random.default_rng(seed)
    o = rng.uniform(-3.0, 3.0, (n, 3))
    d = rng.uniform(-0.5, 0.5, (n, 3)) - o
    d[: n // 10, rng.integers(0, 3)] = 0.0   # some rays parallel to a face
    return o, d / np.linalg.norm(d, axis=1, keepdims=True), rng.random(n)


@pytest.mark.parametrize("n_absorbers", [0, 1, 2, 3])
@pytest.mark.parametrize("grid_kind", ["uniform_T", "uniform_inv_T", "general"])
def test_batched_xyz_walk_agrees_with_numpy(n_absorbers, grid_kind):
    """Without termination the two back ends march the same segments with the same coefficients (general grids
    take the exact table search for every lane the O(1) guess misses)."""
    med = _medium(3 + n_absorbers, n_absorbers, grid_kind)
    o, d, u = _rays(7)
    ref, Tref = march_numpy(med, o, d, offsets=u, return_transmittance=True)
    fast, Tfast = nbm.march_numba(med, o, d, offsets=u, t_min_transmittance=0.0, return_transmittance=True)
    scale = max(np.abs(ref).max(), 1e-300)
    assert np.abs(fast - ref).max() <= 1e-13 * scale
    assert np.abs(Tfast - Tref).max() <= 1e-13


@pytest.mark.parametrize("t_min", [1e-2, 1e-4])
def test_batched_walk_stops_at_the_reference_sample(t_min):
    """With termination the numba walk stops at the very sample the numpy reference stops at (its transmittance
    and radiance agree to rounding), although it has already computed the rest of that batch."""
    med = _medium(11, 2, "uniform_inv_T", kappa_scale=300.0)
    o, d, u = _rays(12)
    ref, Tref = march_numpy(med, o, d, offsets=u, t_min_transmittance=t_min, return_transmittance=True)
    fast, Tfast = nbm.march_numba(med, o, d, offsets=u, t_min_transmittance=t_min, skip_empty=False,
                                  return_transmittance=True)
    stopped = Tref.max(axis=1) < t_min
    assert stopped.sum() > 100   # the test covers stopping rays
    assert np.abs(fast - ref).max() <= 1e-13 * np.abs(ref).max()
    assert np.abs(Tfast - Tref).max() <= 1e-13


def test_batched_walk_with_skipping_within_its_bound():
    """Empty-space skipping with thresholds > 0 in the batched walk stays within the stated bound
    (flamespec.transport.march_numba.skip_error_bound + termination_error_bound); exactly-empty skipping (the
    default thresholds 0) changes nothing."""
    med = _medium(5, 1, "uniform_T", shape=(9, 8, 14), empty=7).with_majorant(2)
    o, d, u = _rays(5)
    ref = march_numpy(med, o, d, offsets=u)
    exact = nbm.march_numba(med, o, d, offsets=u, t_min_transmittance=0.0)
    assert np.abs(exact - ref).max() <= 1e-13 * np.abs(ref).max()
    keps, jeps = 2.0, 1.0
    fast, skipped = nbm.march_numba(med, o, d, offsets=u, skip_kappa_eps=keps, skip_emission_eps=jeps,
                                    return_skipped=True)
    assert skipped.max() > 0.0
    bound = nbm.skip_error_bound(med, skipped, keps, jeps) + nbm.termination_error_bound(med, nbm.DEFAULT_T_MIN)
    assert np.all(np.abs(fast - ref) <= bound * (1 + 1e-9) + 1e-13 * np.abs(ref).max())


def test_thin_parts_are_the_choice_of_segment_update_thin():
    """thin_series / thin_parts, composited, give segment_update_thin exactly, below and above TAU_SERIES."""
    thin = default_factory().jit(rte.segment_update_thin)
    series = default_factory().jit(rte.thin_series)
    parts = default_factory().jit(rte.thin_parts)
    acc = default_factory().jit(rte.segment_accumulate)
    for kappa in np.r_[0.0, np.geomspace(1e-6, 50.0, 400)]:
        ds = 0.013
        tau = kappa * ds
        p, e = parts(tau, *series(tau))
        L, T = acc(0.3, 0.7, 2.5, ds, p, e)
        Lr, Tr = thin(0.3, 0.7, kappa, 2.5, ds)
        assert abs(L - Lr) <= 2e-16 * abs(Lr) and abs(T - Tr) <= 2e-16 * abs(Tr)
        assert abs(e - np.exp(-tau)) <= 4e-16 * np.exp(-tau)


@pytest.mark.parametrize("grid_kind", ["uniform_T", "uniform_inv_T", "general"])
def test_checked_table_interval_is_verified_or_flagged(grid_kind):
    """table_interval_checked returns table_interval's interval whenever it says so, and on uniform grids it
    always says so (the guess is off by at most one node)."""
    rng = np.random.default_rng(1)
    Tg = _medium(0, 1, grid_kind, nT=64).tables.temperature
    kind, origin, inv_step = interp.table_grid_map(Tg)
    inv_dt = interp.table_inverse_spacing(Tg)
    checked = default_factory().jit(interp.table_interval_checked)
    exact = default_factory().jit(interp.table_interval)
    Ts = np.r_[Tg, np.nextafter(Tg, 0.0)[1:], np.nextafter(Tg, np.inf)[:-1], rng.uniform(Tg[0], Tg[-1], 5000)]
    n_ok = 0
    for T in Ts:
        i, f, ok = checked(Tg, inv_dt, kind, origin, inv_step, T)
        i_ref, f_ref = exact(Tg, inv_dt, kind, origin, inv_step, T)
        assert 0 <= i <= Tg.size - 2
        if ok:
            n_ok += 1
            assert i == i_ref and f == f_ref
    if grid_kind != "general":
        assert n_ok == Ts.size


def test_compiled_box_intersection_is_the_numpy_one():
    """ray_box_numba gives grid.ray_box's entry and exit parameters bit for bit (hits, misses, rays parallel to
    a face, inside and outside its slab, origins on a face or inside the box) and locality_order's order."""
    grid = _medium(0, 1, "uniform_T").grid
    o, d, _ = _rays(3, n=nbm.LOCALITY_MIN_RAYS + 1000)
    o[::17] = 0.25 * o[::17] / 3.0                     # origins inside the box
    o[1::19, 0] = grid.bounds_min[0]                   # origins on a face
    d[2::23, 1] = 0.0
    o[2::46, 1] = 5.0                                  # parallel to the y faces and outside their slab
    t0, t1, order = nbm.ray_box_numba(grid, o, d)
    r0, r1 = grid.ray_box(o, d)
    assert np.array_equal(t0, r0) and np.array_equal(t1, r1)
    assert np.any(t1 > t0) and np.any(t1 <= t0)
    # and the walk's visiting order is locality_order's permutation
    assert np.array_equal(order, locality_order(o, d, r0, r1, grid.bounds_min, 1.0 / grid.spacing, grid.shape))
    assert nbm.ray_box_numba(grid, o[:100], d[:100])[2] is None    # few rays: the given order


@pytest.mark.parametrize("n_channels", [12, 80])
@pytest.mark.parametrize("n_absorbers, grid_kind", [(1, "uniform_inv_T"), (2, "general"), (3, "uniform_T"),
                                                    (9, "uniform_T")])
def test_batched_channel_walk_agrees_with_numpy(n_channels, n_absorbers, grid_kind):
    """Many channels in batches (at most MAX_LANE_ABSORBERS absorbers; 9 takes the generic walk): the numpy
    reference to rounding, thin and thick samples, with and without termination (same stopping sample)."""
    med = _medium(20 + n_absorbers, n_absorbers, grid_kind, n_channels=n_channels, kappa_scale=300.0)
    o, d, u = _rays(21, n=1500)
    for t_min in (0.0, 1e-3):
        ref, Tref = march_numpy(med, o, d, offsets=u, t_min_transmittance=t_min, return_transmittance=True)
        fast, Tfast = nbm.march_numba(med, o, d, offsets=u, t_min_transmittance=t_min, skip_empty=False,
                                      return_transmittance=True)
        if t_min:
            assert (Tref.max(axis=1) < t_min).sum() > 50
        assert np.abs(fast - ref).max() <= 1e-13 * np.abs(ref).max()
        assert np.abs(Tfast - Tref).max() <= 1e-13


def test_batched_and_generic_channel_walks_are_identical():
    """The batched channel walk runs the generic walk's channel loop with the same flags: bit for bit."""
    from flamespec.transport.walk_numba import walk_kernel

    med = _medium(31, 2, "uniform_inv_T", n_channels=16, kappa_scale=100.0)
    o, d, u = _rays(32, n=800)
    o2, d2, ds, u2, bg = prepare_march(med, o, d, 0.5, True, 0, u, None)
    t0, t1 = med.grid.ray_box(o2, d2)
    out = []
    for batched in (True, False):
        kern = walk_kernel("straight", "channels", False, batched=batched)
        L = np.zeros((o2.shape[0], 16))
        T = np.zeros((o2.shape[0], 16))
        kern(o2, d2, t0, t1, u2, float(ds), bg, nbm.medium_arguments(med), nbm._no_skip(),
             nbm.operation_arguments(16, t_min=1e-3), 32, np.arange(o2.shape[0]), L, T, np.zeros((o2.shape[0], 1)))
        out.append((L, T))
    assert np.array_equal(out[0][0], out[1][0]) and np.array_equal(out[0][1], out[1][1])


def test_short_series_is_phi_to_rounding():
    """Below TAU_SHORT the 4-term phi series equals phi to double rounding (P&P eq. 3's emission factor), and
    the short update equals the 8-term one to an ulp or so; the bound is where the dropped x^4/5! reaches half
    an ulp of 1."""
    assert rte.TAU_SHORT ** 4 / 120.0 == pytest.approx(2.0 ** -53, rel=1e-12)
    short = default_factory().jit(rte.phi_series_short)
    full = default_factory().jit(rte.phi_series)
    upd_s = default_factory().jit(rte.segment_update_short)
    upd = default_factory().jit(rte.segment_update_optical)
    for x in np.r_[0.0, np.geomspace(1e-12, rte.TAU_SHORT, 500)]:
        assert abs(short(x) - full(x)) <= 2.3e-16
        exact = -np.expm1(-x) / x if x > 0 else 1.0
        assert abs(short(x) - exact) <= 3.4e-16
        (L, T), (Lr, Tr) = upd_s(0.2, 0.9, x, 1.3), upd(0.2, 0.9, x, 1.3)
        assert abs(L - Lr) <= 4e-16 * Lr and abs(T - Tr) <= 2.3e-16 * Tr


@pytest.mark.parametrize("n_channels", [3, 16])
def test_radiance_without_transmittance_is_the_same(n_channels):
    """A march that keeps no transmittance (the batched walks' thread scratch row instead of the N x nC array)
    returns the very radiance of one that keeps it."""
    med = _medium(41, 2, "uniform_inv_T", n_channels=n_channels, kappa_scale=300.0)
    o, d, u = _rays(42, n=2000)
    L_only = nbm.march_numba(med, o, d, offsets=u, t_min_transmittance=1e-3)
    L, T = nbm.march_numba(med, o, d, offsets=u, t_min_transmittance=1e-3, return_transmittance=True)
    assert T.shape == L.shape and (T.max(axis=1) < 1e-3).sum() > 50
    assert np.array_equal(L_only, L)
