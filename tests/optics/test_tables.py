"""Per-scene tables: only what the scene needs; Kirchhoff emission; the XYZ projection."""

import numpy as np
import pytest

from flamespec import constants as C
from flamespec.errors import UnknownSpeciesError, ValidationError
from flamespec.optics.tables import SpectralOptions, absorber_fields, scene_spectra, temperature_nodes
from flamespec.render.assemble import build_medium, medium_tables
from flamespec.render.volume import Volume
from flamespec.spectra.planck import planck_radiance_band

OPTS = SpectralOptions(bins=40, n_temperatures=16, n_temperatures_lines=4)


def _vol(T=2000.0, **densities):
    shape = (3, 3, 3)
    nd = {k: np.full(shape, v) for k, v in densities.items()}
    return Volume(np.zeros(3), np.full(3, 0.01), np.full(shape, T), C.atm, nd)


def test_temperature_nodes_span_exactly_and_are_uniform_in_inverse_T():
    T = temperature_nodes(300.0, 2200.0, 9)
    assert T[0] == 300.0 and T[-1] == 2200.0
    assert np.allclose(np.diff(1 / T), np.diff(1 / T)[0])
    with pytest.raises(ValidationError, match="> 0 K"):
        temperature_nodes(0.0, 10.0, 4)


def _fields_of(v):
    return v.temperature, v.number_density, v.soot_volume_fraction


def test_absent_and_lineless_species_are_left_out_with_a_reason():
    v = _vol(Na=1e17, K=0.0, H2O=1e23)
    fields, skipped = absorber_fields(v.temperature, v.number_density, v.soot_volume_fraction)
    assert set(fields) == {"Na I", "H2O"}
    assert "zero density" in skipped["K"]
    medium, spectra = build_medium(v, "spectral", OPTS)
    assert spectra.names == ("Na I",)
    assert "no lines in 360-830 nm" in spectra.skipped["H2O"]


def test_unknown_species_is_a_clear_error():
    with pytest.raises(UnknownSpeciesError, match="Fe"):
        absorber_fields(*_fields_of(_vol(Fe=1e17)))


def test_saha_split_conserves_the_element():
    fields, _ = absorber_fields(*_fields_of(_vol(T=2800.0, Ba=1e17)))
    total = fields["Ba I"] + fields["Ba II"]
    assert np.allclose(total, 1e17, rtol=1e-12)
    assert np.all(fields["Ba II"] > 0.05 * 1e17)     # barium (chi = 5.2 eV) is well ionised at 2800 K


def test_emission_is_kappa_times_planck_band_average():
    spectra = scene_spectra({"Li I": 1e17, "soot": 1e-7}, 1500.0, 2000.0, C.atm, 0.05, OPTS)
    B = planck_radiance_band(spectra.grid.edges, spectra.temperature)
    np.testing.assert_allclose(spectra.emission, spectra.kappa * B[None], rtol=1e-14)
    assert spectra.names == ("Li I", "soot")


def test_xyz_projection_is_exact_for_an_optically_thin_medium():
    # thin limit: L = j * l, linear in j, so projecting j on the CMFs before or after the march is the same
    spectra = scene_spectra({"Na I": 1e17, "soot": 1e-8}, 2000.0, 2000.0, C.atm, 1e-3, OPTS)
    w = np.array([1e9, 1e-8])[:, None]
    j_spectral = (w * spectra.emission[:, 0, :]).sum(0)
    xyz_tables = medium_tables(spectra, "xyz")
    j_xyz = (w * xyz_tables.emission[:, 0, :]).sum(0)
    np.testing.assert_allclose(spectra.radiance_to_XYZ(j_spectral), j_xyz, rtol=1e-12)


def test_empty_volume_renders_the_background_only():
    from flamespec.render.camera import OrthographicCamera
    from flamespec.transport.march import render_image

    v = _vol(Na=0.0)
    medium, spectra = build_medium(v, "spectral", OPTS)
    assert spectra.names == ()
    cam = OrthographicCamera((0.005, -1.0, 0.005), (0.005, 0.0, 0.005), (0, 0, 1), 0.02, 4, 4)
    img = render_image(medium, cam, backend="numpy", progress=False, background=np.full(medium.n_channels, 2.0))
    assert np.all(img == 2.0)


def test_zero_kelvin_cells_are_refused_with_advice():
    v = Volume(np.zeros(3), np.ones(3), np.zeros((2, 2, 2)), C.atm, {})
    with pytest.raises(ValidationError, match="T <= 0 K"):
        build_medium(v, "spectral", OPTS)


def test_molecule_with_no_lines_in_the_window_is_left_out_unmodelled(monkeypatch):
    """H2O and CO2 (bundled lines 4.2-5 um) in a visible render are skipped before their HITRAN model (every
    isotopologue's TIPS table) is built; a molecule whose lines reach the window still gets its model."""
    from flamespec.spectra import bundled

    built = []
    real = bundled.species_model
    monkeypatch.setattr(bundled, "species_model", lambda name: built.append(name) or real(name))
    fields = {"H2O": np.full((2, 2, 2), 1e23), "CO2": np.full((2, 2, 2), 1e23), "soot": np.full((2, 2, 2), 1e-6)}
    sp = scene_spectra(fields, 300.0, 2000.0, 101325.0, 1.0, SpectralOptions(bins=8))
    assert sp.names == ("soot",) and built == []
    assert "no lines in 360-830 nm" in sp.skipped["H2O"] and "no lines in 360-830 nm" in sp.skipped["CO2"]
    sp = scene_spectra({"CO2": np.full(3, 1e23)}, 300.0, 2000.0, 101325.0, 1.0,
                       SpectralOptions(bins=8, wavelength_range=(4.1e-6, 4.3e-6)))
    assert built == ["CO2"] and sp.names == ("CO2",)
