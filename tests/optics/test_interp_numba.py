"""The compiled partition-function interpolation is numpy.interp bit for bit (the compiled Saha split,
optics.saha_numba, does the same arithmetic; its fields against the numpy path: test_saha_numba.py)."""

import numpy as np
import pytest

pytest.importorskip("numba")

from flamespec.optics.interp_numba import interp_pair  # noqa: E402
from flamespec.optics.tables import temperature_nodes  # noqa: E402


@pytest.mark.parametrize("n", [1, 2, 3, 48, 1024])
def test_interp_pair_is_numpy_interp_bit_for_bit(n):
    rng = np.random.default_rng(n)
    Tn = temperature_nodes(290.0, 2300.0, n) if n > 1 else np.array([1000.0])
    xp = 1.0 / Tn[::-1]                                  # ascending in 1/T, as the Saha split uses them
    fp1 = 2.0 + np.cumsum(rng.random(n))
    fp2 = np.exp(-rng.random(n))
    T = np.concatenate([rng.uniform(290.0, 2300.0, 5000), Tn, [290.0, 2300.0, 100.0, 5000.0]])
    x = 1.0 / T
    x = np.concatenate([x, [np.nan, xp[0], xp[-1], 0.5 * (xp[0] + xp[-1])]]).reshape(1, -1)
    a, b = interp_pair(x, xp, fp1, fp2)
    np.testing.assert_array_equal(a, np.interp(x, xp, fp1))
    np.testing.assert_array_equal(b, np.interp(x, xp, fp2))
    assert a.shape == x.shape


def test_interp_pair_on_irregular_nodes():
    rng = np.random.default_rng(7)
    xp = np.sort(rng.random(200)) ** 3                   # far from uniform: the first guess is often wrong
    fp1, fp2 = rng.standard_normal(200), rng.standard_normal(200)
    x = rng.uniform(-0.1, 1.1, 20000)
    a, b = interp_pair(x, xp, fp1, fp2)
    np.testing.assert_array_equal(a, np.interp(x, xp, fp1))
    np.testing.assert_array_equal(b, np.interp(x, xp, fp2))
