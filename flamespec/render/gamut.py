"""Colours a display can show: CIELAB hue, and gamut mapping towards the white point at constant hue.

Every spectral line lies outside the sRGB gamut.  Clipping each linear channel to [0, 1] moves such a colour along
the cube's faces and changes its hue (a bright Li red walks to yellow once R and G both clip).  Here a colour is
replaced by its *reference colour*, the sRGB colour of the same CIELAB hue angle at the display's full brightness:

* a chromaticity inside the gamut keeps its chromaticity exactly, scaled until its largest linear channel is 1;
* a chromaticity outside it is moved towards the white point at constant CIELAB hue until it enters the gamut,
  i.e. it becomes the most saturated sRGB colour of that hue (the gamut's cusp, on the cube edges between a primary
  and a secondary, where one channel is 1 and one is 0).

Scaling linear sRGB by a factor keeps the CIELAB hue (a* and b* scale together while X/Xn, Y/Yn and Z/Zn stay above
CIE's linear-segment threshold), so the displayed colour of a pixel is its reference colour times a brightness in
[0, 1] (:mod:`flamespec.render.display`), and ``flamespec color``'s swatch and a rendered flame share one hue.

References
----------
CIE 015:2004 (CIELAB, §8.2.1; D65 white); IEC 61966-2-1:1999 (sRGB primaries, transfer function);
CIE 156:2004 (gamut mapping: hue-preserving chroma reduction towards the achromatic axis).
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from flamespec.errors import ValidationError
from flamespec.optics.cie_data import cie_array
from flamespec.optics.colorimetry import whitepoint_xy

__all__ = ["XYZ_to_linear_srgb", "linear_srgb_to_XYZ", "cielab_hue", "cielab", "reference_colour_linear",
           "srgb_encode", "srgb_decode", "srgb_cielab_hue", "hue_difference"]

#: CIELAB's linear-segment threshold (6/29)^3 (CIE 015:2004 eq. 8.8).
_DELTA3 = (6.0 / 29.0) ** 3
#: Points per cube edge of the tabulated gamut cusp (hue angle -> most saturated sRGB colour).
_CUSP_POINTS = 1024


@lru_cache(maxsize=1)
def _srgb_matrices():
    """(XYZ -> linear sRGB, linear sRGB -> XYZ, D65 white XYZ with Y = 1), read-only (colour-science's matrices,
    bundled: :mod:`flamespec.optics.cie_data`)."""
    to_rgb = np.array(cie_array("xyz_to_srgb"))
    to_xyz = np.array(cie_array("srgb_to_xyz"))
    x, y = whitepoint_xy("D65")
    white = np.array([x / y, 1.0, (1.0 - x - y) / y])
    for a in (to_rgb, to_xyz, white):
        a.setflags(write=False)
    return to_rgb, to_xyz, white


def XYZ_to_linear_srgb(XYZ) -> np.ndarray:
    """Linear sRGB of CIE XYZ (IEC 61966-2-1 matrix; D65 white of Y = 1 -> (1, 1, 1))."""
    return np.asarray(XYZ, dtype=float) @ _srgb_matrices()[0].T


def linear_srgb_to_XYZ(rgb) -> np.ndarray:
    """CIE XYZ of linear sRGB (inverse of :func:`XYZ_to_linear_srgb`)."""
    return np.asarray(rgb, dtype=float) @ _srgb_matrices()[1].T


def _lab_f(t):
    """CIELAB's compressive function f(t) (CIE 015:2004 eq. 8.8)."""
    t = np.asarray(t, dtype=float)
    return np.where(t > _DELTA3, np.cbrt(np.maximum(t, _DELTA3)), t / (3.0 * (6.0 / 29.0) ** 2) + 4.0 / 29.0)


def cielab(XYZ) -> np.ndarray:
    """CIELAB (L*, a*, b*) of relative XYZ (D65 white of Y = 1), CIE 015:2004 eqs. 8.5-8.8."""
    XYZ = np.asarray(XYZ, dtype=float)
    f = _lab_f(XYZ / _srgb_matrices()[2])
    return np.stack([116.0 * f[..., 1] - 16.0, 500.0 * (f[..., 0] - f[..., 1]), 200.0 * (f[..., 1] - f[..., 2])],
                    axis=-1)


def cielab_hue(XYZ) -> np.ndarray:
    """CIELAB hue angle h_ab [degrees, 0-360) of a colour (CIE 015:2004 eq. 8.11).

    The colour is first scaled to Y = 0.2 (a relative luminance inside the display's range), so the hue of a colour
    does not depend on its absolute luminance.  Black gives 0.
    """
    XYZ = np.asarray(XYZ, dtype=float)
    norm = np.max(np.abs(XYZ), axis=-1, keepdims=True)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        unit = np.where(norm > 0, XYZ / np.where(norm > 0, norm, 1.0), 0.0)      # finite, largest |component| 1
        Y = unit[..., 1:2]
        # Y = 0.2 where Y is a usable fraction of the colour; a colour of (almost) no luminance keeps its scale
        rel = np.where(Y > 1e-9, unit * (0.2 / np.where(Y > 1e-9, Y, 1.0)), 0.2 * unit)
    lab = cielab(rel)
    return np.degrees(np.arctan2(lab[..., 2], lab[..., 1])) % 360.0


