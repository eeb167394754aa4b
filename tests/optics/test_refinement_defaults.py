"""The line-refinement defaults: band-system lines left to their bin averages, atomic lines resolved.

``SpectralOptions.tau_threshold_bands`` (default above 0.01) was chosen from benchmarks/bench_refinement.py: the
CaOH / SrOH rotational lines of the Ca and Sr flames are optically thin on average over a display bin (mean
optical depth ~1e-4 along the longest path), so resolving them (10^4 channels) changes the image by < 0.5 % rel L2.
These tests check that property on a cheap uniform slab with the Ca flame's peak CaOH column: the default leaves
every CaOH line to its bin average, and the emergent XYZ stays within 1 % of the grid refined to tau 1e-3.
"""

import numpy as np
import pytest

from flamespec import constants as C
from flamespec.errors import OptionError, ValidationError
from flamespec.optics.tables import SpectralOptions, scene_spectra
from flamespec.transport.rte import segment_source

# peak CaOH density of the built-in Ca flame [m^-3] and its longest path (volume diagonal) [m], at 2000 K
N_CAOH, LENGTH, T = 1.56e16, 0.142, 2000.0
RANGE, BINS = (600e-9, 640e-9), 7            # the CaOH A-X (orange) system in bins of the 80-bin display width


def _slab(**kw):
    opts = SpectralOptions(bins=BINS, wavelength_range=RANGE, n_temperatures=2, n_temperatures_lines=2,
                           cull_epsilon=None, **kw)
    sp = scene_spectra({"CaOH": N_CAOH}, T, T, C.atm, LENGTH, opts)
    k = N_CAOH * sp.kappa[0, 0]
    return sp, sp.radiance_to_XYZ(segment_source(k, N_CAOH * sp.emission[0, 0], LENGTH)), k


def test_band_lines_are_thin_on_average_and_bin_averages_suffice():
    fine, XYZ_fine, k_fine = _slab(tau_threshold_bands=1e-3)
    assert fine.report[0].n_lines_refined > 50              # the reference does resolve the lines
    default, XYZ, k = _slab()
    assert default.report[0].n_lines_refined == 0
    assert default.n_bins == BINS
    # mean optical depth over the band along the longest path: far below 1, so exp(-<kappa> L) ~ <exp(-kappa L)>
    tau_mean = np.sum(k_fine * LENGTH * np.diff(fine.grid.edges)) / (RANGE[1] - RANGE[0])
    assert tau_mean < 1e-3
    assert np.linalg.norm(XYZ - XYZ_fine) / np.linalg.norm(XYZ_fine) < 0.01


def test_atomic_lines_keep_the_atomic_threshold():
    opts = SpectralOptions()
    assert opts.tau_threshold == 0.01 and opts.tau_threshold_bands > opts.tau_threshold
    sp = scene_spectra({"Na I": 3e18}, T, T, C.atm, 0.05,
                       SpectralOptions(bins=4, wavelength_range=(585e-9, 595e-9), n_temperatures=2,
                                       n_temperatures_lines=2))
    assert sp.report[0].n_lines_refined == 2                 # D1, D2: optically thick, resolved
    assert sp.n_bins > 4


@pytest.mark.parametrize("bad", [0.0, -1.0, float("nan")])
def test_band_threshold_is_validated(bad):
    with pytest.raises((OptionError, ValidationError)):
        SpectralOptions(tau_threshold_bands=bad)
