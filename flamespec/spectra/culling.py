"""Line culling with a stated bound: leave out the lines that cannot change the binned spectrum by more than
epsilon of its peak (:func:`cull_lines`).

References
----------
Pegoraro, V., Parker, S. G. (2006). Physically-Based Realistic Fire Rendering. Eurographics Workshop on
Natural Phenomena, eqs. 3 (transfer along a ray) and 7-8 (line absorption with a profile).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.special import erf

from flamespec.backend import DEFAULT_BACKEND
from flamespec.errors import ValidationError
from flamespec.spectra import lineshape as _ls
from flamespec.spectra.deposit import DEFAULT_WING_CUTOFF, PROFILES as PROFILES_CODE, deposit, half_window
from flamespec.spectra.deposit_wavenumber import deposit_line_data
from flamespec.spectra.grid import SpectralGrid
from flamespec.spectra.linedata import LineData

__all__ = ["cull_lines", "CullResult"]


@dataclass(frozen=True)
class CullResult:
    """Output of :func:`cull_lines`.

    Attributes
    ----------
    keep : (n_lines,) bool mask of the lines kept
    bound : the achieved error, max over temperatures and bins of (removed lines' bin-averaged cross-section)
        / (max over bins of the full cross-section at that temperature); <= epsilon
    n_total, n_kept : line counts
    n_unreachable : lines dropped because their profile window does not reach the grid
    """

    keep: np.ndarray
    bound: float
    n_total: int
    n_kept: int
    n_unreachable: int


def _peak_value(profile, dg, gl):
    """Maximum of the normalised profile (inf for a delta) [1 / m]."""
    with np.errstate(divide="ignore", invalid="ignore"):
        if profile == "box":
            return np.full(dg.shape, np.inf)
        if profile == "gaussian":
            return np.where(dg > 0, _ls.gaussian_profile(0.0, np.where(dg > 0, dg, 1.0)), np.inf)
        if profile == "lorentz":
            return np.where(gl > 0, _ls.lorentz_profile(0.0, np.where(gl > 0, gl, 1.0)), np.inf)
        both = (dg > 0) | (gl > 0)
        return np.where(both, _ls.voigt_profile(0.0, np.where(both, dg, 1.0), gl), np.inf)


def cull_lines(line_data_over_T: LineData, grid: SpectralGrid, epsilon: float, *, profile: str = "voigt",
               wing_cutoff: float = DEFAULT_WING_CUTOFF, backend: str = DEFAULT_BACKEND,
               full: np.ndarray | None = None, partial=None) -> CullResult:
    """Leave out the lines that cannot change the binned spectrum by more than epsilon of its peak.

    Error measure (an L_inf bound relative to the peak, per temperature):
    for every requested temperature T_t and every bin k,

        sum_{i removed} sigma_{i,t,k} <= epsilon * max_k' sigma_{t,k'},

    where sigma_{i,t,k} is line i's bin-averaged cross-section (with |S_i|, the same profile and wing cutoff as
    the spectrum) and the right-hand side uses the full spectrum.  Since every sigma_{i,t,k} >= 0, the culled
    spectrum differs from the full one by at most that amount in every bin.

    Method: lines whose window does not reach the grid at any temperature are dropped first (they deposit
    nothing).  The rest are ranked by score_i = max_t S_i,t phi_peak,i,t / M_t (an upper bound of the line's
    relative contribution to any bin, phi_peak = min(profile maximum, 1 / smallest bin width)), weakest first; the
    longest prefix of that ranking whose removal satisfies the inequality above, evaluated exactly by
    depositing the removed lines, is removed (bisection: the removed sum only grows with the prefix); a trial
    chunk with a line whose own peak provably exceeds epsilon (a lower bound of its bin mass) is rejected without
    being deposited, the same decision the deposition would reach.

    Parameters
    ----------
    line_data_over_T : LineData
        Lines with temperatures on the leading axes (strength (nT, n_lines) or (n_lines,)).
    grid : SpectralGrid
    epsilon : float
        Relative error allowed, >= 0 (0 keeps every line that reaches the grid).
    profile, wing_cutoff, backend
        As in :func:`absorption_cross_section`.
    full : ndarray, optional
        The full spectrum (nT, n_bins) if already computed (saves one deposition).
    partial : callable, optional
        ``partial(indices)`` -> the spectrum of those lines as :func:`flamespec.spectra.deposit.deposit` computes it
        (bit for bit: :meth:`flamespec.spectra.deposit.LineDeposits.sigma`), instead of depositing each trial.

    Returns
    -------
    CullResult

    References
    ----------
    Pegoraro & Parker (2006), eq. 8 (line sums); the bound is this module's own.
    """
    eps = float(epsilon)
    if not eps >= 0:
        raise ValidationError(f"cull_lines: epsilon must be >= 0, got {epsilon}")
    ld = line_data_over_T
    L = len(ld)
    S = np.atleast_2d(np.abs(ld.strength)).reshape(-1, L)
    dg = np.broadcast_to(ld.doppler_hwhm, ld.strength.shape).reshape(-1, L)
    gl = np.broadcast_to(ld.lorentz_hwhm, ld.strength.shape).reshape(-1, L)
    edges = grid.edges
    # reachability (at any T)
    W = half_window(profile, dg, gl, wing_cutoff)
    x0 = ld.wavelength
    reach = ((x0 + W >= edges[0]) & (x0 - W < edges[-1])).any(axis=0) & (S > 0).any(axis=0)
    if profile == "box" or np.any(W == 0):
        inside = (x0 >= edges[0]) & (x0 < edges[-1])
        reach &= np.where((W == 0).all(axis=0), inside, True)
    n_unreach = int(L - reach.sum())
    def spectrum(sel):
        if partial is not None:
            return partial(sel)
        # the profile symmetric in the line data's own variable (molecules: wavenumber), as the full spectrum
        if ld.profile_axis == "wavelength" and getattr(grid, "axis", "wavelength") == "wavelength":
            return deposit(edges, x0[sel], S[:, sel], dg[:, sel], gl[:, sel], profile, wing_cutoff, backend=backend)
        part_ld = LineData(x0[sel], S[:, sel], dg[:, sel], gl[:, sel], ld.profile_axis)
        return deposit_line_data(grid, part_ld, profile, wing_cutoff=wing_cutoff, backend=backend)

    if full is None:
        full = spectrum(slice(None))
    full = np.asarray(full, dtype=float).reshape(-1, grid.n_bins)
    M = full.max(axis=-1)
    M = np.where(M > 0, M, np.inf)
    idx = np.flatnonzero(reach)
    keep = np.zeros(L, dtype=bool)
    keep[idx] = True
    if eps == 0 or idx.size == 0:
        return CullResult(keep, 0.0, L, int(keep.sum()), n_unreach)
    pk = np.minimum(_peak_value(profile, dg[:, idx], gl[:, idx]), 1.0 / grid.widths.min())
    score = (S[:, idx] * pk / M[:, None]).max(axis=0)
    order = idx[np.argsort(score, kind="stable")]

    # The removed sum grows with the prefix of the ranking, and the spectrum is linear in the lines, so the
    # longest admissible prefix is found by a galloping search on an accumulated prefix spectrum: chunks of
    # doubling size are added while the bound holds; after the first chunk that breaks it, the chunk size halves
    # at every probe (a bisection of that chunk) down to one line.  Every probe deposits only its chunk, so the
    # whole search costs ~2-3 depositions of the lines instead of one per bisection step (~log2(n) + 2); the
    # prefix found is the same.  Start from the cheap safe prefix: the sum of peak bounds never underestimates
    # the removed error.
    cums = np.cumsum(np.sort(score))
    lo = min(int(np.searchsorted(cums, eps, side="right")), order.size)
    prefix = np.asarray(spectrum(order[:lo]), dtype=float).reshape(full.shape) if lo else np.zeros_like(full)
    step, hi = max(64, lo), None      # invariant: removing order[:lo] keeps the bound, order[:hi] breaks it
    # a chunk whose lines alone provably exceed the bound (_chunk_floor) fails without being deposited: the same
    # decision as the deposited trial (every contribution >= 0), so the same prefix
    direct = ld.profile_axis == "wavelength" and getattr(grid, "axis", "wavelength") == "wavelength"
    floor = _chunk_floor(ld, S, dg, gl, edges, M, profile, W) if direct else None
    while lo < order.size and (hi is None or hi - lo > 1):
        n = min(step, order.size - lo) if hi is None else (hi - lo) // 2
        if floor is not None and float(floor[order[lo:lo + n]].max()) > eps:
            hi = lo + n
            continue
        trial = prefix + np.asarray(spectrum(order[lo:lo + n]), dtype=float).reshape(full.shape)
        if float((trial.max(axis=-1) / M).max()) <= eps:
            prefix, lo = trial, lo + n
            step *= 2
        else:
            hi = lo + n
    bound = float((prefix.max(axis=-1) / M).max()) if lo else 0.0
    keep[order[:lo]] = False
    return CullResult(keep, bound, L, int(keep.sum()), n_unreach)




def _chunk_floor(ld, S, dg, gl, edges, M, profile, W) -> np.ndarray:
    """Per line, a lower bound of ``max_t max_k sigma_{i,t,k} / M_t`` (its own bin-averaged cross-section relative to
    the full spectrum's peak), 0 where none is known.

    The bins covering ``[x0 - D, x0 + D]``, D = max(Doppler, Lorentz HWHM) (inside the grid and the line's window),
    hold at least the mass P(|X| <= D) >= P(|G| <= D/2) P(|L| <= D/2) of X = G + L (Voigt: the sum of independent
    Gaussian and Lorentzian deviates, the profile being their convolution: Armstrong 1967, JQSRT 7, 61; a pure
    profile takes its own P(|X| <= D)), with P(|G| <= a) =
    erf(a sqrt(ln 2) / HWHM_G) and P(|L| <= a) = (2 / pi) arctan(a / HWHM_L); their largest bin average is at least
    that mass over their width.  A factor 1 - 1e-6 covers the deposition's own approximations (~1e-13)."""
    code = PROFILES_CODE[profile] if profile in PROFILES_CODE else -1
    if code not in (_ls.GAUSSIAN, _ls.LORENTZ, _ls.VOIGT):
        return np.zeros(S.shape[1])
    x0 = ld.wavelength
    D = np.minimum(np.maximum(dg, gl), W)                                  # (nT, L)
    with np.errstate(divide="ignore", invalid="ignore"):
        pg = lambda a: np.where(dg > 0, erf(a * np.sqrt(np.log(2.0)) / np.where(dg > 0, dg, 1.0)), 1.0)  # noqa: E731
        pl = lambda a: np.where(gl > 0, np.arctan(a / np.where(gl > 0, gl, 1.0)) * (2.0 / np.pi), 1.0)  # noqa: E731
        P = pg(D) if code == _ls.GAUSSIAN else pl(D) if code == _ls.LORENTZ else pg(0.5 * D) * pl(0.5 * D)
    k1 = np.searchsorted(edges, x0 - D, side="right") - 1                 # edges[k1] <= x0 - D
    k2 = np.searchsorted(edges, x0 + D, side="left")                      # edges[k2] >= x0 + D
    inside = (D > 0) & (k1 >= 0) & (k2 <= edges.size - 1)
    width = edges[np.clip(k2, 0, edges.size - 1)] - edges[np.clip(k1, 0, edges.size - 1)]
    with np.errstate(divide="ignore", invalid="ignore"):
        f = np.where(inside & (width > 0), S * P / np.where(width > 0, width, 1.0), 0.0) / M[:, None]
    return (1.0 - 1e-6) * f.max(axis=0)
