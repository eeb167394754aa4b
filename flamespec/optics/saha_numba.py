"""Compiled (numba) Saha split of a 3-D density field: :func:`flamespec.optics.saha_split.saha_split` in one pass.

Per voxel, the numpy reference's steps in its order of operations: the partition functions interpolated in 1/T
(numpy.interp's numbers bit for bit, as :mod:`flamespec.optics.interp_numba` computes them), the Saha function
(:func:`flamespec.spectra.populations.saha_ratio`) and the charge balance's root forms
(:func:`flamespec.spectra.populations.ionization_fractions`), written straight into the two result fields: no
plane temporaries.  Two rewrites, each exact in real arithmetic:

* S = r th^{3/2} exp(-x) with r = 2 Z_ion / Z_neutral, th = 2 pi m_e k T / h^2, x = chi / kT, instead of numpy's
  exp(log r + 1.5 log th - x): one ``exp`` and a ``sqrt`` instead of two ``log`` and an ``exp``, used where
  nothing can under- or overflow (x < 400, r and th within 1e+-100; elsewhere numpy's form).  numpy's form rounds
  a sum of size |log S| ~ x, so the two differ by up to ~1 ulp of x relative (x <= 400: <= ~6e-14); measured
  <= 2.4e-14 on the 256 pool fire, <= 4e-14 on random fields of 1 K to 1e5 K;
* sqrt(B^2 + c^2) instead of hypot(B, c) where 1e-150 < max(B, c) < 1e150 (no overflow, no harmful underflow):
  within ~1 ulp;

plus the C library's ``exp``/``log`` instead of numpy's vectorised ones (each within ~1 ulp).  Tests hold the
fields to <= 1e-13 relative of the numpy path (:func:`flamespec.optics.saha_split.saha_split` with the numpy
back end, the reference); the measured differences of the fields and of a render are in
``benchmarks/results/setup.md``.

References
----------
Saha, M. N. (1920), Phil. Mag. 40, 472; Rybicki & Lightman (1979), eq. (9.45); Press et al. (2007),
eqs. 5.6.4-5.6.5.
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np

from flamespec.optics.interp_numba import numpy_fallback

__all__ = ["split_3d"]


@nb.njit(cache=True, nogil=True, fastmath=False, error_model="numpy")
def split_3d(T, n, xp, fp_neutral, fp_ion, chi, k, c_th, h2, b, out_neutral, out_ion,
             with_ion):  # pragma: no cover - compiled (tested against the numpy path)
    """``out_neutral = n y``, ``out_ion = n x`` (``with_ion``) over a 3-D grid: Z interpolated at 1 / max(T, 1e-300)
    on ``xp`` (ascending 1/T nodes), S from ``chi`` [J], ``k`` (Boltzmann), ``c_th = 2 pi m_e k`` and ``h2 = h^2``,
    the background electron density ``b``; T >= 0 and n >= 0 checked by the caller."""
    N = xp.size
    s1 = np.empty(max(N - 1, 0))
    s2 = np.empty(max(N - 1, 0))
    for q in range(N - 1):
        s1[q] = (fp_neutral[q + 1] - fp_neutral[q]) / (xp[q + 1] - xp[q])
        s2[q] = (fp_ion[q + 1] - fp_ion[q]) / (xp[q + 1] - xp[q])
    x0 = xp[0]
    inv_h = (N - 1) / (xp[N - 1] - x0) if N > 1 and xp[N - 1] > x0 else 0.0
    for i in range(T.shape[0]):
        for j in range(T.shape[1]):
            for m in range(T.shape[2]):
                t = T[i, j, m]
                tm = t if (t >= 1e-300 or t != t) else 1e-300          # np.maximum(t, 1e-300): NaN stays NaN
                v = 1.0 / tm                     # np.interp(v, xp, fp) of both tables, as interp_numba does
                if N == 1:
                    zn, zi = fp_neutral[0], fp_ion[0]
                elif v != v:
                    zn, zi = v, v
                elif v < x0:
                    zn, zi = fp_neutral[0], fp_ion[0]
                elif v > xp[N - 1]:
                    zn, zi = fp_neutral[N - 1], fp_ion[N - 1]
                else:
                    q = min(int((v - x0) * inv_h), N - 1)
                    while q > 0 and xp[q] > v:
                        q -= 1
                    while q < N - 1 and xp[q + 1] <= v:
                        q += 1
                    if q == N - 1 or xp[q] == v:
                        zn, zi = fp_neutral[q], fp_ion[q]
                    else:
                        d = v - xp[q]
                        zn = s1[q] * d + fp_neutral[q]
                        zi = s2[q] * d + fp_ion[q]
                        if zn != zn:
                            zn = numpy_fallback(v, xp, fp_neutral, s1, q)
                        if zi != zi:
                            zi = numpy_fallback(v, xp, fp_ion, s2, q)
                x = 0.0 if chi == 0.0 else chi / (k * t)
                r = 2.0 * zi / zn
                th = c_th * t / h2
                if x < 400.0 and 1e-100 < r < 1e100 and 1e-100 < th < 1e100:
                    S = r * (th * math.sqrt(th)) * math.exp(-x)     # = exp(log r + 1.5 log th - x), 1 exp, no log
                else:
                    S = math.exp((math.log(r) + 1.5 * math.log(th)) - x)
                nn = n[i, j, m]
                if S == 0.0:
                    out_neutral[i, j, m] = nn * 1.0
                    if with_ion:
                        out_ion[i, j, m] = nn * 0.0
                    continue
                B = b + S
                c = 2.0 * math.sqrt(nn) * math.sqrt(S)
                big = B if B > c else c
                if 1e-150 < big < 1e150:            # no overflow or harmful underflow of the squares
                    sqrt_D = math.sqrt(B * B + c * c)
                else:
                    sqrt_D = math.hypot(B, c)
                out_neutral[i, j, m] = nn * (2.0 * (nn + b) / (2.0 * nn + B + sqrt_D))
                if with_ion:
                    out_ion[i, j, m] = nn * (2.0 * S / (B + sqrt_D))
