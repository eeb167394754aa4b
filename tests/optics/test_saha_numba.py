"""The compiled Saha split (optics.saha_numba) against the numpy reference (optics.saha_split's numpy path)."""

import numpy as np
import pytest

pytest.importorskip("numba")

import flamespec.optics.saha_numba as saha_numba  # noqa: E402
import flamespec.optics.saha_split as saha_split  # noqa: E402
import flamespec.optics.tables as tables  # noqa: E402

TOL = 1e-13   # the compiled path's rewrites (r th^1.5 exp(-x), sqrt(B^2 + c^2)) and libm exp/log: ~1e-14 measured


def _both(monkeypatch, T, nd, **kw):
    calls = []
    kernel = saha_numba.split_3d

    def counted(*a):
        calls.append(1)
        return kernel(*a)

    monkeypatch.setattr(saha_numba, "split_3d", counted)
    fast, _ = tables.absorber_fields(T, nd, **kw)
    assert calls, "the compiled path was not taken"
    monkeypatch.setattr(saha_split, "resolve_backend", lambda backend: "numpy")
    ref, _ = tables.absorber_fields(T, nd, **kw)
    assert list(fast) == list(ref)
    return fast, ref


def _assert_close(a, b):
    np.testing.assert_array_equal(a == 0, b == 0)           # exact zeros (T = 0, n = 0) are exact in both
    np.testing.assert_array_equal(np.isnan(a), np.isnan(b))
    m = b != 0
    assert np.max(np.abs(a[m] - b[m]) / np.abs(b[m]), initial=0.0) <= TOL


def test_compiled_split_matches_the_numpy_reference_on_flame_fields(monkeypatch):
    rng = np.random.default_rng(3)
    T = rng.uniform(300.0, 2300.0, (5, 6, 7))
    nd = {"Na": rng.uniform(0.0, 1e18, T.shape), "Ba": rng.uniform(0.0, 1e17, T.shape)}
    fast, ref = _both(monkeypatch, T, nd)
    assert len(ref) >= 3
    for name in ref:
        _assert_close(fast[name], ref[name])
        assert not fast[name].flags.writeable


@pytest.mark.parametrize("background", [0.0, 1e15])
def test_compiled_split_matches_the_numpy_reference_from_1_K_to_1e5_K(monkeypatch, background):
    """T log-uniform over 1 K - 1e5 K plus T = 0 and 1e-300 K (both forms of S, the hypot fallback's range),
    densities over 24 decades with zeros, seven elements (chi 3.9 - 7.7 eV)."""
    rng = np.random.default_rng(5)
    T = np.exp(rng.uniform(0.0, np.log(1e5), (12, 15, 20)))
    T.ravel()[:40] = 0.0
    T.ravel()[40:80] = 1e-300
    nd = {e: np.where(rng.random(T.shape) < 0.1, 0.0, 10 ** rng.uniform(0, 24, T.shape))
          for e in ("Na", "Ba", "K", "Li", "Sr", "Ca", "Cu")}
    fast, ref = _both(monkeypatch, T, nd, electron_density_background=background)
    for name in ref:
        _assert_close(fast[name], ref[name])
    total = fast["Ba I"] + fast["Ba II"]
    np.testing.assert_allclose(total, nd["Ba"], rtol=1e-12)        # the split conserves the element


def test_compiled_split_takes_broadcast_densities_and_checks_temperature(monkeypatch):
    T = np.full((3, 4, 5), 2000.0)
    fast, ref = _both(monkeypatch, T, {"K": 1e17})                   # a scalar density: a strided broadcast view
    _assert_close(fast["K I"], ref["K I"])
    monkeypatch.undo()
    with pytest.raises(tables.ValidationError, match="temperature must be >= 0 K"):
        tables.absorber_fields(np.full((2, 2, 2), -1.0), {"K": 1e17})
