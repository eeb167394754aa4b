"""The displayed image keeps the flame's hue and shows its brightness (issue 11, part 1).

Facts checked: a seeded flame's displayed pixels have the CIELAB hue of ``flamespec color``'s slab colour at the
flame's temperature; a flame 1e-12 as dense is shown dark (below the dark-adapted threshold of vision, Ferwerda et
al. 1996); per-channel clipping walks a bright spectral red to yellow while the hue-true mapping does not; the
flame adaptation follows the flame, not the black-dragged image mean (P&P eq. 13 with sigma = L_a).
"""

import numpy as np
import pytest
from matplotlib import image as mpimg

from flamespec.render.camera import auto_camera
from flamespec.render.display import adaptation_luminance, display_colour, display_xyz, reference_colour
from flamespec.render.flames import EXAMPLES, SEED_METALS
from flamespec.render.gamut import cielab_hue, hue_difference, reference_colour_linear, srgb_cielab_hue
from flamespec.render.laminar_flames import seeded_flame
from flamespec.render.options import DisplayOptions, RenderOptions
from flamespec.render.output import write_png
from flamespec.render.pipeline import display, render_volume
from flamespec.render.slab import slab_colour

SIZE, RES = 40, 24


def _render(volume):
    return render_volume(volume, auto_camera(volume, SIZE, SIZE), RenderOptions(bins=40), progress=False).XYZ


def _png(rgb, tmp_path, name):
    path = tmp_path / f"{name}.png"
    write_png(path, rgb)
    return np.asarray(mpimg.imread(str(path)), dtype=float)[..., :3]


def _emission_weighted_state(volume, metal):
    """Temperature and density of the seeded metal weighted by a Boltzmann factor of its resonance lines (~2 eV)."""
    n, T = volume.number_density[metal], volume.temperature
    w = n * np.exp(-25000.0 / T)
    return float((w * T).sum() / w.sum()), float((w * n).sum() / w.sum())


def _flame_hue(png, XYZ):
    """Mean CIELAB hue of the brightest 10 % of the flame's pixels (flame: >= 1 % of the peak luminance)."""
    Y = XYZ[..., 1]
    flame = Y >= 0.01 * Y.max()
    top = flame & (Y >= np.quantile(Y[flame], 0.9))
    h = np.radians(srgb_cielab_hue(png[top]))
    return float(np.degrees(np.angle(np.exp(1j * h).mean())) % 360.0)


# B: its light is BO2's green bands; with no BO2 band data bundled the boron flame is black (1e-25 cd/m^2), no hue
@pytest.mark.parametrize("metal", [m for m in SEED_METALS if m != "B"])
def test_displayed_flame_hue_matches_slab_colour(metal, tmp_path, chem=None):
    # with the flame chemistry (molecules, CaOH bands) for every metal but Sr: the band tables now take seconds
    # (tau_threshold_bands); the Sr flame with its SrOH bands differs by 18 deg (the xfail below), so Sr is
    # checked here with free atoms only
    chem = (metal != "Sr") if chem is None else chem
    vol = EXAMPLES[f"{metal.lower()}-flame"](RES, chemistry=chem)
    XYZ = _render(vol)
    png = _png(display(XYZ), tmp_path, metal)
    T, n = _emission_weighted_state(vol, metal)
    ref = slab_colour(metal, T, number_density=n, path_length=0.01, chemistry=chem, chemiluminescence=False)
    hex_rgb = np.array([int(ref.srgb_hex[i:i + 2], 16) for i in (1, 3, 5)]) / 255.0
    d = hue_difference(_flame_hue(png, XYZ), srgb_cielab_hue(hex_rgb))
    assert d < 10.0, f"{metal}: displayed flame hue differs from the slab colour by {d:.1f} deg"
    assert png.max() > 0.5                                  # a visible flame is shown bright


@pytest.mark.xfail(strict=True, reason="Sr with its SrOH bands: the displayed flame's brightest pixels (hue 15 deg) "
                   "mix the red SrOH layers with the blue Sr-atom light of the hot base; one slab state does not: "
                   "18.4 deg off at the atom-weighted state (1884 K, slab hue 34), 14.8 deg at the luminance-weighted "
                   "state (1981 K); a slab at 2200 K has hue 17 (measured 12:20 UTC)")
def test_sr_flame_hue_with_hydroxide_bands(tmp_path):
    test_displayed_flame_hue_matches_slab_colour("Sr", tmp_path, chem=True)


def test_dark_flame_looks_dark(tmp_path):
    bright = _render(seeded_flame("Na", RES))
    dark = _render(seeded_flame("Na", RES, number_density_peak=1e6))     # 1e-12 of the seeding
    # thin: 1e-12 of the density, ~1e-12 of the luminance (a little more: the seeded flame is self-absorbed)
    assert 1e-12 < dark[..., 1].max() / bright[..., 1].max() < 1e-11
    assert _png(display(bright), tmp_path, "bright").max() > 0.5
    assert _png(display(dark), tmp_path, "dark").max() < 1.5 / 255.0     # black: below the threshold of vision


def test_swatch_shows_brightness_and_hue():
    bright = slab_colour("Li", 2000.0).XYZ
    hx, rgb = display_colour(bright)
    ref_hex, ref_rgb = reference_colour(bright)
    assert hx != "#000000" and hue_difference(srgb_cielab_hue(rgb), srgb_cielab_hue(ref_rgb)) < 1.0
    assert rgb.max() < ref_rgb.max()                       # shown at the viewer's response (1/2), not full brightness
    # 4e-26 cd/m^2 (K at 300 K in issue 11) is far below the dark-adapted threshold: a black swatch
    assert display_colour(np.array([4e-26, 2e-26, 0.0]))[0] == "#000000"
    # a stated bright adaptation (daylight) shows the same flame darker than a dim room
    day = display_colour(bright, DisplayOptions(adaptation_luminance_cd_m2=1e4))[1]
    night = display_colour(bright, DisplayOptions(adaptation_luminance_cd_m2=1e-2))[1]
    assert day.max() < night.max()


