"""Colorimetry: spectral radiance -> absolute CIE 1931 XYZ, chromaticity and dominant wavelength.

spectral radiance (bin averages) --CIE 1931 2 degree CMFs, exact bin integrals, K_m = 683 lm/W--> absolute XYZ
[cd m^-2] (the input of P&P eq. 13's adaptation, which is :mod:`flamespec.render.display`).

Conventions: wavelengths in m (bin edges, spectral axis last); radiance in W m^-2 sr^-1 m^-1; XYZ absolute, Y a
luminance in cd m^-2; colour channels on the last axis.

References
----------
``CIE 015:2004`` (CIE 1931 standard observer; absolute luminance with K_m = 683 lm W^-1; dominant wavelength);
``P&P 2006`` §3.6; ``colour-science`` (the tabulated CMFs and white points).
"""

from __future__ import annotations

import importlib
from functools import lru_cache

import numpy as np

from flamespec import constants as C
from flamespec.errors import ValidationError
from flamespec.optics.cie_data import CMFS_NAME, cie_array

__all__ = ["cmf_bin_weights", "spectral_to_XYZ", "radiance_to_XYZ", "xy_from_XYZ", "dominant_wavelength", "luminance",
           "whitepoint_xy", "colour_science", "CMFS_NAME"]


@lru_cache(maxsize=None)
def colour_science(module: str = "colour"):
    """colour-science (or one of its modules, e.g. ``"colour.appearance.hunt"``), imported on first use.

    The one deliberate function-level import of the library: colour-science takes ~1 s to import, and the
    spectroscopy commands (``flamespec lines``, ``partition``) that never need colorimetry should start in 0.2 s.
    """
    return importlib.import_module(module)


_NM = 1e-9


@lru_cache(maxsize=1)
def _cmf_table():
    """(wavelengths [m], CMF values (N, 3), cumulative integral at the nodes [m]) of the CIE 1931 2 degree CMFs
    (colour-science's table, bundled: :mod:`flamespec.optics.cie_data`, so a render does not import colour-science)."""
    lam = cie_array("cmf_wavelength_nm") * _NM
    val = np.array(cie_array("cmf_values"))
    cum = np.concatenate([np.zeros((1, 3)), np.cumsum(0.5 * (val[1:] + val[:-1]) * np.diff(lam)[:, None], axis=0)])
    for a in (lam, val, cum):
        a.setflags(write=False)
    return lam, val, cum


def whitepoint_xy(name: str = "D65") -> np.ndarray:
    """Chromaticity of a CIE white point for the CIE 1931 observer: "D65" (colour-science's table) or "E".

    References
    ----------
    CIE 015:2004, Table T.3 (D65); the equal-energy illuminant E has x = y = 1/3.
    """
    if name == "E":
        return np.array([1.0 / 3.0, 1.0 / 3.0])
    if name == "D65":
        return np.array(cie_array("d65_xy"))        # colour-science's value, bundled (cie_data)
    try:                                            # any other CIE illuminant: colour-science's table itself
        return np.asarray(colour_science().CCS_ILLUMINANTS[CMFS_NAME][name], dtype=float).copy()
    except KeyError:
        raise ValidationError(f"unknown white point {name!r}; expected 'D65', 'E' or an xy pair") from None


def _cumulative_cmf(x: np.ndarray) -> np.ndarray:
    """int_{-inf}^{x} cmf(lambda) d lambda [m] of the linearly interpolated CMFs (zero outside the table)."""
    lam, val, cum = _cmf_table()
    i = np.clip(np.searchsorted(lam, x, side="right") - 1, 0, lam.size - 2)
    h = lam[i + 1] - lam[i]
    u = np.clip(x - lam[i], 0.0, h)[..., None]
    c0, c1 = val[i], val[i + 1]
    F = cum[i] + c0 * u + (c1 - c0) * (u * u) / (2.0 * h[..., None])
    F = np.where((x < lam[0])[..., None], 0.0, F)
    return F


def cmf_bin_weights(edges) -> np.ndarray:
    """Integrals of the CIE 1931 2 degree colour-matching functions over wavelength bins.

    w[b, j] = int_{edges[b]}^{edges[b+1]} cmf_j(lambda) d lambda, with the CMFs (colour-science's 1 nm table,
    360-830 nm) interpolated linearly and zero outside the table.  Integrated exactly, not point-sampled, so a
    bin narrower than 1 nm (an atomic line) is weighted correctly.

    Parameters
    ----------
    edges : array_like
        Bin edges [m], shape (nbins + 1,), non-decreasing.

    Returns
    -------
    numpy.ndarray
        Weights [m], shape (nbins, 3) (x-bar, y-bar, z-bar).  XYZ = K_m * radiance_bin_averages @ w.

    References
    ----------
    CIE 015:2004 (CIE 1931 standard observer); Pegoraro & Parker (2006), §3.6.
    """
    e = np.asarray(edges, dtype=float)
    if e.ndim != 1 or e.size < 2:
        raise ValidationError("edges must be a 1-D array of at least two bin edges [m]")
    if not np.all(np.isfinite(e)) or np.any(np.diff(e) < 0):
        raise ValidationError("edges must be finite and non-decreasing")
    F = _cumulative_cmf(e)
    return np.maximum(F[1:] - F[:-1], 0.0)  # the CIE 1931 CMFs are >= 0; removes rounding below zero


