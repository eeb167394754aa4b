"""The CIE and display constants flamespec takes from colour-science, bundled so a render does not import it.

colour-science takes 1.5-2.5 s to import (its package ``__init__`` loads ``colour.plotting``, matplotlib's pyplot
and pandas), while a render needs only a few arrays of it: the CIE 1931 2 degree colour-matching functions (the
spectral tables, :func:`flamespec.optics.colorimetry.cmf_bin_weights`), the D65 chromaticity and the display
matrices.  They are stored in ``flamespec/databases/data/cie/colour_science_cie.npz``, written by
:func:`write_bundle` from the installed colour-science (``python -m flamespec.optics.cie_data`` regenerates it;
the colour-science version is recorded in the file) and tested equal to colour-science's own arrays, bit for bit
(``tests/optics/test_cie_data.py``).  colour-science stays a dependency: dominant wavelengths and the tests use it.

Arrays (key: source in colour-science):

* ``cmf_wavelength_nm`` (471,), ``cmf_values`` (471, 3): ``colour.MSDS_CMFS["CIE 1931 2 Degree Standard
  Observer"]`` wavelengths and values (CIE 015:2004, 360-830 nm in 1 nm steps);
* ``d65_xy`` (2,): ``colour.CCS_ILLUMINANTS["CIE 1931 2 Degree Standard Observer"]["D65"]`` (CIE 015:2004 Table T.3);
* ``xyz_to_hpe``, ``hpe_to_xyz`` (3, 3): ``colour.appearance.hunt.MATRIX_XYZ_TO_HPE`` / ``MATRIX_HPE_TO_XYZ``
  (Hunt-Pointer-Estevez, normalised to illuminant E);
* ``xyz_to_srgb``, ``srgb_to_xyz`` (3, 3): ``colour.models.rgb.datasets.srgb.MATRIX_XYZ_TO_sRGB`` /
  ``MATRIX_sRGB_TO_XYZ`` (IEC 61966-2-1:1999).
"""

from __future__ import annotations

import sys
from functools import lru_cache
from importlib import resources
from pathlib import Path

import numpy as np

__all__ = ["BUNDLE_FILE", "CMFS_NAME", "KEYS", "bundle_path", "cie_array", "colour_science_arrays", "write_bundle"]

#: File name of the bundle under ``flamespec/databases/data/cie/``.
BUNDLE_FILE = "colour_science_cie.npz"
#: The colour-matching functions used (colour-science's key).
CMFS_NAME = "CIE 1931 2 Degree Standard Observer"
#: The arrays of the bundle.
KEYS = ("cmf_wavelength_nm", "cmf_values", "d65_xy", "xyz_to_hpe", "hpe_to_xyz", "xyz_to_srgb", "srgb_to_xyz")


def bundle_path() -> Path:
    """Where the bundle is installed (package data of ``flamespec.databases``)."""
    return Path(str(resources.files("flamespec.databases") / "data" / "cie" / BUNDLE_FILE))


@lru_cache(maxsize=1)
def _bundle() -> dict:
    with np.load(bundle_path(), allow_pickle=False) as z:
        out = {k: np.array(z[k], dtype=np.float64) for k in KEYS}
    for a in out.values():
        a.setflags(write=False)
    return out


def cie_array(key: str) -> np.ndarray:
    """One bundled array (read-only float64), by its key in :data:`KEYS`."""
    return _bundle()[key]


def colour_science_arrays() -> dict:
    """The same arrays read from the installed colour-science (imports it: 1.5-2.5 s)."""
    import colour  # noqa: PLC0415  (the generator and its test only; a render reads the bundle)
    import colour.appearance.hunt as hunt  # noqa: PLC0415
    import colour.models.rgb.datasets.srgb as srgb  # noqa: PLC0415

    cmfs = colour.MSDS_CMFS[CMFS_NAME]
    arrays = {"cmf_wavelength_nm": cmfs.wavelengths, "cmf_values": cmfs.values,
              "d65_xy": colour.CCS_ILLUMINANTS[CMFS_NAME]["D65"],
              "xyz_to_hpe": hunt.MATRIX_XYZ_TO_HPE, "hpe_to_xyz": hunt.MATRIX_HPE_TO_XYZ,
              "xyz_to_srgb": srgb.MATRIX_XYZ_TO_sRGB, "srgb_to_xyz": srgb.MATRIX_sRGB_TO_XYZ}
    return {k: np.array(v, dtype=np.float64) for k, v in arrays.items()}


def write_bundle(path=None) -> Path:
    """Write the bundle from the installed colour-science (exact float64 copies; its version in ``source``)."""
    import colour  # noqa: PLC0415

    path = bundle_path() if path is None else Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    np.savez(path, source=np.array(f"colour-science {colour.__version__}"), **colour_science_arrays())
    return path


if __name__ == "__main__":  # pragma: no cover
    print(write_bundle(sys.argv[1] if len(sys.argv) > 1 else None))
