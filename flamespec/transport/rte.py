"""The segment update of the radiative transfer equation, written once for both back ends.

Along a ray through an absorbing-emitting, non-scattering medium the radiance obeys
``dL/ds = -kappa L + j`` (Pegoraro & Parker 2006, P&P eq. 1 without scattering).  Over a segment of length
``ds`` on which ``kappa`` and ``j`` are constant the exact solution is (P&P eq. 3)

    L(s + ds) = L(s) exp(-kappa ds) + (j / kappa) (1 - exp(-kappa ds)).

Marching front to back (from the eye into the medium) we accumulate the radiance already collected ``L``
and the transmittance from the eye ``T_acc``:

    L     <- L + T_acc * j * ds * phi(kappa ds)
    T_acc <- T_acc * exp(-kappa ds)

with ``phi(tau) = (1 - exp(-tau)) / tau`` (a Taylor series for small tau, so the source term never divides by
a vanishing ``kappa``: for ``kappa = 0`` it is exactly ``j ds``, pure emission).  One ``exp`` per channel and
step gives both the transmittance and phi.

Every function here is pure arithmetic on numpy ufuncs, so it works element-wise on numpy arrays (the
reference back end) and on scalars inside ``numba.njit`` code: the numba kernels are compiled from these very
function objects by :mod:`flamespec.transport.kernels` (the only exception, :func:`segment_update_thin`, is a
scalar variant built from the same pieces).  The kernels of many channels bind :func:`exp_phi` to the
libm-free :func:`flamespec.transport.fastexp.exp_phi_fast` (exp and phi from one polynomial, a few ulp of
``numpy.exp`` and of the phi series, tested to 1e-15 relative), so the two back ends agree to ~1e-15 relative
per segment.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["phi", "phi_series", "phi_closed", "exp_neg", "exp_phi", "segment_transmittance", "segment_source",
           "segment_accumulate", "segment_update", "segment_update_thin", "segment_update_series", "segment_update_optical", "is_thin", "is_short", "segment_update_short", "phi_series_short", "TAU_SHORT", "thin_series", "thin_parts", "series_holds", "segment_end", "segment_midpoint",
           "add_background", "TAU_SERIES"]

#: Below this optical depth :func:`phi` uses its Taylor series (8 terms, truncation error < tau^8/9! <
#: 3e-18); above it the closed form ``(1 - e) / tau`` with ``e = exp(-tau)``, whose subtraction is exact
#: (Sterbenz) so the relative error is <= ulp(1)/tau < 4e-15.  One exponential serves both phi and the
#: transmittance (the costly part of a march step).
TAU_SERIES = 1.0 / 32.0


def exp_neg(tau):
    """``exp(-tau)``, the attenuation factor of a segment of optical depth ``tau`` (Beer-Lambert; P&P eq. 3).

    The reference (numpy's / libm's ``exp``); the vectorised numba channel loop binds this name to
    :func:`flamespec.transport.fastexp.exp_neg_fast` instead (agreement: a few ulp, < 1e-15 relative)."""
    return np.exp(-tau)


#: Taylor coefficients ``1/(n+1)!``, n = 0..7, of ``phi(x) = sum_n (-x)^n / (n+1)!``.
_PHI_C = tuple(1.0 / math.factorial(n + 1) for n in range(8))
_P0, _P1, _P2, _P3, _P4, _P5, _P6, _P7 = _PHI_C


def phi_series(x):
    """Taylor series of ``phi(x) = (1 - exp(-x)) / x`` to 8 terms, for ``0 <= x <= TAU_SERIES``:
    ``1 - x/2 + x^2/6 - x^3/24 + x^4/120 - x^5/720 + x^6/5040 - x^7/40320`` (P&P eq. 3, source term), in
    Estrin's scheme (pairs of terms, then powers x^2 and x^4: a dependency chain of 4 multiply-adds instead of
    Horner's 8, so the kernels' thin-segment update waits less; Knuth, TAOCP vol. 2, 4.6.4)."""
    x2 = x * x
    return (_P0 - _P1 * x) + x2 * (_P2 - _P3 * x) + (x2 * x2) * ((_P4 - _P5 * x) + x2 * (_P6 - _P7 * x))


def phi_closed(tau, e):
    """Closed form ``phi(tau) = (1 - e) / tau`` given ``e = exp(-tau)``, for ``tau >= TAU_SERIES`` (P&P eq. 3;
    the denominator is clamped at TAU_SERIES so the expression stays finite where it is not selected)."""
    return (1.0 - e) / np.maximum(tau, TAU_SERIES)


def _phi_from(tau, e):
    """phi(tau) given ``e = exp(-tau)``: series below :data:`TAU_SERIES`, closed form above (branch-free,
    so it works on numpy arrays and on numba scalars alike; both branches are finite for all tau >= 0)."""
    small = (tau < TAU_SERIES) * 1.0
    return small * phi_series(np.minimum(tau, TAU_SERIES)) + (1.0 - small) * phi_closed(tau, e)


def phi(tau):
    """The emission factor ``phi(tau) = (1 - exp(-tau)) / tau``, stable for all ``tau >= 0``.

    Parameters
    ----------
    tau : float or ndarray
        Optical depth of a segment, ``kappa * ds`` (dimensionless, >= 0).

    Returns
    -------
    float or ndarray
        phi(tau) in (0, 1]; phi(0) = 1 exactly; relative error < 4e-15 for every tau >= 0 (Taylor series
        below ``TAU_SERIES``, closed form above; see :data:`TAU_SERIES`), finite up to tau = inf (-> 0).

    References
    ----------
    Pegoraro, V., Parker, S. G. (2006). Physically-Based Realistic Fire Rendering. Eurographics Workshop on
    Natural Phenomena, P&P eq. 3 (P&P eq. 3: the exact segment solution whose source term is ``j ds phi(kappa ds)``).
    """
    return _phi_from(tau, exp_neg(tau))


def exp_phi(tau):
    """The pair every segment update needs: ``e = exp(-tau)`` and ``phi(tau)`` (P&P eq. 3), the reference form
    (:func:`exp_neg`, then the phi series or closed form from ``e``).  The vectorised numba channel loop binds
    this name to :func:`flamespec.transport.fastexp.exp_phi_fast`, which takes both from one polynomial
    (agreement: a few ulp, tested to 1e-14 relative)."""
    e = exp_neg(tau)
    return e, _phi_from(tau, e)


def segment_transmittance(kappa, ds):
    """Transmittance ``exp(-kappa ds)`` of a homogeneous segment (Beer-Lambert; P&P eq. 3).

    Parameters
    ----------
    kappa : float or ndarray
        Absorption coefficient [m^-1], >= 0.
    ds : float or ndarray
        Segment length [m], >= 0.

    Returns
    -------
    float or ndarray
        Transmittance (dimensionless) in [0, 1].
    """
    return exp_neg(kappa * ds)


def segment_source(kappa, j, ds):
    """Radiance emitted by a homogeneous segment towards its near end, ``(j/kappa)(1 - exp(-kappa ds))``.

    Computed as ``j ds phi(kappa ds)``: exact and finite for ``kappa = 0`` (gives ``j ds``).

    Parameters
    ----------
    kappa : float or ndarray
        Absorption coefficient [m^-1], >= 0.
    j : float or ndarray
        Emission coefficient [radiance units per m, e.g. W m^-3 sr^-1 m^-1 for spectral radiance].
    ds : float or ndarray
        Segment length [m].

    Returns
    -------
    float or ndarray
        Radiance [same units as ``j * ds``].

    References
    ----------
    Pegoraro & Parker (2006), P&P eq. 3.
    """
    return j * ds * phi(kappa * ds)


def segment_accumulate(L, T_acc, j, ds, p, e):
    """Front-to-back compositing of one segment given ``p = phi(tau)`` and ``e = exp(-tau)`` (P&P eq. 3):
    ``(L + T_acc j ds p, T_acc e)``."""
    return L + T_acc * (j * ds * p), T_acc * e


def segment_update(L, T_acc, kappa, j, ds):
    """One front-to-back step of the RTE: add a segment's emission, attenuate the transmittance.

    Parameters
    ----------
    L : float or ndarray
        Radiance collected so far between the eye and the segment [radiance units].
    T_acc : float or ndarray
        Transmittance from the eye to the near end of the segment (dimensionless).
    kappa : float or ndarray
        Absorption coefficient on the segment [m^-1], >= 0.
    j : float or ndarray
        Emission coefficient on the segment [radiance units m^-1].
    ds : float or ndarray
        Segment length [m], >= 0.

    Returns
    -------
    L_new, T_new : float or ndarray
        ``L + T_acc * j ds phi(kappa ds)`` and ``T_acc * exp(-kappa ds)``.

    References
    ----------
    Pegoraro & Parker (2006), P&P eq. 3, applied front to back (the usual volume-rendering compositing order).
    """
    tau = kappa * ds
    e, p = exp_phi(tau)
    return segment_accumulate(L, T_acc, j, ds, p, e)


def segment_update_series(L, T_acc, kappa, j, ds):
    """:func:`segment_update` for a segment known to be thin (``kappa ds < TAU_SERIES``): ``p = phi_series(tau)``
    and ``exp(-tau) = 1 - tau p`` (within ~1 ulp of ``exp(-tau)``: ``tau p <= 1/32``), no exponential (P&P eq. 3).
    The kernels' many-channel loop uses its form :func:`segment_update_optical` on samples whose optical-depth
    bound :func:`is_thin` holds for every channel (branch-free, so the loop vectorises); the reference is
    :func:`segment_update` (agreement tested)."""
    tau = kappa * ds
    p = phi_series(tau)
    return segment_accumulate(L, T_acc, j, ds, p, 1.0 - tau * p)


def segment_update_optical(L, T_acc, tau, jds):
    """:func:`segment_update_series` given the segment's optical depth ``tau = kappa ds`` and emitted radiance
    ``jds = j ds`` (thin: ``tau < TAU_SERIES``): ``(L + T_acc jds phi(tau), T_acc (1 - tau phi(tau)))`` (P&P eq. 3)."""
    p = phi_series(tau)
    return segment_accumulate(L, T_acc, jds, 1.0, p, 1.0 - tau * p)


#: Below this optical depth the phi series to its x^3 term, :func:`phi_series_short`, is exact to double
#: precision: the series alternates with decreasing terms, so dropping the terms from x^4/5! on changes phi
#: (~1) by less than x^4/120 <= 2^-53 (half an ulp of 1) for x <= (120 * 2^-53)^(1/4) = 3.4e-4.
TAU_SHORT = (120.0 * 2.0 ** -53) ** 0.25


def phi_series_short(x):
    """:func:`phi_series` to 4 terms, ``1 - x/2 + x^2/6 - x^3/24`` (Estrin's scheme), for ``0 <= x <= TAU_SHORT``,
    where the dropped terms are below half an ulp of phi (see :data:`TAU_SHORT`; P&P eq. 3)."""
    return (_P0 - _P1 * x) + (x * x) * (_P2 - _P3 * x)


def segment_update_short(L, T_acc, tau, jds):
    """:func:`segment_update_optical` for ``tau <= TAU_SHORT`` with :func:`phi_series_short` (the same result to
    rounding, half the series' multiply-adds; the kernels' channel loop on samples whose optical-depth bound
    :func:`is_short` holds for every channel; P&P eq. 3)."""
    p = phi_series_short(tau)
    return segment_accumulate(L, T_acc, jds, 1.0, p, 1.0 - tau * p)


def is_short(kappa_bound, ds):
    """Whether a segment of length ``ds`` whose absorption is at most ``kappa_bound`` [m^-1] in every channel
    has ``kappa_bound ds <= TAU_SHORT`` (:func:`segment_update_short` applies)."""
    return kappa_bound * ds <= TAU_SHORT


def is_thin(kappa_bound, ds):
    """Whether a segment of length ``ds`` whose absorption is at most ``kappa_bound`` [m^-1] in every channel is
    thin for all of them: ``kappa_bound ds < TAU_SERIES`` (:func:`segment_update_series` applies)."""
    return kappa_bound * ds < TAU_SERIES


def segment_update_thin(L, T_acc, kappa, j, ds):
    """:func:`segment_update` for scalars (the numba three-channel path), without an ``exp`` on thin segments.

    For ``tau < TAU_SERIES`` the series ``p = phi_series(tau)`` also gives the transmittance through the
    identity ``exp(-tau) = 1 - tau phi(tau)`` (``tau p <= 1/32``, so the subtraction loses nothing: within
    ~1 ulp of ``exp(-tau)``); thicker segments use :func:`exp_neg` and :func:`phi_closed`.  P&P eq. 3.
    Scalars only (a Python ``if``); the reference is :func:`segment_update` (agreement tested to 1e-14).
    """
    tau = kappa * ds
    if series_holds(tau):
        p, e = thin_series(tau)
    else:
        e = exp_neg(tau)
        p = phi_closed(tau, e)
    return segment_accumulate(L, T_acc, j, ds, p, e)


def thin_series(tau):
    """The thin-segment pair of :func:`segment_update_thin`: ``p = phi_series(tau)`` and the transmittance
    ``1 - tau p`` (= ``exp(-tau)`` within ~1 ulp for ``tau < TAU_SERIES``; P&P eq. 3)."""
    p = phi_series(tau)
    return p, 1.0 - tau * p


def thin_parts(tau, p_series, e_series):
    """``(phi(tau), exp(-tau))`` as :func:`segment_update_thin` picks them, given :func:`thin_series` of ``tau``
    computed beforehand (the batched kernel computes it for every sample, branch-free): the series pair below
    :data:`TAU_SERIES`, else :func:`exp_neg` and :func:`phi_closed` (P&P eq. 3).  Scalars only."""
    if series_holds(tau):
        return p_series, e_series
    e = exp_neg(tau)
    return phi_closed(tau, e), e


def series_holds(tau):
    """Whether a segment of optical depth ``tau`` takes the series pair of :func:`thin_series` in
    :func:`thin_parts` and :func:`segment_update_thin`: ``tau < TAU_SERIES``."""
    return tau < TAU_SERIES


def segment_end(t_near, t_far, offset, k, ds):
    """Far end of the k-th march segment (k >= 1) of a ray crossing the box over ``[t_near, t_far]``.

    The march splits ``[t_near, t_far]`` at ``t_near + (offset + m) ds`` for m = 0, 1, ...: segment 1 is the
    jittered partial step ``[t_near, t_near + offset ds]`` (empty when offset = 0), then full steps of
    ``ds``, and the last segment ends exactly at the box exit.  Both back ends use this one formula, so they
    visit identical segments (stratified jitter against banding; P&P section 5).

    Parameters
    ----------
    t_near, t_far : float or ndarray
        Ray parameters of box entry and exit [m] (unit directions).
    offset : float or ndarray
        Jitter offset in [0, 1) (fraction of a step).
    k : int
        Segment number, >= 1.
    ds : float
        Step length [m].

    Returns
    -------
    float or ndarray
        ``min(t_near + (offset + k - 1) ds, t_far)`` [m]; segment k is ``[segment_end(k-1), segment_end(k)]``
        with ``segment_end(0) = t_near``.
    """
    return np.minimum(t_near + (offset + k - 1) * ds, t_far)


def segment_midpoint(a, b):
    """Midpoint ``(a + b) / 2`` of a segment, where its coefficients are sampled (midpoint rule, P&P eq. 3 with
    coefficients constant on the segment)."""
    return 0.5 * (a + b)


def add_background(L, T_acc, background):
    """Radiance at the eye with the background behind the medium: ``L + T_acc L_bg`` (formal solution of the
    RTE, P&P eq. 2)."""
    return L + T_acc * background
