"""Planck's law in a medium of refractive index n (Pegoraro & Parker 2006, eq. 6), evaluated stably.

Conventions
-----------
* Wavelengths are in m, temperatures in K, radiances per unit wavelength in W m^-2 sr^-1 m^-1.
* Pegoraro & Parker (2006) eq. 6 writes the blackbody spectral radiance in a medium of refractive index n as

      L_b(lambda, T) = C1 / (n^2 lambda^5 (exp(C2 / (n lambda T)) - 1)),   C1 = 2 h c^2,  C2 = h c / k,

  which is Siegel & Howell's form, in which ``lambda`` is the wavelength *in the medium*
  (lambda_medium = lambda_vacuum / n).  Derivation: in the medium the blackbody radiance per unit frequency is
  n^2 times its vacuum value, B_nu = n^2 2 h nu^3 / c^2 / (exp(h nu / k T) - 1) (Siegel & Howell, "Thermal
  Radiation Heat Transfer", 4th ed., ch. 1, Planck's law in a medium); with nu = c / (n lambda_medium) and
  |d nu / d lambda_medium| = c / (n lambda_medium^2) one gets exactly P&P eq. 6.  That is the default here
  (``wavelength_kind="medium"``).  flamespec's spectral grids are vacuum wavelengths; for those pass
  ``wavelength_kind="vacuum"``, which gives B_lambda0 = n^2 C1 / (lambda0^5 (exp(C2 / (lambda0 T)) - 1)).
  Both integrate over all wavelengths to n^2 sigma T^4 / pi, and both are n^2 times the vacuum Planck function
  at the same frequency (the invariant L / n^2 of the radiative transfer equation, P&P eq. 1).
* Shapes: the spectral axis is last.  When ``wavelength`` (or ``edges``) has at least one dimension, ``T`` gets a
  trailing axis, so ``T`` of shape (nT,) and wavelengths of shape (nlam,) give (nT, nlam); a scalar wavelength
  broadcasts plainly against ``T``.  ``n`` broadcasts against the *result* (a per-wavelength n of shape (nlam,)
  works as is; a per-point n of the shape of T must be passed as ``n[..., None]``).

References
----------
Pegoraro, V., Parker, S. G. (2006). Physically-Based Realistic Fire Rendering. Eurographics Workshop on Natural
Phenomena, eq. 6.
Siegel, R., Howell, J. R. (2002). Thermal Radiation Heat Transfer, 4th ed., Taylor & Francis, ch. 1 (Planck's
law in a medium of refractive index n; Wien's displacement law).
"""

from __future__ import annotations

import math

import numpy as np
from scipy.special import bernoulli, lambertw

from flamespec import constants as C
from flamespec.errors import ValidationError

__all__ = ["planck_radiance", "planck_radiance_band", "planck_peak_wavelength", "WIEN_X"]

#: Root of the Wien-displacement condition x = 5 (1 - exp(-x)), x = h c / (lambda k T) at the maximum of
#: B_lambda: x_w = 5 + W0(-5 exp(-5)) (Lambert W, principal branch); about 4.965.
WIEN_X: float = float(5.0 + lambertw(-5.0 * math.exp(-5.0)).real)

_WAVELENGTH_KINDS = ("medium", "vacuum")

