"""The majorant's block bounds: the separable block extremum and the sparse-table range maximum equal brute force
(so every point of a block keeps kappa <= kappa_max: the bound empty-space skipping relies on)."""

import numpy as np
import pytest

from flamespec.transport.majorant import block_extremum, range_max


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