def spectral_to_XYZ(radiance, edges) -> np.ndarray:
    """Absolute CIE 1931 XYZ of a spectrum given as bin-averaged spectral radiance.

    X = K_m int L(lambda) x-bar(lambda) d lambda, etc., with K_m = 683 lm W^-1 (:data:`flamespec.constants.K_m`),
    evaluated as K_m sum_b L_b w_b with the bin integrals w_b of :func:`cmf_bin_weights`.  No normalisation to
    Y = 100 (the trap of ``colour.sd_to_XYZ`` for emitters): Y is a luminance in cd m^-2.

    Parameters
    ----------
    radiance : array_like
        Bin-averaged spectral radiance [W m^-2 sr^-1 m^-1], shape (..., nbins).
    edges : array_like
        Bin edges [m], shape (nbins + 1,).

    Returns
    -------
    numpy.ndarray
        XYZ, shape (..., 3); Y in cd m^-2.

    References
    ----------
    CIE 015:2004; Pegoraro & Parker (2006), §3.6.
    """
    L = np.asarray(radiance, dtype=float)
    w = cmf_bin_weights(edges)
    if L.shape[-1] != w.shape[0]:
        raise ValidationError(f"radiance has {L.shape[-1]} bins on its last axis but edges define {w.shape[0]}")
    return radiance_to_XYZ(L, w)


def xy_from_XYZ(XYZ, black_xy=None) -> np.ndarray:
    """CIE 1931 chromaticity x = X/(X+Y+Z), y = Y/(X+Y+Z).

    Parameters
    ----------
    XYZ : array_like
        Shape (..., 3).
    black_xy : array_like, optional
        Chromaticity returned where X + Y + Z = 0 (default: D65, x = 0.3127, y = 0.3290, as colour-science does).

    Returns
    -------
    numpy.ndarray
        xy, shape (..., 2).

    References
    ----------
    CIE 015:2004.
    """
    XYZ = np.asarray(XYZ, dtype=float)
    s = XYZ.sum(axis=-1, keepdims=True)
    fill = whitepoint_xy("D65") if black_xy is None else np.asarray(black_xy, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        xy = XYZ[..., :2] / np.where(s != 0, s, 1.0)
    return np.where(s != 0, xy, fill)


def dominant_wavelength(xy, whitepoint="D65") -> np.ndarray:
    """Dominant wavelength of a chromaticity, relative to a white point, on the CIE 1931 2 degree spectral locus.

    Parameters
    ----------
    xy : array_like
        Chromaticity, shape (..., 2).
    whitepoint : {"D65", "E"} or array_like
        White point: D65 (the display's white, default), E (x = y = 1/3, the natural white of an emitter's
        spectrum), or an explicit xy.

    Returns
    -------
    numpy.ndarray
        Dominant wavelength [m] (vacuum/table wavelength of the CMFs); negative for purples, where it is minus the
        complementary wavelength (colour-science's convention).

    References
    ----------
    CIE 015:2004, dominant wavelength; colour-science ``colour.dominant_wavelength``.
    """
    wp = whitepoint_xy(whitepoint) if isinstance(whitepoint, str) else np.asarray(whitepoint, dtype=float)
    xy = np.asarray(xy, dtype=float)
    wl, _, _ = colour_science().dominant_wavelength(xy, wp, colour_science().MSDS_CMFS[CMFS_NAME])
    wl = np.asarray(wl, dtype=float)
    refined = np.vectorize(lambda w, x, y: _refine_dominant(w, np.array([x, y]), wp), otypes=[float])
    return refined(wl, xy[..., 0], xy[..., 1]) * _NM


def _locus_xy(lam_nm: np.ndarray) -> np.ndarray:
    """Chromaticity of the spectral locus at wavelengths [nm] (CMFs linearly interpolated)."""
    lam, val, _ = _cmf_table()
    xyz = np.stack([np.interp(lam_nm * _NM, lam, val[:, j]) for j in range(3)], axis=-1)
    return xyz[..., :2] / xyz.sum(axis=-1, keepdims=True)


def _refine_dominant(w_nm: float, xy: np.ndarray, wp: np.ndarray) -> float:
    """Refine colour-science's dominant wavelength (a 1 nm table node) to 1e-3 nm on the linearly
    interpolated locus: the wavelength within +-2 nm where the locus point is collinear with (wp, xy)."""
    if not np.isfinite(w_nm):
        return w_nm
    sign = -1.0 if w_nm < 0 else 1.0
    a = abs(w_nm)
    lam = np.arange(max(a - 2.0, 360.0), min(a + 2.0, 830.0) + 1e-9, 1e-3)
    loc = _locus_xy(lam)
    d = xy - wp if sign > 0 else wp - xy           # complementary: the locus lies on the far side
    v = loc - wp
    cross = v[:, 0] * d[1] - v[:, 1] * d[0]
    ahead = v @ d > 0
    cross = np.where(ahead, np.abs(cross), np.inf)
    k = int(np.argmin(cross))
    return sign * float(lam[k]) if np.isfinite(cross[k]) else w_nm


def luminance(XYZ) -> np.ndarray:
    """Luminance Y [cd m^-2] of absolute XYZ (shape (..., 3)).

    References
    ----------
    CIE 015:2004.
    """
    return np.asarray(XYZ, dtype=float)[..., 1]


def radiance_to_XYZ(radiance, cmf_weights) -> np.ndarray:
    """Absolute CIE XYZ (Y in cd m^-2) of bin-averaged spectral radiance: ``K_m * sum_k L_k w_kc``.

    Parameters
    ----------
    radiance : array_like, shape (..., nF)
        Bin-averaged spectral radiance [W m^-2 sr^-1 m^-1].
    cmf_weights : array_like, shape (nF, 3)
        Integrals of the CIE 1931 CMFs over each bin [m] (:func:`~flamespec.optics.colorimetry.cmf_bin_weights`).

    References
    ----------
    CIE 015:2004 (K_m = 683 lm W^-1); P&P eq. 13's input.
    """
    return C.K_m * (np.asarray(radiance, dtype=float) @ np.asarray(cmf_weights, dtype=float))