# --- integral of x^3/(e^x - 1) --------------------------------------------------------------------------------
#: int_0^inf x^3 / (e^x - 1) dx = pi^4 / 15 (a pure number, Riemann zeta(4) Gamma(4))
_F_INF = math.pi**4 / 15.0
#: where the small-x (Bernoulli) series and the large-x (exp(-m x)) series of the integral are switched
_X_SPLIT = 2.0
_N_BERNOULLI = 40  # terms of the small-x series: error < (2/2pi)^40 ~ 1e-20 at x = 2
_N_TAIL = 26  # terms of the large-x series: error < exp(-2 * 26) ~ 3e-23 at x = 2
_B = bernoulli(_N_BERNOULLI)
_SERIES_COEF = np.array([_B[j] / (math.factorial(j) * (j + 3)) for j in range(_N_BERNOULLI + 1)])
# Gauss-Legendre quadrature in x for bins narrow in x (width dx <= _GL_MAX_DX), the order chosen by width.  The
# integrand x^3/(e^x - 1) is analytic apart from poles at x = 2 pi i m; for an interval of half-width h the
# Bernstein-ellipse parameter is rho >= 2 pi / h, and the factor e^-x contributes an error ~ h^(2N) / (2N)!:
#   dx <= 0.05 with N = 4:  < 1e-17;  dx <= 0.5 with N = 8:  < 1e-19;  dx <= 2 with N = 16:  < 1e-25
# (relative), i.e. every bin is exact to rounding (checked against N = 32 in the tests).  The bins of a grid
# refined around lines are far narrower (dx ~ 1e-5): there N = 2 suffices; measured against N = 16 over
# x in [1e-3, 600], its worst relative error is 4.6e-14 at dx = 1e-4 and falls as dx^4 below.
_GL_TIERS = tuple((dx_max, *np.polynomial.legendre.leggauss(order)) for dx_max, order in
                  ((1e-4, 2), (0.05, 4), (0.5, 8), (2.0, 16)))
_GL_MAX_DX = 2.0
#: above this x the integrand is evaluated through logarithms (exp(-x) would be denormal near x = 708)
_X_LOG = 600.0
_CHUNK = 1 << 18


def _gl_average(x_mid, h, log_pref, t, w):
    """sum_i w_i pref f(x_mid + h t_i), f(x) = x^3/(e^x - 1), pref = exp(log_pref): the bin average / 1."""
    xs = x_mid[:, None] + h[:, None] * t[None, :]
    direct = x_mid + h < _X_LOG
    if np.all(direct):              # the common case: no gather and scatter of the selection (same numbers)
        return np.exp(log_pref) * ((xs * xs * xs / np.expm1(xs)) @ w)
    out = np.empty(x_mid.shape)
    if np.any(direct):
        xd = xs[direct]
        out[direct] = np.exp(log_pref[direct]) * ((xd * xd * xd / np.expm1(xd)) @ w)
    far = ~direct
    if np.any(far):
        xf = xs[far]
        with np.errstate(under="ignore"):
            g = log_pref[far][:, None] + 3.0 * np.log(xf) - xf
            out[far] = (np.exp(g) / (-np.expm1(-xf))) @ w
    return out


def _check_T(T) -> np.ndarray:
    T = np.asarray(T, dtype=float)
    if not np.all(np.isfinite(T)) or np.any(T < 0):
        raise ValidationError("temperature T must be finite and >= 0 K (got negative, NaN or inf values)")
    return T


def _check_n(n) -> np.ndarray:
    n = np.asarray(n, dtype=float)
    if not np.all(np.isfinite(n)) or np.any(n <= 0):
        raise ValidationError("refractive index n must be finite and > 0")
    return n


def _check_kind(wavelength_kind: str) -> None:
    if wavelength_kind not in _WAVELENGTH_KINDS:
        raise ValidationError(f"wavelength_kind must be one of {_WAVELENGTH_KINDS}, got {wavelength_kind!r}")


