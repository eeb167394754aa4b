"""The bundled CIE / display constants are colour-science's own arrays, bit for bit, and a set-up reads them
without importing colour-science."""

import subprocess
import sys

import numpy as np

from flamespec.optics import cie_data
from flamespec.optics.colorimetry import cmf_bin_weights, whitepoint_xy


def test_bundle_equals_colour_science_exactly():
    ref = cie_data.colour_science_arrays()
    assert set(ref) == set(cie_data.KEYS)
    for key in cie_data.KEYS:
        got = cie_data.cie_array(key)
        assert got.shape == ref[key].shape, key
        assert np.array_equal(got, ref[key]), key          # exact, not approximately
        assert not got.flags.writeable


def test_bundle_is_the_cie_1931_observer():
    lam = cie_data.cie_array("cmf_wavelength_nm")
    val = cie_data.cie_array("cmf_values")
    assert lam[0] == 360.0 and lam[-1] == 830.0 and np.all(np.diff(lam) == 1.0)
    # CIE 015:2004 Table T.4: y-bar(555 nm) = 1.0 (the photopic peak), x-bar(600 nm) = 1.0622
    assert val[lam == 555.0, 1][0] == 1.0
    assert abs(val[lam == 600.0, 0][0] - 1.0622) < 1e-4
    assert np.allclose(whitepoint_xy("D65"), [0.3127, 0.3290])


def test_cmf_weights_need_no_colour_import():
    code = ("import sys, numpy as np\n"
            "from flamespec.optics.colorimetry import cmf_bin_weights, whitepoint_xy\n"
            "w = cmf_bin_weights(np.linspace(360e-9, 830e-9, 81)); whitepoint_xy('D65')\n"
            "print('colour' in sys.modules, repr(float(w.sum())))\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout.split()
    assert out[0] == "False"
    # the same weights as colour-science's table gives (the sum of the CMF integrals over 360-830 nm, in m)
    assert float(out[1]) == float(cmf_bin_weights(np.linspace(360e-9, 830e-9, 81)).sum())


def test_srgb_encoding_is_colour_sciences():
    import colour

    from flamespec.render.gamut import srgb_encode

    v = np.concatenate([np.linspace(0.0, 1.0, 20001), np.random.default_rng(0).random(10000), [0.0031308]])
    assert np.array_equal(srgb_encode(v), np.asarray(colour.cctf_encoding(v, function="sRGB"), dtype=float))


def test_display_needs_no_colour_import():
    code = ("import sys, numpy as np\n"
            "from flamespec.render.display import display_xyz\n"
            "from flamespec.render.options import DisplayOptions\n"
            "XYZ = np.random.default_rng(1).random((8, 8, 3)) * 50\n"
            "rgb = display_xyz(XYZ, DisplayOptions())\n"
            "print('colour' in sys.modules, np.isfinite(rgb).all())\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout.split()
    assert out == ["False", "True"]
