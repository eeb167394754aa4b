"""Exact deposition of lines onto a spectral grid: bin-averaged cross-sections from exact bin integrals.

sigma_k = sum_i S_i integral_{bin k, |x - x_i| <= W_i} phi_i(x - x_i) dx / (e_{k+1} - e_k) (Pegoraro & Parker 2006
eq. 8, binned), with the tail masses and bin masses of :mod:`flamespec.spectra.lineshape`.  Two back ends
(:mod:`flamespec.backend`): "numpy", the vectorised reference here, and "numba", the compiled kernel of
:mod:`flamespec.spectra.deposit_numba` built from the same formula functions; they agree to ~1e-13.
The approximate FFT method is :func:`flamespec.spectra.deposit_fft.deposit_fft`.

References
----------
Pegoraro, V., Parker, S. G. (2006). Physically-Based Realistic Fire Rendering. Eurographics Workshop on Natural
Phenomena, eqs. 7-8 (line absorption with a line profile) and section 4 (box profile).
Olivero, J. J., Longbothum, R. L. (1977). JQSRT 17, 233, eq. (1) (the Voigt HWHM of the wing cutoff).
"""

from __future__ import annotations

import numpy as np

from flamespec.backend import DEFAULT_BACKEND, compiled_or_cached, resolve_backend
from flamespec.errors import MissingDependencyError, ValidationError
from flamespec.spectra import lineshape as _ls

__all__ = ["PROFILES", "DEFAULT_WING_CUTOFF", "deposit", "deposit_per_line", "deposit_kernels_ready", "LineDeposits"]

#: Profile names accepted by :func:`deposit` and their codes in the compiled kernel.
PROFILES = _ls.PROFILE_CODES

#: Default wing cutoff of :func:`deposit`, in Voigt HWHMs either side of the centre (HAPI's default is 50).
#: For a Lorentzian the mass beyond +-N HWHM is 1 - (2/pi) arctan N ~ 2/(pi N): 0.64 % at N = 100; it is not
#: lost silently but returned as "outside" by :func:`deposit` (``return_outside=True``).
DEFAULT_WING_CUTOFF = 100.0


def _check_inputs(edges, centers, strengths, doppler_hwhm, lorentz_hwhm, profile, wing_cutoff):
    edges = np.ascontiguousarray(edges, dtype=float)
    if edges.ndim != 1 or edges.size < 2:
        raise ValidationError("deposit: edges must be 1-D with at least 2 entries")
    if not np.all(np.isfinite(edges)) or np.any(np.diff(edges) <= 0):
        raise ValidationError("deposit: edges must be finite and strictly ascending")
    if profile not in PROFILES:
        raise ValidationError(f"deposit: profile must be one of {sorted(PROFILES)}, got {profile!r}")
    centers = np.ascontiguousarray(centers, dtype=float)
    if centers.ndim != 1:
        raise ValidationError("deposit: centers must be 1-D (n_lines,)")
    S = np.asarray(strengths, dtype=float)
    dg = np.asarray(doppler_hwhm, dtype=float)
    gl = np.asarray(lorentz_hwhm, dtype=float)
    try:
        shape = np.broadcast_shapes(S.shape, dg.shape, gl.shape, centers.shape)
    except ValueError as exc:
        raise ValidationError(f"deposit: strengths/widths do not broadcast with n_lines: {exc}") from None
    S, dg, gl = (np.ascontiguousarray(np.broadcast_to(a, shape)) for a in (S, dg, gl))
    if np.any(dg < 0) or np.any(gl < 0) or not (np.all(np.isfinite(dg)) and np.all(np.isfinite(gl))):
        raise ValidationError("deposit: widths must be finite and >= 0")
    if not np.all(np.isfinite(S)) or not np.all(np.isfinite(centers)):
        raise ValidationError("deposit: strengths and centres must be finite")
    cut = float(wing_cutoff)
    if not cut > 0:
        raise ValidationError(f"deposit: wing_cutoff must be > 0 (Voigt HWHMs), got {wing_cutoff}")
    return edges, centers, S, dg, gl, cut, shape


def half_window(profile, doppler_hwhm, lorentz_hwhm, wing_cutoff):
    """Deposition half window [unit of x] of each line: 0 for a delta (box, zero width), else
    ``wing_cutoff`` x the profile's HWHM (:func:`flamespec.spectra.lineshape.half_window`)."""
    code = PROFILES[profile]
    dg, gl = np.asarray(doppler_hwhm, dtype=float), np.asarray(lorentz_hwhm, dtype=float)
    with np.errstate(invalid="ignore"):
        w = _ls.half_window(code, dg, gl, float(wing_cutoff))
    return np.where(_ls.is_delta(code, dg, gl), 0.0, w)


