"""The walk's ray order (flamespec.transport.ray_order): a permutation that groups rays by entry voxel in the
fields' memory order, and -- each ray being marched alone -- results bit-identical to the given order."""

import numpy as np
import pytest

pytest.importorskip("numba")

from random_medium import random_medium  # noqa: E402

from flamespec.transport import march_numba as nbm  # noqa: E402
from flamespec.transport.ray_order import locality_order  # noqa: E402
from flamespec.transport.refractive import march_refractive, refractive_field  # noqa: E402




def _rays(n, seed=1):
    rng = np.random.default_rng(seed)
    o = np.column_stack([rng.uniform(-0.15, 0.15, n), rng.uniform(-0.15, 0.15, n), np.full(n, -0.3)])
    d = rng.normal(size=(n, 3)) * 0.2 + [0.0, 0.0, 1.0]
    return o, d / np.linalg.norm(d, axis=1, keepdims=True)


def test_locality_order_is_a_stable_sort_by_entry_voxel():
    med = random_medium(3)
    g = med.grid
    o, d = _rays(2000)
    t0, t1 = g.ray_box(o, d)
    order = locality_order(o, d, t0, t1, g.bounds_min, 1.0 / g.spacing, g.shape)
    assert np.array_equal(np.sort(order), np.arange(o.shape[0]))
    hit = t1[order] > t0[order]
    assert not np.any(hit[:-1] & ~hit[1:])  # the misses first
    p = o[order] + t0[order, None] * d[order]
    ijk = np.clip(((p - g.bounds_min) / g.spacing).astype(np.int64), 0, np.array(g.shape) - 1)
    key = (ijk[:, 0] * g.shape[1] + ijk[:, 1]) * g.shape[2] + ijk[:, 2]
    assert np.all(np.diff(key[hit]) >= 0)


@pytest.mark.parametrize("nC", [3, 12])
def test_ray_order_changes_no_result(monkeypatch, nC):
    """Straight (skipping, termination), interval with scattering and bent rays: the sorted order gives exactly
    the results of the given order."""
    med = random_medium(nC).with_majorant(2)
    o, d = _rays(600)
    u = np.random.default_rng(3).random(o.shape[0])
    field = refractive_field(1.0 + 3e-4 * np.random.default_rng(4).random(med.grid.shape), med.grid)

    def every():
        return [nbm.march_numba(med, o, d, offsets=u, return_transmittance=True, return_skipped=True),
                nbm.march_interval_numba(med, o, d, 0.05, 0.4, ds=0.01, offsets=u, sigma_s=2.0,
                                         weight=med.weights[0]),
                march_refractive(med, field, o, d, offsets=u, backend="numba")]

    monkeypatch.setattr(nbm, "LOCALITY_MIN_RAYS", 10 ** 9)
    given = every()
    monkeypatch.setattr(nbm, "LOCALITY_MIN_RAYS", 1)
    sorted_ = every()
    for a, b in zip(given, sorted_):
        for x, y in zip(a, b):
            assert np.array_equal(x, y)


@pytest.mark.parametrize("nC", [3, 12])
def test_radiance_without_transmittance_is_the_same(monkeypatch, nC):
    """Asking for the transmittance changes no radiance (sorted, interleaved, many chunks): bit for bit."""
    med = random_medium(nC).with_majorant(2)
    o, d = _rays(5000)
    u = np.random.default_rng(5).random(o.shape[0])
    monkeypatch.setattr(nbm, "LOCALITY_MIN_RAYS", 1)
    monkeypatch.setattr(nbm, "chunk_rays", lambda n_channels: 96)
    L_only = nbm.march_numba(med, o, d, offsets=u)
    L, T = nbm.march_numba(med, o, d, offsets=u, return_transmittance=True)
    assert np.array_equal(L_only, L) and T.shape == L.shape
