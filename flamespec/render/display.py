"""From absolute CIE XYZ to a displayed image: cone response, Naka-Rushton adaptation, sRGB (P&P §3.6, eq. 13).

absolute XYZ [cd m^-2] --Hunt-Pointer-Estevez--> cone LMS --Naka-Rushton (P&P eq. 13), one semi-saturation per
cone--> cone responses in [0, 1) --von Kries to the display white, inverse HPE--> relative XYZ --IEC 61966-2-1-->
linear sRGB --gamut--> sRGB.  The colorimetry before this step (spectra -> XYZ, chromaticity, dominant wavelength)
is :mod:`flamespec.optics.colorimetry`.

References
----------
Pegoraro, V., Parker, S. G. (2006). Physically-Based Realistic Fire Rendering. §3.6, eq. 13.
Estevez, O. (1979); Hunt, R. W. G. (2004). The Reproduction of Colour, 6th ed. (the Hunt-Pointer-Estevez matrix,
as normalised to the equal-energy illuminant in colour-science's ``colour.appearance.hunt.MATRIX_XYZ_TO_HPE``).
Naka, K. I., Rushton, W. A. H. (1966). J. Physiol. 185, 536-555.
IEC 61966-2-1:1999 (sRGB).
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from flamespec.errors import ValidationError
from flamespec.optics.cie_data import cie_array
from flamespec.optics.colorimetry import whitepoint_xy
from flamespec.render.gamut import (
    XYZ_to_linear_srgb,
    reference_colour_linear,
    srgb_encode,
)
from flamespec.render.options import DisplayOptions

__all__ = ["XYZ_to_LMS_hpe", "LMS_to_XYZ_hpe", "naka_rushton", "adaptation_sigma", "display_image", "srgb_hex",
           "chromaticity_srgb", "adaptation_luminance", "display_xyz", "display_colour", "reference_colour",
           "SCENE_FRACTION", "mesopic_colour_weight", "MESOPIC_RANGE"]


@lru_cache(maxsize=1)
def _matrices():
    """(XYZ->HPE, HPE->XYZ, XYZ->linear sRGB, D65 xy), read-only (colour-science's matrices, bundled:
    :mod:`flamespec.optics.cie_data`, so displaying an image does not import colour-science)."""
    out = tuple(np.array(cie_array(k)) for k in ("xyz_to_hpe", "hpe_to_xyz", "xyz_to_srgb"))
    out = out + (whitepoint_xy("D65"),)
    for a in out:
        a.setflags(write=False)
    return out


def XYZ_to_LMS_hpe(XYZ) -> np.ndarray:
    """Cone responses LMS from CIE XYZ with the Hunt-Pointer-Estevez matrix (normalised to illuminant E).

    Parameters
    ----------
    XYZ : array_like
        Tristimulus values, shape (..., 3) (any unit; LMS keeps it: an E white of luminance Y has L = M = S = Y).

    Returns
    -------
    numpy.ndarray
        LMS, shape (..., 3).

    References
    ----------
    Estevez (1979); Hunt (2004); colour-science ``colour.appearance.hunt.MATRIX_XYZ_TO_HPE``.
    """
    return np.asarray(XYZ, dtype=float) @ _matrices()[0].T


def LMS_to_XYZ_hpe(LMS) -> np.ndarray:
    """Inverse of :func:`XYZ_to_LMS_hpe`.

    References
    ----------
    Estevez (1979); Hunt (2004).
    """
    return np.asarray(LMS, dtype=float) @ _matrices()[1].T


def naka_rushton(L, sigma, n: float = 1.0) -> np.ndarray:
    """Photoreceptor response of Naka & Rushton: R = L^n / (L^n + sigma^n) (P&P eq. 13).

    Evaluated as 1 / (1 + (sigma/L)^n) where L >= sigma and as q / (1 + q), q = (L/sigma)^n, elsewhere, so that huge
    values neither overflow nor lose precision.  Limits: R(0) = 0, R(sigma) = 1/2, R(inf) = 1; with sigma = 0 the
    response is the limit sigma -> 0, i.e. 1 for L > 0 and 0 for L = 0 (black stays black).  A negative L (a
    slightly negative cone signal, possible with the HPE matrix) gives the odd extension -R(|L|).

    Parameters
    ----------
    L : array_like
        Stimulus (e.g. cone signal, cd m^-2-like units).
    sigma : array_like
        Semi-saturation value (same unit as L), >= 0; broadcast against L (e.g. shape (3,) per cone).
    n : float
        Exponent (> 0); 1 in Pegoraro & Parker.

    Returns
    -------
    numpy.ndarray
        Response R in [0, 1] (in (-1, 1) for negative L).

    References
    ----------
    Naka & Rushton (1966); Pegoraro & Parker (2006), eq. 13.
    """
    L = np.asarray(L, dtype=float)
    s = np.asarray(sigma, dtype=float)
    if np.any(np.isnan(L)) or np.any(np.isnan(s)):
        raise ValidationError("naka_rushton: NaN input")
    if np.any(s < 0):
        raise ValidationError("the semi-saturation value sigma must be >= 0")
    if not n > 0:
        raise ValidationError("the Naka-Rushton exponent n must be > 0")
    a = np.abs(L)
    a, s = np.broadcast_arrays(a, s)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore", under="ignore"):
        big = 1.0 / (1.0 + (s / a) ** n)  # a >= s, a > 0
        q = (a / s) ** n
        small = q / (1.0 + q)  # a < s (so s > 0)
    r = np.where(a >= s, big, small)
    r = np.where(a == 0, 0.0, r)
    r = np.where(np.isinf(a) & np.isinf(s), 0.5, r)
    return np.copysign(r, L) if np.any(L < 0) else r


def adaptation_sigma(LMS_image, mode: str = "mean", adaptation_luminance=None) -> np.ndarray:
    """Semi-saturation values (one per cone) for :func:`naka_rushton`.

    * ``mode="mean"``: the mean L, M and S over the image (negative means are taken as 0), so that the average
      cone signal gives the half response -- adaptation to the scene, a von Kries-like per-cone adaptation.
    * ``mode="luminance"``: the cone signals of an equal-energy white of luminance ``adaptation_luminance``
      [cd m^-2] (for the HPE matrix normalised to E this is L = M = S = L_a); if ``adaptation_luminance`` is None
      the mean luminance of the image is used.  A small L_a (night viewing, ~0.01-1 cd m^-2) makes a flame look
      bright and saturated, a large one (daylight, ~1e3-1e4 cd m^-2) dim (Pegoraro & Parker, Fig. 3).

    Parameters
    ----------
    LMS_image : array_like
        Cone signals, shape (..., 3).
    mode : {"mean", "luminance"}
    adaptation_luminance : float, optional
        Adaptation luminance [cd m^-2] for ``mode="luminance"``.

    Returns
    -------
    numpy.ndarray
        sigma, shape (3,).

    References
    ----------
    Pegoraro & Parker (2006), §3.6 and Fig. 3; Naka & Rushton (1966).
    """
    LMS = np.asarray(LMS_image, dtype=float)
    if LMS.shape[-1] != 3:
        raise ValidationError("LMS_image must have the three cone channels on its last axis")
    if mode == "mean":
        if adaptation_luminance is not None:
            raise ValidationError("adaptation_luminance is only used with mode='luminance'")
        return np.maximum(LMS.reshape(-1, 3).mean(axis=0), 0.0)
    if mode == "luminance":
        if adaptation_luminance is None:
            La = float(max(LMS_to_XYZ_hpe(LMS.reshape(-1, 3))[:, 1].mean(), 0.0))
        else:
            La = float(adaptation_luminance)
            if not (np.isfinite(La) and La >= 0):
                raise ValidationError("adaptation_luminance must be finite and >= 0 cd/m^2")
        return np.maximum(XYZ_to_LMS_hpe(np.array([La, La, La])), 0.0)
    raise ValidationError(f"unknown adaptation mode {mode!r}; expected 'mean' or 'luminance'")


def display_image(XYZ_image, adaptation="mean", n: float = 1.0, gamut: str = "clip") -> np.ndarray:
    """Display sRGB colours of an absolute XYZ image, through a per-cone Naka-Rushton response (P&P eq. 13).

    XYZ -> LMS (HPE) -> R = naka_rushton(LMS, sigma, n) per cone -> von Kries to the display white: a response
    (r, r, r) is shown as r times the D65 white (LMS_disp = R * LMS(D65, Y = 1)) -> XYZ (inverse HPE, Y in [0, 1])
    -> linear sRGB (IEC 61966-2-1 matrix) -> gamut mapping -> sRGB transfer function (``colour.cctf_encoding``).

    Parameters
    ----------
    XYZ_image : array_like
        Absolute XYZ (Y in cd m^-2), shape (..., 3).
    adaptation : {"mean", "luminance"} or float or array_like
        "mean" or "luminance": see :func:`adaptation_sigma` (image statistics); a float: an adaptation luminance
        [cd m^-2]; an array of shape (3,): the semi-saturation values sigma themselves.
    n : float
        Naka-Rushton exponent.
    gamut : {"clip", "desaturate"}
        "clip" clips each linear channel to [0, 1]; "desaturate" first moves out-of-gamut colours towards the grey
        of the same luminance until no channel is negative (keeps the hue and the luminance), then clips at 1.

    Returns
    -------
    numpy.ndarray
        Non-linear (encoded) sRGB in [0, 1], shape (..., 3).  An all-black image gives black, never NaN.

    References
    ----------
    Pegoraro & Parker (2006), §3.6, eq. 13; IEC 61966-2-1:1999.
    """
    XYZ = np.asarray(XYZ_image, dtype=float)
    if XYZ.shape[-1] != 3:
        raise ValidationError("XYZ_image must have X, Y, Z on its last axis")
    if not np.all(np.isfinite(XYZ)):
        raise ValidationError("XYZ_image contains NaN or inf")
    M_hpe, M_hpe_inv, M_to_rgb, d65 = _matrices()
    LMS = XYZ @ M_hpe.T
    if isinstance(adaptation, str):
        sigma = adaptation_sigma(LMS, mode=adaptation)
    elif np.ndim(adaptation) == 0:
        sigma = adaptation_sigma(LMS, mode="luminance", adaptation_luminance=float(adaptation))
    else:
        sigma = np.asarray(adaptation, dtype=float)
        if sigma.shape != (3,):
            raise ValidationError("adaptation as an array must be the three semi-saturation values (shape (3,))")
    R = naka_rushton(LMS, sigma, n)
    white_XYZ = np.array([d65[0] / d65[1], 1.0, (1.0 - d65[0] - d65[1]) / d65[1]])
    LMS_disp = R * (white_XYZ @ M_hpe.T)
    rgb = (LMS_disp @ M_hpe_inv.T) @ M_to_rgb.T
    if gamut == "desaturate":
        Y = np.clip(LMS_disp @ M_hpe_inv.T, 0.0, None)[..., 1:2]
        lo = rgb.min(axis=-1, keepdims=True)
        with np.errstate(divide="ignore", invalid="ignore"):
            t = np.where(lo < 0, Y / np.where(Y - lo > 0, Y - lo, 1.0), 1.0)
        rgb = Y + np.clip(t, 0.0, 1.0) * (rgb - Y)
    elif gamut != "clip":
        raise ValidationError(f"unknown gamut mapping {gamut!r}; expected 'clip' or 'desaturate'")
    rgb = np.clip(rgb, 0.0, 1.0)
    return np.clip(srgb_encode(rgb), 0.0, 1.0)     # IEC 61966-2-1 eq. 5 (colour-science's cctf_encoding, same numbers)


def srgb_hex(rgb):
    """'#rrggbb' of encoded sRGB values in [0, 1] (clipped, rounded to 8 bits).

    Parameters
    ----------
    rgb : array_like
        Encoded sRGB, shape (3,) or (..., 3).

    Returns
    -------
    str or numpy.ndarray of str
    """
    v = np.rint(np.clip(np.asarray(rgb, dtype=float), 0.0, 1.0) * 255.0).astype(int)
    if v.shape[-1] != 3:
        raise ValidationError("rgb must have three channels on its last axis")
    flat = ["#{:02x}{:02x}{:02x}".format(*px) for px in v.reshape(-1, 3)]
    return flat[0] if v.ndim == 1 else np.array(flat).reshape(v.shape[:-1])


def chromaticity_srgb(XYZ) -> np.ndarray:
    """Encoded sRGB of a colour's chromaticity at the display's full brightness (a swatch colour, the hex of
    ``flamespec color`` "at reference brightness").

    The reference colour of :func:`flamespec.render.gamut.reference_colour_linear`: an in-gamut chromaticity scaled
    until its largest linear channel is 1; an out-of-gamut one (every spectral line) mapped towards the white point
    at constant CIELAB hue onto the gamut's most saturated colour of that hue.  Black gives black.  A rendered
    flame's pixels are this colour times their displayed brightness (:func:`display_xyz`), so both share one hue.

    Parameters
    ----------
    XYZ : array_like, shape (..., 3)

    Returns
    -------
    numpy.ndarray
        Encoded sRGB in [0, 1], shape (..., 3).

    References
    ----------
    IEC 61966-2-1:1999 (sRGB); CIE 015:2004 (CIELAB hue).
    """
    return srgb_encode(reference_colour_linear(XYZ))


def reference_colour(XYZ) -> tuple:
    """``(hex, encoded sRGB)`` of a colour's chromaticity at the display's full brightness (see
    :func:`chromaticity_srgb`); the brightness-independent swatch."""
    rgb = chromaticity_srgb(XYZ)
    return srgb_hex(rgb), rgb


#: "scene" adaptation: pixels at least this fraction of the brightest are what the viewer sees (the log-average's
#: support; a black background does not drag it to zero).
SCENE_FRACTION = 1e-4


# ----------------------------------------------------------------------------------------------------------
# the display transform driven by DisplayOptions: adaptation state, brightness response, hue-true gamut
# ----------------------------------------------------------------------------------------------------------
def adaptation_luminance(XYZ_image, options: DisplayOptions = DisplayOptions()) -> float:
    """The adaptation luminance L_a [cd m^-2] a viewer of the image is in.

    * ``"flame"`` (default): the mean luminance of the emitting pixels (those within ``flame_fraction`` of the
      brightest), i.e. a viewer looking at the flame, adapted to it -- not the image mean, which a black
      background drags orders of magnitude below the flame;
    * ``"scene"``: the log-average (geometric mean) luminance of the visible pixels (those within
      :data:`SCENE_FRACTION` of the brightest) -- a viewer in a room lit by the flame, adapted to the room;
    * ``"luminance"``: the image's mean luminance;
    * ``"mean"``: the luminance of the image's mean colour (the paper's per-cone mean, P&P §4).

    ``adaptation_luminance_cd_m2``, when set, is used instead (an absolute, stated adaptation: e.g. 1e-2 a dim room,
    1e2 an office, 1e4 daylight; Pegoraro & Parker Fig. 3).  Either way L_a is at least
    ``dark_adapted_luminance_cd_m2``: the eye cannot adapt below its dark-adapted state, so a flame far below the
    threshold of vision stays dark instead of being normalised up to the display (Ferwerda et al. 1996).

    References
    ----------
    Pegoraro & Parker (2006), §4; Irawan, Ferwerda & Marschner (2005) (the adaptation state of the viewer);
    Reinhard, Stark, Shirley & Ferwerda (2002), eq. 1 (the log-average luminance as the adaptation level);
    Ferwerda, Pattanaik, Shirley & Greenberg (1996) (range of adaptation down to the absolute threshold).
    """
    XYZ = np.asarray(XYZ_image, dtype=float)
    if options.adaptation_luminance_cd_m2 is not None:
        La = float(options.adaptation_luminance_cd_m2)
    else:
        Y = XYZ[..., 1].ravel()
        peak = float(Y.max(initial=0.0))
        if options.adaptation == "flame":
            La = float(Y[Y >= options.flame_fraction * peak].mean()) if peak > 0 else 0.0
        elif options.adaptation == "scene":
            seen = Y[Y >= SCENE_FRACTION * peak] if peak > 0 else Y[:0]
            La = float(np.exp(np.mean(np.log(seen)))) if seen.size else 0.0
        else:
            La = float(max(Y.mean(), 0.0)) if Y.size else 0.0
    return max(La, options.dark_adapted_luminance_cd_m2)


def display_xyz(XYZ_image, options: DisplayOptions = DisplayOptions()) -> np.ndarray:
    """Display sRGB of an absolute XYZ image: adaptation state, Naka-Rushton response (P&P eq. 13), hue-true gamut.

    ``response = "luminance"`` (default): R = naka_rushton(Y, L_a, n) of each pixel's luminance, and the pixel is
    shown as R times its reference colour (:func:`chromaticity_srgb`: the same CIELAB hue at full brightness), so the
    response changes brightness only and never the hue; a flame far dimmer than L_a is shown dark.

    ``response = "cone"``: P&P eq. 13 per cone, R_c = naka_rushton(LMS_c, sigma_c), von Kries to the display white
    (as :func:`display_image`); sigma from ``adaptation`` ("mean": the per-cone mean LMS of the image, the paper's
    choice; else the LMS of a white of L_a).  With ``gamut = "hue"`` the result is shown as its reference colour at
    its luminance (as far as the gamut allows), with ``"clip"`` each linear channel is clipped (hue not kept).

    Parameters
    ----------
    XYZ_image : array_like, shape (..., 3)
        Absolute XYZ (Y in cd m^-2).
    options : DisplayOptions

    Returns
    -------
    numpy.ndarray
        Encoded sRGB in [0, 1], shape (..., 3).  An all-black image gives black, never NaN.

    References
    ----------
    Pegoraro & Parker (2006), §3.6, eq. 13; Naka & Rushton (1966); CIE 015:2004; IEC 61966-2-1:1999.
    """
    XYZ = np.asarray(XYZ_image, dtype=float)
    if XYZ.shape[-1:] != (3,):
        raise ValidationError("XYZ_image must have X, Y, Z on its last axis")
    if not np.all(np.isfinite(XYZ)):
        raise ValidationError("XYZ_image contains NaN or inf")
    La = adaptation_luminance(XYZ, options)
    if options.response_mode == "luminance":
        R = naka_rushton(np.maximum(XYZ[..., 1:2], 0.0), La, options.exponent)
        if options.gamut == "hue":
            rgb = R * reference_colour_linear(XYZ)
            if options.vision == "mesopic":
                s = mesopic_colour_weight(La)
                grey = (rgb @ _srgb_luminance_row())[..., None]
                rgb = s * rgb + (1.0 - s) * grey
        else:
            Y = XYZ[..., 1:2]
            with np.errstate(divide="ignore", invalid="ignore"):
                rel = np.where(Y > 0, XYZ * (R / np.where(Y > 0, Y, 1.0)), 0.0)
            rgb = np.clip(XYZ_to_linear_srgb(rel), 0.0, 1.0)
        return srgb_encode(rgb)
    M_hpe, M_hpe_inv, _, d65 = _matrices()
    LMS = XYZ @ M_hpe.T
    if options.adaptation == "mean" and options.adaptation_luminance_cd_m2 is None:
        sigma = adaptation_sigma(LMS, "mean")
    else:
        sigma = adaptation_sigma(LMS, "luminance", adaptation_luminance=La)
    white_XYZ = np.array([d65[0] / d65[1], 1.0, (1.0 - d65[0] - d65[1]) / d65[1]])
    XYZ_disp = (naka_rushton(LMS, sigma, options.exponent) * (white_XYZ @ M_hpe.T)) @ M_hpe_inv.T
    if options.gamut == "clip":
        return srgb_encode(np.clip(XYZ_to_linear_srgb(XYZ_disp), 0.0, 1.0))
    ref = reference_colour_linear(XYZ_disp)
    Y_ref = (ref @ _srgb_luminance_row())[..., None]
    with np.errstate(divide="ignore", invalid="ignore"):
        k = np.where(Y_ref > 0, np.clip(XYZ_disp[..., 1:2], 0.0, None) / np.where(Y_ref > 0, Y_ref, 1.0), 0.0)
    return srgb_encode(ref * np.minimum(k, 1.0))


#: The mesopic range [cd m^-2]: photopic (full colour) above its top, scotopic (no colour) below its bottom
#: (CIE 191:2010, recommended system for mesopic photometry: 0.005 to 5 cd m^-2).
MESOPIC_RANGE = (0.005, 5.0)


def mesopic_colour_weight(adaptation_luminance) -> float:
    """How much colour a viewer adapted to L_a sees: 1 (photopic) above the mesopic range, 0 (scotopic) below it,
    linear in log10 L_a in between (CIE 191:2010's range; the rods' share rises as the cones' falls).

    References
    ----------
    CIE 191:2010 (mesopic range); Ferwerda et al. (1996) (loss of colour vision at scotopic levels).
    """
    lo, hi = np.log10(MESOPIC_RANGE)
    return float(np.clip((np.log10(max(float(adaptation_luminance), 1e-300)) - lo) / (hi - lo), 0.0, 1.0))


def _srgb_luminance_row() -> np.ndarray:
    """Y of the linear sRGB primaries (the middle row of the sRGB -> XYZ matrix)."""
    return np.linalg.inv(_matrices()[2])[1]


def display_colour(XYZ, options: DisplayOptions = DisplayOptions()) -> tuple:
    """``(hex, encoded sRGB (3,))`` of one colour as the display shows it to a viewer in ``options``' state.

    The colour is treated as a one-pixel image (:func:`display_xyz`): with the default adaptation the viewer is
    adapted to the colour itself (at least to the dark-adapted threshold), so a visible flame is shown at half
    brightness, a flame far below the threshold of vision (e.g. K at 300 K, ~1e-26 cd m^-2) black; with
    ``adaptation_luminance_cd_m2`` set, as it looks to a viewer adapted to that luminance.  The brightness-free
    swatch is :func:`reference_colour`.

    Parameters
    ----------
    XYZ : array_like, shape (3,)
        Absolute XYZ (Y in cd m^-2).
    options : DisplayOptions

    Returns
    -------
    (str, numpy.ndarray)
        '#rrggbb' and the encoded sRGB in [0, 1].
    """
    XYZ = np.asarray(XYZ, dtype=float)
    if XYZ.shape != (3,):
        raise ValidationError("display_colour takes one XYZ triple (shape (3,))")
    rgb = display_xyz(XYZ.reshape(1, 1, 3), options).reshape(3)
    return srgb_hex(rgb), rgb
