"""Tests of flamespec.render.flames: the shipped flamelet table, the laminar jet, pool fire and seeded flames."""

from __future__ import annotations

import numpy as np
import pytest

from flamespec import constants as C
from flamespec.errors import OutOfRangeError, UnknownSpeciesError, ValidationError
from flamespec.render import flames as F
from flamespec.render.volume import Volume
from flamespec.render.laminar_flames import DEFAULT_HEIGHT_FLAME_LENGTHS
from flamespec.render.seeding import element_total

RES = 24  # small grids keep the tests fast


@pytest.fixture(scope="module")
def table():
    return F.load_flamelet_table("ch4_air")


@pytest.fixture(scope="module")
def candle():
    return F.laminar_diffusion_flame(RES)


@pytest.fixture(scope="module")
def pool():
    return F.pool_fire(RES)


# ---------------------------------------------------------------------------------------------- flamelet table
def test_flamelet_metadata_recorded(table):
    m = table.metadata
    assert m["mechanism"] == "gri30.yaml"
    assert m["cantera_version"].startswith("3.")
    assert m["strain_rate_global_per_s"] > 0 and m["date"]
    assert table.pressure == pytest.approx(C.atm)


def test_flamelet_stoichiometric_mixture_fraction(table):
    """CH4/air: Z_st = 1 / (1 + 4 W_O2 / (W_CH4 Y_O2,air)) = 0.055 (e.g. Peters 2000, Turbulent Combustion;
    Poinsot & Veynante)."""
    assert table.z_stoichiometric == pytest.approx(0.055, abs=0.001)
    # independent check from the stoichiometry CH4 + 2 O2, air Y_O2 = 0.233 (molar masses 16.04, 32.00)
    z_st = 1.0 / (1.0 + 2 * 32.00 / 16.04 / 0.233)
    assert table.z_stoichiometric == pytest.approx(z_st, rel=0.01)


def test_flamelet_peak_temperature(table):
    """Peak T of a low-strain CH4/air counterflow flame lies below the adiabatic 2225 K (strain and
    non-unity Lewis numbers), around 1950-2100 K (Cantera/GRI 3.0; e.g. Puri & Seshadri 1986 measured
    ~1950-2000 K at low strain), and is reached near, slightly rich of, Z_st."""
    assert 1900.0 < table.T.max() < 2230.0
    assert table.metadata["adiabatic_equilibrium_temperature_K"] == pytest.approx(2225.0, abs=10.0)
    z_pk = table.Z[np.argmax(table.T)]
    assert 0.8 * table.z_stoichiometric < z_pk < 1.5 * table.z_stoichiometric


def test_flamelet_boundary_states(table):
    """Z = 0 is air (21 % O2, 300 K), Z = 1 is pure CH4 at 300 K."""
    assert table.T[0] == pytest.approx(300.0) and table.T[-1] == pytest.approx(300.0)
    assert table.mole_fraction("O2", 0.0) == pytest.approx(0.21, abs=1e-6)
    assert table.mole_fraction("CH4", 1.0) == pytest.approx(1.0, abs=1e-6)
    assert np.all(np.diff(table.Z) > 0)
    for X in table.X.values():
        assert np.all(X >= 0) and np.all(X <= 1)


def test_flamelet_element_conservation(table):
    """Element conservation: on the rich side (Z_st < Z < 0.9) the C/H atom ratio carried by the tabulated
    species is that of the fuel CH4 (1/4) to within 20 %.  (Lean of Z_st it drops to ~0.17: with
    mixture-averaged transport H2O/H2 outrun CO2 - differential diffusion, which is physical.)"""
    i = (table.Z > table.z_stoichiometric) & (table.Z < 0.9)
    X = table.X
    c = (X["CO2"] + X["CO"] + X["CH4"] + 2 * X["C2H2"])[i]
    h = (2 * X["H2O"] + 2 * X["H2"] + 4 * X["CH4"] + X["OH"] + 2 * X["C2H2"])[i]
    np.testing.assert_allclose(c / h, 0.25, rtol=0.2)


