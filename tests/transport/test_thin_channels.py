"""The many-channel loop's thin samples: where a bound of kappa over every channel makes each segment thin
(rte.is_thin with interp.mix_bound), the kernels take rte.segment_update_series (no exponential); results agree
with the numpy reference (numpy.exp) to rounding, on thin, thick and mixed media."""

import numpy as np
import pytest

from flamespec.transport import interp, rte
from flamespec.transport.grid import GridSpec
from flamespec.transport.march_numpy import march_numpy
from flamespec.transport.medium import Medium, MediumTables


def test_series_update_equals_the_exponential_update_on_thin_segments():
    rng = np.random.default_rng(0)
    tau = rng.random(100000) * rte.TAU_SERIES
    L, T, j, ds = rng.random(tau.size), rng.random(tau.size), rng.random(tau.size), 0.01
    a = rte.segment_update_series(L, T, tau / ds, j, ds)
    b = rte.segment_update(L, T, tau / ds, j, ds)
    for x, y in zip(a, b):
        assert np.max(np.abs(x - y) / np.abs(y)) < 4e-16


def test_mix_bound_bounds_every_interpolated_value():
    rng = np.random.default_rng(1)
    a, b, w, f = rng.random(1000), rng.random(1000), rng.random(1000), rng.random((50, 1))
    assert np.all(interp.mix(0.3, w, a, b, f) <= interp.mix_bound(0.3, w, a, b))
    assert rte.is_thin(1.0, rte.TAU_SERIES * 0.999) and not rte.is_thin(1.0, rte.TAU_SERIES)


@pytest.mark.parametrize("scale", [1e-3, 1.0, 300.0])
@pytest.mark.parametrize("n_absorbers", [1, 2])
def test_numba_channel_loop_agrees_with_numpy_on_thin_and_thick_media(scale, n_absorbers):
    pytest.importorskip("numba")
    from flamespec.transport.march_numba import march_numba

    rng = np.random.default_rng(2)
    shape = (10, 9, 11)
    g = GridSpec([-0.1, -0.1, 0.0], [0.1, 0.1, 0.2], shape)
    Tg = np.linspace(300.0, 2500.0, 17)
    nC = 12
    kap = scale * rng.random((n_absorbers, 17, nC))
    tab = MediumTables(Tg, kap, 5.0 * rng.random((n_absorbers, 17, nC)), [f"a{i}" for i in range(n_absorbers)])
    W = rng.random((n_absorbers, *shape)) * (rng.random((n_absorbers, *shape)) > 0.3)
    med = Medium(g, 300.0 + 2200.0 * rng.random(shape), W, tab)
    o = np.column_stack([rng.uniform(-0.08, 0.08, 400), rng.uniform(-0.08, 0.08, 400), np.full(400, -0.3)])
    d = rng.normal(size=(400, 3)) * 0.2 + [0.0, 0.0, 1.0]
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    u = rng.random(400)
    a = march_numba(med, o, d, offsets=u, t_min_transmittance=0.0, skip_empty=False)
    b = march_numpy(med, o, d, offsets=u)
    assert np.max(np.abs(a - b) / np.maximum(np.abs(b), 1e-300)) < 1e-13


def test_optical_form_and_node_weights_equal_the_reference_formulas():
    rng = np.random.default_rng(3)
    n = 100000
    tau = rng.random(n) * rte.TAU_SERIES
    L, T, j, ds = rng.random(n), rng.random(n), rng.random(n), 0.01
    a = rte.segment_update_optical(L, T, tau, j * ds)
    b = rte.segment_update(L, T, tau / ds, j, ds)
    for x, y in zip(a, b):
        assert np.max(np.abs(x - y) / np.abs(y)) < 1e-15
    w, f, ka, kb, acc = rng.random(n), rng.random(n), rng.random(n), rng.random(n), rng.random(n)
    g0, g1 = interp.node_weights(w, f, ds)
    ref = ds * interp.mix(0.0, w, ka, kb, f)
    assert np.max(np.abs(interp.node_pair(g0, g1, ka, kb) - ref) / ref) < 1e-15
    ref = acc * ds + ds * interp.mix(0.0, w, ka, kb, f)
    assert np.max(np.abs(interp.node_sum(acc * ds, g0, g1, ka, kb) - ref) / ref) < 1e-15