def planck_radiance(wavelength, T, n=1.0, wavelength_kind: str = "medium") -> np.ndarray:
    """Blackbody spectral radiance per unit wavelength in a medium of refractive index n.

    L = 2 h c^2 / (n^2 lambda^5) / (exp(h c / (n lambda k T)) - 1)  for a wavelength in the medium (default), or
    L = n^2 2 h c^2 / lambda0^5 / (exp(h c / (lambda0 k T)) - 1)     for a vacuum wavelength lambda0.

    Finite and exact for every x = h c / (n lambda k T) >= 0: ``expm1`` at small x (the Rayleigh-Jeans end,
    without cancellation), exp(-x) / (1 - exp(-x)) at large x (no overflow; underflows cleanly to 0).  T = 0 gives
    0 exactly.

    Parameters
    ----------
    wavelength : array_like
        Wavelength [m], > 0 (in the medium, or in vacuum: see ``wavelength_kind``).  Spectral axis last.
    T : array_like
        Temperature [K], finite and >= 0.  Gets a trailing axis when ``wavelength`` is not a scalar.
    n : array_like, optional
        Refractive index of the medium (dimensionless, > 0), broadcast against the result.  Default 1.
    wavelength_kind : {"medium", "vacuum"}
        Whether ``wavelength`` is the wavelength in the medium (P&P eq. 6) or in vacuum.

    Returns
    -------
    numpy.ndarray
        Spectral radiance [W m^-2 sr^-1 m^-1], shape ``T.shape + wavelength.shape`` (broadcast).

    Raises
    ------
    ValueError
        T negative, NaN or inf; wavelength <= 0 or not finite; n <= 0.

    References
    ----------
    Pegoraro & Parker (2006), eq. 6; Siegel & Howell (2002), ch. 1 (Planck's law in a medium).
    """
    _check_kind(wavelength_kind)
    lam = np.asarray(wavelength, dtype=float)
    if not np.all(np.isfinite(lam)) or np.any(lam <= 0):
        raise ValidationError("wavelength must be finite and > 0 m")
    T = _check_T(T)
    n = _check_n(n)
    if lam.ndim:
        T = T[..., np.newaxis]
    n_x = n if wavelength_kind == "medium" else np.ones_like(n)
    # C1 / (n^2 lambda^5) for the medium form; n^2 C1 / lambda^5 for the vacuum form
    n2 = n**-2 if wavelength_kind == "medium" else n**2
    hot = T > 0
    T_safe = np.where(hot, T, 1.0)
    x = C.c2 / (n_x * lam * T_safe)
    with np.errstate(under="ignore", over="ignore"):
        log_pre = math.log(C.c1L) + np.log(n2) - 5.0 * np.log(lam)
        # large x: exp(log_pre - x) / (1 - exp(-x)) keeps the product representable as long as possible
        big = np.exp(log_pre - np.maximum(x, 1.0)) / (-np.expm1(-np.maximum(x, 1.0)))
        small = np.exp(log_pre) / np.expm1(np.minimum(x, 1.0))
    out = np.where(x <= 1.0, small, big)
    return np.where(hot, out, 0.0)


def _F_small(x: np.ndarray) -> np.ndarray:
    """int_0^x t^3/(e^t - 1) dt by its Bernoulli series, for 0 <= x < 2 pi (used for x < 2)."""
    # sum_j B_j x^(j+3) / (j! (j+3)); Horner in x
    acc = np.zeros_like(x)
    for coef in _SERIES_COEF[::-1]:
        acc = acc * x + coef
    return acc * x**3


def _H_tail(x: np.ndarray) -> np.ndarray:
    """exp(x) int_x^inf t^3/(e^t - 1) dt = sum_m exp(-(m-1) x) (x^3/m + 3 x^2/m^2 + 6 x/m^3 + 6/m^4), x >= 2.

    The factor exp(-x) is kept apart so that callers can fold it into a logarithm (no denormals at x > 708).
    """
    # beyond x = 1e100 (T -> 0) H ~ x^3 would overflow; callers multiply it by exp(-x) = 0, so a capped x
    # gives the exact limit (zero radiance) with finite intermediates
    x = np.minimum(x, 1e100)
    acc = np.zeros_like(x)
    with np.errstate(under="ignore"):
        for m in range(1, _N_TAIL + 1):
            acc = acc + np.exp(-(m - 1) * x) * (((x / m + 3.0 / m**2) * x + 6.0 / m**3) * x + 6.0 / m**4)
    return acc