def test_flamelet_out_of_range(table):
    with pytest.raises(OutOfRangeError):
        table.temperature(1.2)
    with pytest.raises(UnknownSpeciesError):
        table.mole_fraction("NO2x", 0.1)


# ---------------------------------------------------------------------------------------------- laminar jet
def test_jet_mixture_fraction_properties():
    """Schlichting jet with virtual origin: Z = 1 on the axis at the nozzle, the stoichiometric contour closes
    on the axis at the flame length, and its maximum radius is the requested one."""
    L, R, zst = 0.05, 0.006, 0.055
    x0, beta = F.laminar_jet_parameters(L, R, zst)
    assert F.laminar_jet_mixture_fraction(0.0, 0.0, x0, beta) == pytest.approx(1.0)
    assert F.laminar_jet_mixture_fraction(0.0, L, x0, beta) == pytest.approx(zst)
    x = np.linspace(1e-4, L, 4001)
    # contour radius from Z = Z_st: xi^2/4 = sqrt(Z_c/Z_st) - 1
    zc = x0 / (x + x0)
    r_st = 2 * beta * (x + x0) * np.sqrt(np.maximum(np.sqrt(zc / zst) - 1.0, 0.0))
    assert r_st.max() == pytest.approx(R, rel=1e-4)
    np.testing.assert_allclose(F.laminar_jet_mixture_fraction(r_st[:-1], x[:-1], x0, beta), zst, rtol=1e-9)
    # Z decreases monotonically away from the axis and along it
    r = np.linspace(0, 0.03, 50)
    assert np.all(np.diff(F.laminar_jet_mixture_fraction(r, 0.02, x0, beta)) < 0)
    assert np.all(np.diff(F.laminar_jet_mixture_fraction(0.0, x, x0, beta)) < 0)


def test_candle_temperature_bounds(candle, table):
    """Ambient 300 K <= T <= the flamelet peak (< CH4/air adiabatic 2225 K)."""
    T = candle.temperature
    assert T.min() >= 300.0 - 1e-9
    assert T.max() <= table.T.max() + 1e-9 < 2230.0
    assert T.max() > 1900.0  # the reaction zone is resolved even at 24 cells
    assert T.min() < 600.0   # box edges are close to ambient


def test_candle_geometry_and_resolution():
    """``resolution`` N sets the voxel size, 1.5 L_f / N (what it was when the box was 1.5 L_f tall): the taller
    default box gets more cells, not coarser ones."""
    L = 0.05
    for res in (12, 20, 33):
        v = F.laminar_diffusion_flame(res, soot=False)
        assert v.shape[2] == max(v.shape) == round(res * 2.5 / 1.5)  # z (vertical) is the longest axis
        assert v.spacing[2] == pytest.approx(1.5 * L / res, rel=0.02)
        np.testing.assert_allclose(v.spacing, v.spacing[2], rtol=0.1)  # near-cubic voxels
        assert v.soot_volume_fraction is None
    v = F.laminar_diffusion_flame(12, flame_length=0.04)
    assert v.spacing[2] == pytest.approx(1.5 * 0.04 / 12, rel=0.02)
    assert v.bounds_max[2] == pytest.approx(DEFAULT_HEIGHT_FLAME_LENGTHS * 0.04)
    v = F.laminar_diffusion_flame(12, height=0.075)              # an explicit height: the same voxel size
    assert v.shape[2] == 12 and v.bounds_max[2] == pytest.approx(0.075)
    with pytest.raises(ValidationError, match="resolution"):
        F.laminar_diffusion_flame(1)


# NIST ASD energies of the resonance lines' upper levels [cm^-1]: Li 2p 2P3/2, Na 3p 2P3/2, K 4p 2P3/2
_UPPER_LEVEL_CM = {"Li": 14903.66, "Na": 16973.366, "K": 13042.876}