def _deposit_numpy(edges, centers, S, dg, gl, profile, cut, chunk=1 << 21):
    """Vectorised reference: returns (sum S*mass per bin (B, n), outside strength (B, L))."""
    code = PROFILES[profile]
    n = edges.size - 1
    B = S.shape[0]
    L = centers.size
    acc = np.zeros(B * n)
    outside = np.zeros((B, L))
    x0 = np.broadcast_to(centers, (B, L))
    delta = np.broadcast_to(_ls.is_delta(code, dg, gl), (B, L))
    # deltas: everything into the bin holding the centre
    k = _ls.box_bin_index(edges, x0)
    dsel = delta & (k >= 0)
    bidx = np.broadcast_to(np.arange(B)[:, None], (B, L))
    np.add.at(acc, bidx[dsel] * n + k[dsel], S[dsel])
    outside[delta & (k < 0)] = S[delta & (k < 0)]
    # finite-width lines: clipped window [lo, hi] = [x0 - W, x0 + W] intersected with the grid
    ok = ~delta
    if not np.any(ok):
        return acc.reshape(B, n), outside
    bi, li = np.nonzero(ok)
    dgi, gli, Si = dg[bi, li], gl[bi, li], S[bi, li]
    W = _ls.half_window(code, dgi, gli, cut)
    xc = centers[li]
    lo = np.maximum(xc - W, edges[0])
    hi = np.minimum(xc + W, edges[-1])
    k0 = np.clip(np.searchsorted(edges, lo, side="right") - 1, 0, n)
    k1 = np.clip(np.searchsorted(edges, hi, side="left"), 0, n)
    hit = hi > lo
    nb = np.where(hit, k1 - k0, 0)
    # mass outside [lo, hi]: below lo plus above hi (everything if the window misses the grid)
    below = _ls.mass_below(lo - xc, _ls.tail(profile, lo - xc, dgi, gli))
    above = _ls.mass_above(hi - xc, _ls.tail(profile, hi - xc, dgi, gli))
    outside[bi, li] = Si * np.where(hit, below + above, 1.0)
    # ragged (line, bin) pairs, in chunks
    ends = np.cumsum(nb)
    start = 0
    while start < bi.size:
        base = ends[start - 1] if start else 0
        stop = int(np.searchsorted(ends, base + chunk, side="right"))
        stop = max(stop, start + 1)
        sl = slice(start, stop)
        cnt = nb[sl]
        tot = int(cnt.sum())
        if tot:
            rep = np.repeat(np.arange(start, stop), cnt)
            off = np.arange(tot) - np.repeat(np.cumsum(cnt) - cnt, cnt)
            kk = k0[rep] + off
            a = np.maximum(edges[kk], lo[rep]) - xc[rep]
            b = np.minimum(edges[kk + 1], hi[rep]) - xc[rep]
            m = _ls.bin_integral(a, b, dgi[rep], gli[rep], profile)
            acc += np.bincount(bi[rep] * n + kk, weights=Si[rep] * m, minlength=B * n)
        start = stop
    return acc.reshape(B, n), outside


def _numba_kernel():
    """The compiled kernel (numba is optional: imported only when the numba back end runs)."""
    try:
        from flamespec.spectra import deposit_numba
    except ImportError:
        raise MissingDependencyError("deposit(backend='numba') needs numba: pip install numba") from None
    return deposit_numba.deposit_kernel


def deposit_kernels_ready(backend: str = DEFAULT_BACKEND) -> bool:
    """Whether the numba kernel of :func:`deposit_per_line` (the culled species tables of a render,
    :func:`flamespec.spectra.cross_sections.species_table`) is compiled in this process or in numba's disk cache,
    so a render's line tables will not first compile it (a few seconds, once per install); always True for the
    numpy back end or without numba."""
    if resolve_backend(backend) != "numba":
        return True
    return compiled_or_cached(_numba_kernel().entry_points[1])