def test_reference_colour_keeps_cielab_hue_of_spectral_colours():
    from flamespec.optics.colorimetry import colour_science

    cmfs = colour_science().MSDS_CMFS["CIE 1931 2 Degree Standard Observer"]
    XYZ = np.array([cmfs[w] for w in range(420, 700, 10)])
    ref = reference_colour_linear(XYZ)
    from flamespec.render.gamut import linear_srgb_to_XYZ

    assert np.all(hue_difference(cielab_hue(linear_srgb_to_XYZ(ref)), cielab_hue(XYZ)) < 1.0)
    assert np.allclose(ref.max(axis=-1), 1.0) and ref.min() >= 0.0
    # an in-gamut chromaticity keeps its chromaticity (linear sRGB direction) exactly
    grey_orange = np.array([0.5, 0.4, 0.2]) @ np.linalg.inv(
        np.asarray(colour_science("colour.models.rgb.datasets.srgb").MATRIX_XYZ_TO_sRGB)).T
    np.testing.assert_allclose(reference_colour_linear(grey_orange), [1.0, 0.8, 0.4], rtol=1e-9)


def test_channel_clipping_walks_hue_but_hue_mapping_does_not():
    XYZ = slab_colour("Li", 2000.0).XYZ * np.ones((1, 1, 3))            # one bright Li pixel, 670.8 nm red
    opts = DisplayOptions(adaptation_luminance_cd_m2=1e-3 * float(XYZ[..., 1].max()))   # saturating response
    h_true = srgb_cielab_hue(reference_colour(XYZ[0, 0])[1])
    clipped = display_xyz(XYZ, DisplayOptions(adaptation_luminance_cd_m2=opts.adaptation_luminance_cd_m2,
                                              response="cone", gamut="clip"))
    assert hue_difference(srgb_cielab_hue(clipped[0, 0]), h_true) > 10.0   # the paper's per-cone path: yellow
    assert hue_difference(srgb_cielab_hue(display_xyz(XYZ, opts)[0, 0]), h_true) < 1.0


def test_flame_adaptation_follows_the_flame_not_the_image_mean():
    XYZ = np.zeros((10, 10, 3))
    XYZ[4:6, 4:6] = [9.5, 10.0, 10.9]                      # a 4-pixel flame of 10 cd/m^2 on black
    assert adaptation_luminance(XYZ) == pytest.approx(10.0)
    assert adaptation_luminance(XYZ, DisplayOptions(adaptation="luminance")) == pytest.approx(0.4)
    assert adaptation_luminance(XYZ, DisplayOptions(adaptation_luminance_cd_m2=3.0)) == 3.0
    assert adaptation_luminance(1e-20 * XYZ) == DisplayOptions().dark_adapted_luminance_cd_m2
    # the flame at sigma = L_a is shown at half response (P&P eq. 13): linear value 1/2 of its reference colour
    rgb = display_xyz(XYZ)
    assert rgb[5, 5].max() == pytest.approx(float(np.where(0.5 <= 0.0031308, 12.92 * 0.5,
                                                           1.055 * 0.5 ** (1 / 2.4) - 0.055)), rel=1e-6)
    assert rgb[0, 0].max() == 0.0
    for kw in ({"adaptation": "mean", "response": "cone"}, {"gamut": "clip"}, {"response": "cone"}):
        out = display_xyz(XYZ, DisplayOptions(**kw))
        assert np.all(np.isfinite(out)) and out.min() >= 0.0 and out.max() <= 1.0


def test_extreme_and_tiny_colours_display_finite():
    # pixels of the path-traced showcases: luminance 1e-320 next to X of 5, denormals, 1e300, slightly negative
    XYZ = np.array([[[1e-300, 1e-310, 2e-300], [5.0, 1e-320, 3.0], [0.0, 0.0, 0.0], [1e300, 1e300, 1e300],
                     [-1e-5, 1e-8, 2e-5]]])
    for opts in (DisplayOptions(), DisplayOptions(response="cone"), DisplayOptions(gamut="clip")):
        out = display_xyz(XYZ, opts)
        assert np.all(np.isfinite(out)) and out.min() >= 0.0 and out.max() <= 1.0
    assert np.all(np.isfinite(cielab_hue(XYZ)))


def test_mesopic_vision_fades_colour_at_night_only():
    from flamespec.render.display import mesopic_colour_weight

    assert mesopic_colour_weight(100.0) == 1.0 and mesopic_colour_weight(1e-4) == 0.0
    assert 0.0 < mesopic_colour_weight(0.1) < 1.0
    XYZ = slab_colour("Li", 2000.0).XYZ
    day = display_colour(XYZ, DisplayOptions(adaptation_luminance_cd_m2=50.0, vision="mesopic"))[1]
    assert np.allclose(day, display_colour(XYZ, DisplayOptions(adaptation_luminance_cd_m2=50.0))[1])
    night = display_colour(XYZ, DisplayOptions(adaptation_luminance_cd_m2=1e-4, vision="mesopic"))[1]
    assert np.ptp(night) < 1e-12 and night.max() > 0                       # grey: rods see no colour
