"""Compiled (numba) linear interpolation of two tables on shared abscissae, numpy.interp's arithmetic exactly.

:func:`interp_pair` is ``np.interp(x, xp, fp1), np.interp(x, xp, fp2)`` in one pass: numpy's formula (the slopes
``(fp[j+1] - fp[j]) / (xp[j+1] - xp[j])`` once per interval, then ``slope (x - xp[j]) + fp[j]``, ``fp[j]`` where
``x == xp[j]`` or ``x`` is the last node, the end values outside, NaN for NaN, numpy's two fallbacks where the
result is NaN), so the same numbers bit for bit (tested), with the interval found from a first guess on ``xp``'s mean spacing corrected by comparisons instead of
numpy's binary search per value (the Saha split's nodes are uniform in 1/T: the guess is right or one off).
:func:`flamespec.optics.tables.absorber_fields` uses it for the partition functions at every voxel; importing this
module imports numba (optional: without it the tables call ``np.interp``).

References
----------
NumPy, ``numpy/_core/src/multiarray/compiled_base.c``, ``arr_interp`` (the interpolation formula and its special
cases, numpy 1.x-2.x).
"""

from __future__ import annotations

import numba as nb
import numpy as np

__all__ = ["interp_pair", "numpy_fallback"]


@nb.njit(cache=True, nogil=True, fastmath=False)
def numpy_fallback(v, xp, fp, s, j):  # pragma: no cover - compiled
    """numpy's value where ``slope (x - xp[j]) + fp[j]`` is NaN: from the right node, else fp[j] if flat."""
    r = s[j] * (v - xp[j + 1]) + fp[j + 1]
    if r != r and fp[j] == fp[j + 1]:
        r = fp[j]
    return r


@nb.njit(cache=True, nogil=True, fastmath=False)
def _interp_pair(x, xp, fp1, fp2, out1, out2):  # pragma: no cover - compiled (tested through interp_pair)
    n = xp.size
    s1 = np.empty(max(n - 1, 0))
    s2 = np.empty(max(n - 1, 0))
    for i in range(n - 1):
        s1[i] = (fp1[i + 1] - fp1[i]) / (xp[i + 1] - xp[i])
        s2[i] = (fp2[i + 1] - fp2[i]) / (xp[i + 1] - xp[i])
    x0 = xp[0]
    inv_h = (n - 1) / (xp[n - 1] - x0) if n > 1 and xp[n - 1] > x0 else 0.0
    for k in range(x.size):
        v = x[k]
        if n == 1:                      # numpy's one-node case: the end values outside, fp[0] otherwise (NaN too)
            out1[k] = fp1[0]
            out2[k] = fp2[0]
            continue
        if v != v:
            out1[k] = v
            out2[k] = v
            continue
        if v < x0:
            out1[k] = fp1[0]
            out2[k] = fp2[0]
            continue
        if v > xp[n - 1]:
            out1[k] = fp1[n - 1]
            out2[k] = fp2[n - 1]
            continue
        j = min(int((v - x0) * inv_h), n - 1)
        while j > 0 and xp[j] > v:
            j -= 1
        while j < n - 1 and xp[j + 1] <= v:
            j += 1
        if j == n - 1 or xp[j] == v:
            out1[k] = fp1[j]
            out2[k] = fp2[j]
        else:
            d = v - xp[j]
            out1[k] = s1[j] * d + fp1[j]
            out2[k] = s2[j] * d + fp2[j]
            if out1[k] != out1[k]:
                out1[k] = numpy_fallback(v, xp, fp1, s1, j)
            if out2[k] != out2[k]:
                out2[k] = numpy_fallback(v, xp, fp2, s2, j)


def interp_pair(x, xp, fp1, fp2) -> tuple[np.ndarray, np.ndarray]:
    """``(np.interp(x, xp, fp1), np.interp(x, xp, fp2))`` bit for bit, in one compiled pass (``xp`` ascending)."""
    x = np.asarray(x, dtype=np.float64)
    flat = np.ascontiguousarray(x).reshape(-1)
    a, b = np.empty(flat.shape), np.empty(flat.shape)
    _interp_pair(flat, np.ascontiguousarray(xp, dtype=np.float64), np.ascontiguousarray(fp1, dtype=np.float64),
                 np.ascontiguousarray(fp2, dtype=np.float64), a, b)
    return a.reshape(x.shape), b.reshape(x.shape)
