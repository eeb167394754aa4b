"""The majorant's block bounds: the separable block extremum and the sparse-table range maximum equal brute force
(so every point of a block keeps kappa <= kappa_max: the bound empty-space skipping relies on)."""

import numpy as np
import pytest

from flamespec.errors import ValidationError
from flamespec.transport.grid import GridSpec
from flamespec.transport.majorant import block_extremum, build_majorant, range_max
from flamespec.transport.medium import Medium, MediumTables


def _brute(a, block, margin, take_max):
    nb = [-(-n // block) for n in a.shape]
    out = np.empty(nb)
    for b in np.ndindex(*nb):
        sl = tuple(slice(max(0, i * block - margin), min(n, (i + 1) * block + margin)) for i, n in zip(b, a.shape))
        out[b] = a[sl].max() if take_max else a[sl].min()
    return out


@pytest.mark.parametrize("shape", [(9, 8, 17), (1, 3, 5), (16, 16, 16), (10, 13, 25)])
@pytest.mark.parametrize("block, margin", [(8, 2), (3, 2), (1, 2), (4, 0), (2, 5)])
def testblock_extremum_is_the_clipped_window_extremum(shape, block, margin):
    a = np.random.default_rng(sum(shape) + block).random(shape)
    for take_max in (True, False):
        np.testing.assert_array_equal(block_extremum(a, block, margin, take_max), _brute(a, block, margin, take_max))


@pytest.mark.parametrize("n", [1, 2, 3, 7, 64, 1000])
def test_range_max_equals_slices(n):
    rng = np.random.default_rng(n)
    v = rng.random(n)
    lo = rng.integers(0, n, 500)
    hi = np.minimum(lo + rng.integers(0, n, 500), n - 1)
    np.testing.assert_array_equal(range_max(v, lo, hi), [v[a:b + 1].max() for a, b in zip(lo, hi)])


def _small_medium(T=None, W=None):
    rng = np.random.default_rng(11)
    shape = (5, 6, 7)
    tab = MediumTables(np.linspace(300.0, 2500.0, 9), rng.random((2, 9, 3)), rng.random((2, 9, 3)), ("a", "b"))
    T = 300.0 + 2200.0 * rng.random(shape) if T is None else T
    W = rng.random((2, *shape)) if W is None else W
    return Medium(GridSpec([0.0, 0.0, 0.0], [0.1, 0.1, 0.1], shape), T, W, tab)


def test_with_majorant_keeps_the_validated_fields():
    m = _small_medium()
    mm = m.with_majorant(2)
    assert m.majorant is None and mm.majorant.shape == (3, 3, 4)
    assert mm.temperature is m.temperature and mm.weights is m.weights and mm.tables is m.tables
    np.testing.assert_array_equal(mm.majorant.kappa_max, build_majorant(m, 2).kappa_max)


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf, -1.0, 0.0])
def test_medium_rejects_every_bad_temperature(bad):
    # the checks are one min and one max pass per field: NaN, +-inf and out-of-range values anywhere still fail
    T = _small_medium().temperature.copy()
    T[4, 5, 6] = bad
    with pytest.raises(ValidationError, match="temperature field must be finite and positive"):
        _small_medium(T=T)


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf, -1e-300])
def test_medium_rejects_every_bad_weight(bad):
    W = _small_medium().weights.copy()
    W[1, 0, 3, 2] = bad
    with pytest.raises(ValidationError, match="absorber weights must be finite and >= 0"):
        _small_medium(W=W)
