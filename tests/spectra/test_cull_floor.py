"""The culling search skips a chunk whose lines provably break the bound (culling._chunk_floor): the floor is below
every line's own deposited peak, and the culled set is the one the search finds by depositing every trial."""

import numpy as np
import pytest

import flamespec.spectra.culling as culling
from flamespec.spectra.deposit import half_window
from flamespec.spectra.grid import SpectralGrid
from flamespec.spectra.linedata import LineData
from flamespec.spectra.refinement import refine_around_lines


def _lines(seed, refine):
    rng = np.random.default_rng(seed)
    L, nT = int(rng.integers(2, 60)), int(rng.integers(1, 5))
    lam = rng.uniform(400e-9, 700e-9, L)
    S = 10 ** rng.uniform(-30, -20, (nT, L)) * rng.random((nT, L)) ** 3
    dg = 10 ** rng.uniform(-13, -11, (nT, L))
    gl = 10 ** rng.uniform(-13, -10.5, (nT, L)) * (rng.random((nT, L)) > 0.1)
    grid = SpectralGrid.uniform(380e-9, 780e-9, int(rng.integers(20, 120)))
    if refine:
        top = np.argsort(S.max(axis=0))[-3:]
        w = np.maximum(dg, gl).max(axis=0)[top]
        grid = refine_around_lines(grid, lam[top], w, 50 * w, 0.3)
    return LineData(lam, S, dg, gl, "wavelength"), grid


@pytest.mark.parametrize("profile", ["voigt", "gaussian", "lorentz"])
@pytest.mark.parametrize("cut", [np.inf, 25.0])
def test_floor_is_below_each_lines_own_peak(profile, cut):
    for seed in range(6):
        ld, grid = _lines(seed, refine=seed % 2 == 1)
        S, dg, gl = ld.strength, ld.doppler_hwhm, ld.lorentz_hwhm
        full = culling.deposit(grid.edges, ld.wavelength, S, dg, gl, profile, cut)
        M = np.where(full.max(axis=-1) > 0, full.max(axis=-1), np.inf)
        floor = culling._chunk_floor(ld, S, dg, gl, grid.edges, M, profile, half_window(profile, dg, gl, cut))
        assert np.any(floor > 0)
        for i in range(S.shape[1]):
            own = culling.deposit(grid.edges, ld.wavelength[i:i + 1], S[:, i:i + 1], dg[:, i:i + 1], gl[:, i:i + 1],
                                  profile, cut)
            assert floor[i] <= (own.max(axis=-1) / M).max()


@pytest.mark.parametrize("eps", [1e-6, 1e-4, 1e-2])
def test_skipping_keeps_the_culled_set(eps, monkeypatch):
    calls = []
    real = culling.deposit
    monkeypatch.setattr(culling, "deposit", lambda *a, **k: calls.append(1) or real(*a, **k))

    def cull_all():
        calls.clear()
        out = [culling.cull_lines(*_lines(seed, refine=seed % 2 == 0), eps) for seed in range(8)]
        return out, len(calls)

    fast, n_fast = cull_all()
    monkeypatch.setattr(culling, "_chunk_floor", lambda ld, S, *a: np.zeros(S.shape[1]))   # every trial deposited
    ref, n_ref = cull_all()
    for a, b in zip(fast, ref):
        np.testing.assert_array_equal(a.keep, b.keep)
        assert a.bound == b.bound and a.n_kept == b.n_kept
    assert n_fast < n_ref
