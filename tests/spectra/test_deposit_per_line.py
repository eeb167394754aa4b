"""Lines deposited once, each into its own row (deposit.deposit_per_line): the spectrum of any subset and order
of them is deposit() of that subset bit for bit, and the culled species tables built from the rows are the ones
built by depositing the full set, every trial and the kept lines."""

import numpy as np
import pytest

pytest.importorskip("numba")

import numba  # noqa: E402
import flamespec.spectra.cross_sections as cross_sections  # noqa: E402
from flamespec.spectra import bundled  # noqa: E402
from flamespec.spectra.deposit import deposit, deposit_per_line  # noqa: E402
from flamespec.spectra.grid import SpectralGrid  # noqa: E402
from flamespec.spectra.refinement import refine_around_lines  # noqa: E402


@pytest.mark.parametrize("profile", ["voigt", "gaussian", "lorentz", "box"])
@pytest.mark.parametrize("cut", [np.inf, 25.0])
def test_any_subset_of_the_rows_is_deposit_of_those_lines(profile, cut):
    for seed in range(4):
        rng = np.random.default_rng(seed)
        L, nT = int(rng.integers(2, 40)), int(rng.integers(2, 7))
        lam = rng.uniform(400e-9, 700e-9, L)
        S = 10 ** rng.uniform(-30, -20, (nT, L))
        dg = 10 ** rng.uniform(-13, -11, (nT, L))
        gl = 10 ** rng.uniform(-13, -10.5, (nT, L)) * (rng.random((nT, L)) > 0.1)
        grid = SpectralGrid.uniform(380e-9, 780e-9, int(rng.integers(20, 120)))
        if seed % 2:
            grid = refine_around_lines(grid, lam[:3], dg.max(axis=0)[:3], 50 * dg.max(axis=0)[:3], 0.3)
        per = deposit_per_line(grid.edges, lam, S, dg, gl, profile, cut)
        assert per is not None
        np.testing.assert_array_equal(per.sigma(), deposit(grid.edges, lam, S, dg, gl, profile, cut))
        for _ in range(5):
            sel = rng.permutation(L)[:int(rng.integers(1, L + 1))]
            np.testing.assert_array_equal(per.sigma(sel), deposit(grid.edges, lam[sel], S[:, sel], dg[:, sel],
                                                                  gl[:, sel], profile, cut))
        np.testing.assert_array_equal(per.sigma([]), np.zeros((nT, grid.n_bins)))


def test_no_rows_where_the_kernel_would_split_the_lines_between_threads():
    import numba
    if numba.get_num_threads() < 2:
        pytest.skip("one thread: every shape takes the per-temperature path")
    edges = np.linspace(500e-9, 600e-9, 11)
    assert deposit_per_line(edges, [550e-9], [[1e-25]], [[1e-12]], [[1e-12]]) is None      # one temperature
    assert deposit_per_line(edges, [550e-9], [[1e-25]] * 2, [[1e-12]] * 2, [[1e-12]] * 2, backend="numpy") is None


@pytest.mark.parametrize("species, eps", [("Na I", 1e-3), ("Na I", 1e-5), ("K I", 1e-3), ("Li I", 1e-4)])
def test_culled_tables_are_the_ones_deposited_line_set_by_line_set(monkeypatch, species, eps):
    grid = SpectralGrid.uniform(360e-9, 830e-9, 80)
    sp = bundled.atomic_species(species)
    T = np.linspace(1200.0, 2400.0, 8)
    ld = sp.line_data(T, 101325.0)
    strong = np.argsort(ld.strength.max(axis=0))[-2:]
    w = np.maximum(ld.doppler_hwhm, ld.lorentz_hwhm).max(axis=0)[strong]
    grid = refine_around_lines(grid, ld.wavelength[strong], w, 200 * w, 0.5)
    new = cross_sections.species_table(grid, sp, T, 101325.0, cull_epsilon=eps)
    monkeypatch.setattr(cross_sections, "deposit_per_line", lambda *a, **k: None)
    old = cross_sections.species_table(grid, sp, T, 101325.0, cull_epsilon=eps)
    np.testing.assert_array_equal(new.cross_section, old.cross_section)
    assert (new.n_lines_total, new.n_lines_kept, new.cull_bound) == (old.n_lines_total, old.n_lines_kept,
                                                                     old.cull_bound)
    assert 0 < new.n_lines_kept < new.n_lines_total


def test_rows_do_not_depend_on_the_number_of_threads():
    # the compiled deposition runs each temperature row in one thread, line after line from 0.0 (nogil rows
    # in Python threads): one thread and two give the same numbers, bit for bit
    rng = np.random.default_rng(7)
    L, nT = 30, 6
    lam = rng.uniform(400e-9, 700e-9, L)
    S, dg = 10 ** rng.uniform(-30, -20, (nT, L)), 10 ** rng.uniform(-13, -11, (nT, L))
    gl = 10 ** rng.uniform(-13, -10.5, (nT, L))
    edges = SpectralGrid.uniform(380e-9, 780e-9, 90).edges
    before = numba.get_num_threads()
    out = {}
    try:
        for nt in sorted({1, min(2, numba.config.NUMBA_NUM_THREADS)}):
            numba.set_num_threads(nt)
            out[nt] = (deposit(edges, lam, S, dg, gl), deposit_per_line(edges, lam, S, dg, gl).sigma())
    finally:
        numba.set_num_threads(before)
    for sigma, rows in out.values():
        np.testing.assert_array_equal(sigma, out[1][0])
        np.testing.assert_array_equal(rows, out[1][0])