def _log_integral_x3_over_expm1(xa: np.ndarray, xb: np.ndarray) -> np.ndarray:
    """log of int_xa^xb t^3 / (e^t - 1) dt, for xb - xa > 2 (wide intervals; no catastrophic cancellation)."""
    out = np.empty_like(xa)
    both_big = xa >= _X_SPLIT
    xa_b, xb_b = xa[both_big], xb[both_big]
    with np.errstate(under="ignore"):
        # G(xa) - G(xb) = exp(-xa) (H(xa) - exp(-(xb - xa)) H(xb))
        out[both_big] = -xa_b + np.log(_H_tail(xa_b) - np.exp(-(xb_b - xa_b)) * _H_tail(xb_b))
        mixed = ~both_big
        # here xa < 2 and xb > xa + 2 >= 2
        xa_m, xb_m = xa[mixed], xb[mixed]
        out[mixed] = np.log((_F_INF - np.exp(-xb_m) * _H_tail(xb_m)) - _F_small(xa_m))
    return out


def _band_average_flat(lo_b, hi_b, T_b, nx_b, n2_b) -> np.ndarray:
    """planck_radiance_band on flat, broadcast arrays (one chunk)."""
    out = np.zeros(lo_b.shape)
    hot = T_b > 0
    every = bool(np.all(hot))       # the common case: the chunk itself, no gather (same numbers)
    if every or np.any(hot):
        lo_h, hi_h, T_h, nx_h, n2_h = ((lo_b, hi_b, T_b, nx_b, n2_b) if every else
                                       (lo_b[hot], hi_b[hot], T_b[hot], nx_b[hot], n2_b[hot]))
        a = C.c2 / (nx_h * T_h)  # x = a / lambda  [m]
        dx = a * ((hi_h - lo_h) / (lo_h * hi_h))
        x_mid = a * ((lo_h + hi_h) / (2.0 * lo_h * hi_h))
        res = np.empty_like(lo_h)
        narrow = dx <= _GL_MAX_DX
        if np.any(narrow):
            # avg = C1 n^2 T^4 / C2^4 * h * sum_i w_i f(x_i) / (hi - lo) = pref * sum_i w_i f(x_i),
            # pref = C1 n^2 T^3 / (2 n_x C2^3 lo hi)
            log_pref = (np.log(C.c1L * n2_h / (2.0 * nx_h)) - np.log(lo_h) - np.log(hi_h)
                        + 3.0 * np.log(T_h / C.c2))
            lower = 0.0
            for dx_max, t, w in _GL_TIERS:
                sel = narrow & (dx > lower) & (dx <= dx_max) if lower > 0 else narrow & (dx <= dx_max)
                if np.any(sel):
                    res[sel] = _gl_average(x_mid[sel], 0.5 * dx[sel], log_pref[sel], t, w)
                lower = dx_max
        wide = ~narrow
        if np.any(wide):
            xa = a[wide] / hi_h[wide]
            xb = a[wide] / lo_h[wide]
            log_int = _log_integral_x3_over_expm1(xa, xb)
            Tw = T_h[wide]
            with np.errstate(under="ignore"):
                res[wide] = np.exp(np.log(C.c1L * n2_h[wide]) + 4.0 * np.log(Tw / C.c2) + log_int
                                   - np.log(hi_h[wide] - lo_h[wide]))
        if every:
            return res
        out[hot] = res
    return out