@pytest.mark.parametrize("metal", sorted(_UPPER_LEVEL_CM))
def test_laminar_top_face_not_cut(metal):
    """The default box holds the visible emission: the hot plume above the tip (Z_c ~ x0 / x) has cooled enough at
    the top face that the resonance line's upper-level density n_atom exp(-E_u / kT) is below 1e-4 of its peak
    (1.6e-2 for Na in the old 1.5 L_f box, whose top face showed as a flat cut 72/255 bright; 3.8e-4 at 2 L_f,
    still 6/255; benchmarks/results/laminar_height.md), and the top face is far cooler than the flame."""
    v = F.seeded_flame(metal, RES)
    T = v.temperature
    u = v.number_density[metal] * np.exp(-C.h * C.c * 100.0 * _UPPER_LEVEL_CM[metal] / (C.k * T))
    assert u[..., -1].max() < 1e-4 * u.max()
    assert T[..., -1].max() < 1450.0 < 1900.0 < T.max()
    old = F.seeded_flame(metal, RES, height=1.5 * 0.05)        # the old box: its top face cut the emission
    u_old = old.number_density[metal] * np.exp(-C.h * C.c * 100.0 * _UPPER_LEVEL_CM[metal] / (C.k * old.temperature))
    assert u_old[..., -1].max() > 1e-3 * u_old.max()


def test_candle_species_and_soot(candle, table):
    nd = candle.number_density
    assert set(nd) == {"H2O", "CO2", "CO"}
    for a in nd.values():
        assert np.all(a >= 0)
    # ideal gas + flamelet: X_H2O <= its table maximum
    assert candle.mole_fraction("H2O").max() <= table.X["H2O"].max() + 1e-12
    fv = candle.soot_volume_fraction
    assert 1e-7 <= fv.max() <= 5e-7 + 1e-20 and fv.min() >= 0
    # soot sits on the rich side of the flame (prescribed band around Z = 2 Z_st): where f_v > half its peak
    # the flamelet composition is fuel-rich, X_CO > 0.03 (vs < 0.02 at and lean of Z_st in the table)
    assert np.all(candle.mole_fraction("CO")[fv > 0.5 * fv.max()] > 0.03)
    assert candle.metadata["name"] == "laminar_diffusion_flame" and "gri30" in candle.metadata["sources"]


def test_candle_flame_length_on_axis():
    """Along the axis the hottest point (Z = Z_st, slightly rich) sits near the stated flame length."""
    L = 0.05
    v = F.laminar_diffusion_flame(60, flame_length=L, soot=False)
    i = v.shape[0] // 2
    z = v.axis_centres(2)
    z_hot = z[np.argmax(v.temperature[i, i, :])]
    assert 0.7 * L < z_hot < 1.1 * L


# ---------------------------------------------------------------------------------------------- seeded
@pytest.mark.parametrize("metal", F.SEED_METALS)
def test_seeded_flame_densities(metal):
    v = F.seeded_flame(metal, 16)
    n = element_total(v.number_density, metal)       # the metal in all its forms (atoms, ions, molecules)
    assert n.max() == pytest.approx(1e18, rel=1e-9)
    assert np.all(n >= 0) and 1e16 <= n.max() <= 1e19
    assert v.soot_volume_fraction is None  # blue base by default
    # gas-phase metal only where the aerosol has evaporated (hot zone), none in the cold fuel core/ambient
    assert np.all(n[v.temperature < 700.0] < 1e-3 * n.max())


def test_seeded_flame_peak_and_errors():
    v = F.seeded_flame("Na", 16, number_density_peak=3e16, soot=True)
    assert element_total(v.number_density, "Na").max() == pytest.approx(3e16)
    assert F.seeded_flame("Na", 16, number_density_peak=3e16, chemistry=False).number_density["Na"].max() == \
        pytest.approx(3e16)
    assert v.soot_volume_fraction is not None
    with pytest.raises(UnknownSpeciesError):
        F.seeded_flame("Fe", 16)
    with pytest.raises(ValidationError):
        F.seeded_flame("Na", 16, number_density_peak=-1.0)