def srgb_encode(rgb) -> np.ndarray:
    """The sRGB transfer function (IEC 61966-2-1 eq. 5) of linear values, clipped to [0, 1]."""
    v = np.clip(np.asarray(rgb, dtype=float), 0.0, 1.0)
    return np.where(v <= 0.0031308, 12.92 * v, 1.055 * np.power(v, 1.0 / 2.4) - 0.055)


def srgb_decode(srgb) -> np.ndarray:
    """Inverse of :func:`srgb_encode` (IEC 61966-2-1 eq. 4)."""
    v = np.clip(np.asarray(srgb, dtype=float), 0.0, 1.0)
    return np.where(v <= 0.04045, v / 12.92, ((v + 0.055) / 1.055) ** 2.4)


def srgb_cielab_hue(srgb) -> np.ndarray:
    """CIELAB hue angle [degrees] of encoded sRGB values in [0, 1] (e.g. a PNG's pixels / 255)."""
    return cielab_hue(linear_srgb_to_XYZ(srgb_decode(srgb)))


def hue_difference(h1, h2) -> np.ndarray:
    """Smallest absolute difference of two hue angles [degrees], in [0, 180]."""
    d = np.abs(np.asarray(h1, dtype=float) - np.asarray(h2, dtype=float)) % 360.0
    return np.minimum(d, 360.0 - d)


@lru_cache(maxsize=1)
def _cusp_table():
    """(hue [deg], unwrapped and increasing; linear sRGB (N, 3)) around the cube edges R-Y-G-C-B-M-R."""
    t = np.linspace(0.0, 1.0, _CUSP_POINTS, endpoint=False)
    one, zero = np.ones_like(t), np.zeros_like(t)
    edges = [(one, t, zero), (1 - t, one, zero), (zero, one, t), (zero, 1 - t, one), (t, zero, one),
             (one, zero, 1 - t)]
    rgb = np.concatenate([np.stack(e, axis=-1) for e in edges])
    h = np.unwrap(np.radians(cielab_hue(linear_srgb_to_XYZ(rgb))))
    h = np.degrees(h - 2 * np.pi * np.floor(h[0] / (2 * np.pi)))
    if not np.all(np.diff(h) > 0):                          # the edge loop's hue increases monotonically
        raise ValidationError("sRGB cusp hues are not monotonic")  # pragma: no cover - a property of sRGB
    rgb = np.concatenate([rgb, rgb[:1]])
    h = np.concatenate([h, [h[0] + 360.0]])
    for a in (rgb, h):
        a.setflags(write=False)
    return h, rgb


def _cusp(hue) -> np.ndarray:
    """The most saturated linear sRGB colour (largest channel 1, smallest 0) of each CIELAB hue [deg]."""
    h_tab, rgb_tab = _cusp_table()
    h = (np.asarray(hue, dtype=float) - h_tab[0]) % 360.0 + h_tab[0]
    return np.stack([np.interp(h, h_tab, rgb_tab[:, c]) for c in range(3)], axis=-1)


def reference_colour_linear(XYZ) -> np.ndarray:
    """Linear sRGB of each colour's reference colour: its CIELAB hue at the display's full brightness.

    In-gamut chromaticities keep their chromaticity (scaled so the largest linear channel is 1); out-of-gamut ones
    (a negative linear channel) are mapped towards the white point at constant CIELAB hue onto the gamut's cusp
    (see the module docstring).  Black (Y <= 0 with no positive channel) gives black.

    Parameters
    ----------
    XYZ : array_like, shape (..., 3)
        Any scale (only the chromaticity matters).

    Returns
    -------
    numpy.ndarray
        Linear sRGB in [0, 1], shape (..., 3), largest channel 1 (or all 0).
    """
    XYZ = np.asarray(XYZ, dtype=float)
    if XYZ.shape[-1:] != (3,):
        raise ValidationError("XYZ must have X, Y, Z on its last axis")
    if not np.all(np.isfinite(XYZ)):
        raise ValidationError("XYZ contains NaN or inf")
    rgb = XYZ_to_linear_srgb(XYZ)
    peak = rgb.max(axis=-1, keepdims=True)
    black = (peak <= 0) | (XYZ[..., 1:2] <= 0)
    with np.errstate(divide="ignore", invalid="ignore"):
        inside = rgb / np.where(peak > 0, peak, 1.0)
    out_of_gamut = rgb.min(axis=-1, keepdims=True) < 0
    out = np.where(out_of_gamut, _cusp(cielab_hue(XYZ)), inside)
    return np.where(black, 0.0, np.clip(out, 0.0, 1.0))