def deposit(edges, centers, strengths, doppler_hwhm, lorentz_hwhm, profile="voigt",
            wing_cutoff=DEFAULT_WING_CUTOFF, *, backend=DEFAULT_BACKEND, return_outside=False):
    """Bin-averaged cross-section of a set of lines on a grid of bins (Pegoraro & Parker 2006, eq. 8 binned).

    sigma_k = sum_i S_i * integral_{bin k, |x - x_i| <= W_i} phi_i(x - x_i) dx / (e_{k+1} - e_k),

    with the exact bin integral of the profile (:func:`flamespec.spectra.lineshape.bin_integral`).  The profile is
    truncated at W_i = ``wing_cutoff`` x HWHM_i (Voigt HWHM of Olivero & Longbothum 1977 eq. 1 for ``voigt``) either
    side of the centre; the truncated mass and the mass beyond the grid are not deposited but returned as
    ``outside`` (so that sum_k sigma_k (e_{k+1} - e_k) + sum_i outside_i = sum_i S_i to rounding).  ``box`` (the
    paper's phi = 1 / bin width) and lines of zero width are deltas: all of S_i into the bin [e_k, e_{k+1})
    holding the centre (outside if the centre is not in [e_0, e_n)).

    Parameters
    ----------
    edges : (n+1,) array_like
        Ascending bin edges (non-uniform allowed) in the line coordinate, e.g. wavelength [m].
    centers : (n_lines,) array_like
        Line centres (same unit).
    strengths : (..., n_lines) array_like
        Integrated line strengths S_i = integral sigma dx, e.g. [m^3] for a cross-section in m^2 over x in m.
    doppler_hwhm, lorentz_hwhm : (..., n_lines) array_like
        Gaussian and Lorentzian HWHM (same unit as x), >= 0.
    profile : {"box", "gaussian", "lorentz", "voigt"}
    wing_cutoff : float
        Half width of the deposition window in profile HWHMs (``np.inf``: the whole grid).
    backend : {"auto", "numba", "numpy"}
        :mod:`flamespec.backend`: ``numba`` the compiled kernel, ``numpy`` the vectorised reference, ``auto``
        numba when it is installed.  Both give the same result to ~1e-13.  (For the approximate FFT method see
        :func:`flamespec.spectra.deposit_fft.deposit_fft`.)
    return_outside : bool
        Also return the strength not deposited, per line.

    Returns
    -------
    sigma : (..., n) ndarray
        Bin-averaged cross-section per particle [unit of S / unit of x], e.g. [m^2].
    outside : (..., n_lines) ndarray, only if ``return_outside``
        Strength of each line beyond the window or the grid [unit of S].

    References
    ----------
    Pegoraro & Parker (2006), eqs. 7-8 and section 4; Olivero & Longbothum (1977) eq. 1 for the Voigt HWHM.
    """
    edges, centers, S, dg, gl, cut, shape = _check_inputs(edges, centers, strengths, doppler_hwhm,
                                                           lorentz_hwhm, profile, wing_cutoff)
    lead = shape[:-1]
    L = shape[-1]
    n = edges.size - 1
    S2, dg2, gl2 = (a.reshape(-1, L) for a in (S, dg, gl))
    if resolve_backend(backend) == "numba":
        acc, outside = _numba_kernel()(edges, centers, S2, dg2, gl2, PROFILES[profile], cut)
    else:
        acc, outside = _deposit_numpy(edges, centers, S2, dg2, gl2, profile, cut)
    sigma = (acc / np.diff(edges)).reshape(lead + (n,))
    if return_outside:
        return sigma, outside.reshape(lead + (L,))
    return sigma


#: The largest per-line table (temperatures x lines x bins) :func:`deposit_per_line` keeps (32 MB).
PER_LINE_MAX = 4_000_000


class LineDeposits:
    """Each line's deposit, kept, so that the spectrum of any subset of the lines is a sum
    (:func:`deposit_per_line`)."""

    def __init__(self, per_line, widths, outside):
        self._per, self._widths, self.outside = per_line, widths, outside

    def sigma(self, sel=None) -> np.ndarray:
        """:func:`deposit` of the lines ``sel`` (indices, in their order; all lines by default), bit for bit."""
        from flamespec.spectra import deposit_numba
        sel = np.arange(self._per.shape[1]) if sel is None else np.asarray(sel, dtype=np.int64).reshape(-1)
        return deposit_numba.ordered_sum(self._per, sel) / self._widths


def deposit_per_line(edges, centers, strengths, doppler_hwhm, lorentz_hwhm, profile="voigt",
                     wing_cutoff=DEFAULT_WING_CUTOFF, *, backend=DEFAULT_BACKEND) -> LineDeposits | None:
    """The lines of :func:`deposit` (strengths (B, n_lines)) deposited once, each into its own row, so that
    :meth:`LineDeposits.sigma` of any subset and order of them is ``deposit`` of that subset, bit for bit: the
    compiled kernel deposits one temperature per thread, line after line from 0.0, and the sum adds the rows in the
    same order (x + (0.0 + v) == x + v; a bin a line does not reach adds +0.0, and no sum is ever -0.0).  None
    (call :func:`deposit`) without numba, with fewer temperatures than threads (the kernel then splits the lines
    between threads: another order) or above :data:`PER_LINE_MAX` entries."""
    if resolve_backend(backend) != "numba":
        return None
    import numba
    edges, centers, S, dg, gl, cut, shape = _check_inputs(edges, centers, strengths, doppler_hwhm,
                                                           lorentz_hwhm, profile, wing_cutoff)
    if (len(shape) != 2 or shape[0] < numba.get_num_threads()
            or shape[0] * shape[1] * (edges.size - 1) > PER_LINE_MAX):
        return None
    per, outside = _numba_kernel().per_line(edges, centers, S, dg, gl, PROFILES[profile], cut)
    return LineDeposits(per, np.diff(edges), outside)