# ---------------------------------------------------------------------------------------------- pool fire
def test_mccaffrey_values():
    """McCaffrey (1979): the continuous flame zone has dT_0 = (6.8 / (0.9 sqrt(2 g)))^2 T_inf (~ 850 K at
    293 K); the three zones join (nearly) continuously at z* = 0.08 and 0.2 m kW^-2/5."""
    q = 100e3
    qs = (q / 1e3) ** 0.4
    dT = F.mccaffrey_centreline_temperature_rise(np.array([0.0, 0.01 * qs]), q)
    np.testing.assert_allclose(dT, (6.8 / (0.9 * np.sqrt(2 * C.g_n))) ** 2 * 293.15)
    assert 800.0 < dT[0] < 900.0
    for zs in (0.08, 0.2):
        lo, hi = F.mccaffrey_centreline_temperature_rise(np.array([zs * (1 - 1e-9), zs]) * qs, q)
        assert hi == pytest.approx(lo, rel=0.05)
    z = np.linspace(0.0, 5.0, 200)
    assert np.all(np.diff(F.mccaffrey_centreline_temperature_rise(z, q)) <= 0)


def test_heskestad_and_babrauskas():
    """Heskestad: L = 0.235 Q^0.4 - 1.02 D; Babrauskas heptane D = 0.3 m: ~ 90 kW (computed by hand:
    0.101 * 44.6e6 * pi 0.3^2/4 * (1 - exp(-0.33)) = 89.5 kW)."""
    q = F.babrauskas_pool_heat_release_rate(0.3)
    assert q == pytest.approx(89.5e3, rel=0.01)
    assert F.heskestad_flame_height(0.3, q) == pytest.approx(0.235 * 89.5**0.4 - 0.306, rel=0.01)


def test_pool_fire_bounds_soot_species(pool):
    T = pool.temperature
    assert T.min() >= 293.15 - 1e-9
    assert T.max() <= 293.15 + 1.3 * 853.0 + 1.0  # continuous-zone excess x (1 + turbulence) bound
    assert T.max() > 1100.0
    fv = pool.soot_volume_fraction
    assert 1e-6 <= fv.max() <= 1e-5 and fv.min() >= 0
    for a in pool.number_density.values():
        assert np.all(a >= 0)
    # products never exceed their stoichiometric mole fraction for heptane: X_CO2 = 7/56.38, X_H2O = 8/56.38
    assert pool.mole_fraction("CO2").max() <= 7 / 56.38 * 1.001
    assert pool.mole_fraction("H2O").max() <= 8 / 56.38 * 1.001
    assert max(pool.shape) == RES


def test_pool_fire_seeded_noise_reproducible():
    a = F.pool_fire(16, seed=3)
    b = F.pool_fire(16, seed=3)
    c = F.pool_fire(16, seed=4)
    np.testing.assert_array_equal(a.temperature, b.temperature)
    assert not np.array_equal(a.temperature, c.temperature)
    smooth = F.pool_fire(16, turbulence_intensity=0.0)
    i = smooth.shape[0] // 2
    assert np.all(np.diff(smooth.temperature[i, i, :]) <= 1e-9)  # mean field decays with height


def test_fractal_noise_statistics():
    n = F.fractal_noise((16, 16, 32), np.array([0.01, 0.01, 0.01]), integral_scale=0.1, seed=0)
    assert n.mean() == pytest.approx(0.0, abs=1e-12) and n.std() == pytest.approx(1.0)


# ---------------------------------------------------------------------------------------------- registry
def test_registry():
    ex = F.list_examples()
    assert set(ex) == set(F.EXAMPLES)
    assert {"candle", "pool-fire", "na-flame"} <= set(ex)
    for name, fn in F.EXAMPLES.items():
        assert isinstance(ex[name], str) and ex[name]
    v = F.EXAMPLES["sr-flame"](resolution=12)
    assert isinstance(v, Volume) and max(v.shape) == 20 and "Sr" in v.species   # 12 cells per 1.5 L_f


def test_flames_round_trip(tmp_path):
    v = F.seeded_flame("K", 12, soot=True)
    from flamespec.render.volume import load_volume
    for ext in (".npz", ".nc"):
        u = load_volume(v.save(tmp_path / f"k{ext}"))
        np.testing.assert_array_equal(u.number_density["K"], v.number_density["K"])
        np.testing.assert_array_equal(u.soot_volume_fraction, v.soot_volume_fraction)