def planck_radiance_band(edges, T, n=1.0, wavelength_kind: str = "medium") -> np.ndarray:
    """Exact average of the Planck spectral radiance over each wavelength bin.

    avg_b = (1 / (lambda_{b+1} - lambda_b)) int_{lambda_b}^{lambda_{b+1}} L(lambda, T) d lambda.

    With x = h c / (n lambda k T) the integral is C1 n^2 T^4 / C2^4 int_{x(lambda_{b+1})}^{x(lambda_b)}
    x^3 / (e^x - 1) dx.  Bins narrow in x (width <= 2) use 4- to 16-point Gauss-Legendre in x with the width computed
    from the edges without cancellation (quadrature error below rounding, see the module source); wider bins
    use the analytic integral, the Bernoulli series for x < 2 and the series sum_m e^{-m x} (x^3/m + 3x^2/m^2 +
    6x/m^3 + 6/m^4) for x >= 2 (truncation error < 1e-18 relative).  Measured relative error < 1e-13 (against 32-point Gauss-Legendre and adaptive quadrature).
    A bin of zero width returns the point value.

    Parameters
    ----------
    edges : array_like
        Bin edges [m], shape (..., nbins + 1), non-decreasing along the last axis, > 0.
    T : array_like
        Temperature [K], finite and >= 0; gets a trailing axis (result shape T.shape + (nbins,) when edges is 1-D).
    n : array_like, optional
        Refractive index (dimensionless, > 0), broadcast against the result.
    wavelength_kind : {"medium", "vacuum"}
        As in :func:`planck_radiance`.

    Returns
    -------
    numpy.ndarray
        Bin-averaged spectral radiance [W m^-2 sr^-1 m^-1], spectral axis last.

    References
    ----------
    Pegoraro & Parker (2006), eq. 6; Siegel & Howell (2002), ch. 1 (blackbody fractions F_{0-lambda T},
    series expansions of the integral of x^3/(e^x - 1)).
    """
    _check_kind(wavelength_kind)
    e = np.asarray(edges, dtype=float)
    if e.ndim < 1 or e.shape[-1] < 2:
        raise ValidationError("edges must have at least two entries along the last axis")
    if not np.all(np.isfinite(e)) or np.any(e <= 0):
        raise ValidationError("edges must be finite and > 0 m")
    if np.any(np.diff(e, axis=-1) < 0):
        raise ValidationError("edges must be non-decreasing along the last axis")
    T = _check_T(T)
    n = _check_n(n)
    lo, hi = e[..., :-1], e[..., 1:]
    T = T[..., np.newaxis]
    n_x = n if wavelength_kind == "medium" else np.ones_like(n)
    n2 = n**2  # C1 n^2 T^4 / C2^4 for both kinds
    shape = np.broadcast_shapes(T.shape, lo.shape, n.shape)
    lo_b, hi_b = np.broadcast_to(lo, shape).ravel(), np.broadcast_to(hi, shape).ravel()
    T_b = np.broadcast_to(T, shape).ravel()
    nx_b = np.broadcast_to(n_x, shape).ravel()
    n2_b = np.broadcast_to(n2, shape).ravel()
    # in chunks of 2^18 elements: the dozen temporaries per element stay in cache (a refined grid of 3e4 bins
    # at 1024 temperatures is 3e7 elements, 250 MB per temporary)
    out = np.empty(lo_b.shape)
    for i in range(0, out.size, _CHUNK):
        sl = slice(i, i + _CHUNK)
        out[sl] = _band_average_flat(lo_b[sl], hi_b[sl], T_b[sl], nx_b[sl], n2_b[sl])
    return out.reshape(shape)


def planck_peak_wavelength(T, n=1.0, wavelength_kind: str = "medium") -> np.ndarray:
    """Wavelength of the maximum of the blackbody spectral radiance per unit wavelength (Wien's displacement law).

    lambda_max = b / (n T) in the medium, or b / T as a vacuum wavelength, with b = h c / (k x_w) and x_w the
    root of x = 5 (1 - e^-x), x_w = 5 + W0(-5 e^-5) (:data:`WIEN_X`).

    Parameters
    ----------
    T : array_like
        Temperature [K], > 0.
    n : array_like, optional
        Refractive index (dimensionless).
    wavelength_kind : {"medium", "vacuum"}
        As in :func:`planck_radiance`.

    Returns
    -------
    numpy.ndarray
        Peak wavelength [m].

    References
    ----------
    Siegel & Howell (2002), ch. 1 (Wien's displacement law); Pegoraro & Parker (2006), eq. 6.
    """
    _check_kind(wavelength_kind)
    T = _check_T(T)
    if np.any(T == 0):
        raise ValidationError("the peak wavelength of a blackbody at T = 0 K is undefined")
    n = _check_n(n)
    b = C.c2 / WIEN_X
    return b / (T * n) if wavelength_kind == "medium" else b / T * np.ones_like(n)
