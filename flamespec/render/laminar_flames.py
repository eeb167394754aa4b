"""The laminar built-in flames: a candle-sized CH4/air jet diffusion flame through a shipped Cantera flamelet
(:func:`laminar_diffusion_flame`), and the same flame seeded with a metal salt (:func:`seeded_flame`).

Coordinates and ``resolution`` as in :mod:`flamespec.render.flames`; see ``docs/flames.md`` for the models and
their sources.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from types import MappingProxyType
from typing import Mapping

import numpy as np

from flamespec import constants as C
from flamespec.arrays import readonly
from flamespec.errors import OutOfRangeError, UnknownSpeciesError, ValidationError
from flamespec.render.seeding import DEFAULT_SALTS, seeded_species
from flamespec.render.options import RESOLUTION_RANGE
from flamespec.render.volume import Volume, near_cubic_grid
from flamespec.validate import require_int
from flamespec.spectra.chemiluminescence import excited_state_densities

__all__ = ["FlameletTable", "load_flamelet_table", "flamelet_table_path", "laminar_jet_parameters",
           "laminar_jet_mixture_fraction", "laminar_diffusion_flame", "seeded_flame", "SEED_METALS",
           "laminar_grid_cells", "DEFAULT_HEIGHT_FLAME_LENGTHS", "RESOLUTION_FLAME_LENGTHS"]

_DATA = Path(__file__).resolve().parent / "data"

#: Metals :func:`seeded_flame` accepts (alkali and alkaline-earth flame-test salts, copper, boron, thallium, indium).
SEED_METALS: tuple[str, ...] = ("Li", "Na", "K", "Rb", "Cs", "Ca", "Sr", "Ba", "Cu", "B", "Tl", "In")



# ---------------------------------------------------------------------------------------------- flamelet
@dataclass(frozen=True, eq=False)
class FlameletTable:
    """A steady laminar flamelet tabulated against Bilger's mixture fraction.

    Attributes
    ----------
    Z : ndarray (n,)  mixture fraction [-], increasing from 0 (oxidiser) to 1 (fuel)
    T : ndarray (n,)  temperature [K]
    W : ndarray (n,)  mean molar mass [kg kmol^-1]
    X : Mapping[str, ndarray (n,)]  mole fractions [-]
    pressure : float  [Pa]
    metadata : Mapping[str, object]  Cantera version, mechanism, strain rate, date, Z_st, ...
    """

    Z: np.ndarray
    T: np.ndarray
    W: np.ndarray
    X: Mapping[str, np.ndarray]
    pressure: float
    metadata: Mapping[str, object]

    @property
    def z_stoichiometric(self) -> float:
        """Stoichiometric mixture fraction Z_st [-] (Bilger), as computed by Cantera for the table."""
        return float(self.metadata["Z_stoichiometric"])

    def temperature(self, Z) -> np.ndarray:
        """T(Z) [K], linear interpolation in the table; Z outside [0, 1] raises OutOfRangeError."""
        return np.interp(self._check(Z), self.Z, self.T)

    def mole_fraction(self, species: str, Z) -> np.ndarray:
        """X_species(Z) [-], linear interpolation in the table."""
        if species not in self.X:
            raise UnknownSpeciesError(f"species {species!r} not in the flamelet table (has {sorted(self.X)})")
        return np.interp(self._check(Z), self.Z, self.X[species])

    @staticmethod
    def _check(Z) -> np.ndarray:
        Z = np.asarray(Z, dtype=np.float64)
        if not np.all((Z >= 0.0) & (Z <= 1.0)):
            raise OutOfRangeError("mixture fraction outside the flamelet table range [0, 1] (or not finite)")
        return Z


def flamelet_table_path(name: str = "ch4_air") -> Path:
    """Path of a shipped flamelet table (``flamespec/render/data/flamelet_<name>.npz``)."""
    path = _DATA / f"flamelet_{name}.npz"
    if not path.is_file():
        avail = sorted(p.stem[len("flamelet_"):] for p in _DATA.glob("flamelet_*.npz"))
        raise UnknownSpeciesError(f"no shipped flamelet table {name!r} (available: {avail})")
    return path


@lru_cache(maxsize=8)
def load_flamelet_table(name: str = "ch4_air") -> FlameletTable:
    """Load a shipped flamelet table (produced by ``scripts/make_flamelet.py`` with Cantera).

    References
    ----------
    Peters, N. (1984). Laminar diffusion flamelet models in non-premixed turbulent combustion.
    Prog. Energy Combust. Sci. 10, 319-339 (the state relationship T(Z), Y_k(Z)).
    """
    with np.load(flamelet_table_path(name), allow_pickle=False) as z:
        meta = json.loads(str(z["metadata"]))
        X = {k[2:]: readonly(z[k], np.float64) for k in z.files if k.startswith("X_")}
        return FlameletTable(Z=readonly(z["Z"], np.float64), T=readonly(z["T"], np.float64),
                             W=readonly(z["W"], np.float64), X=MappingProxyType(X),
                             pressure=float(meta["pressure_Pa"]), metadata=MappingProxyType(meta))


# ---------------------------------------------------------------------------------------------- laminar jet
#: max over the stoichiometric contour of s^(3/4) sqrt(1 - s^(1/2)), s = Z_st / Z_c (at s = 9/16): see
#: :func:`laminar_jet_parameters`.
_R_MAX_FACTOR = 2.0 * np.sqrt(0.5625**1.5 - 0.5625**2)


def laminar_jet_parameters(flame_length, flame_radius, z_stoichiometric):
    """Virtual origin x0 [m] and spreading rate beta [-] of the laminar round-jet mixture-fraction field.

    The field of :func:`laminar_jet_mixture_fraction` has its stoichiometric contour closing on the axis at
    ``x = flame_length`` when Z_c(L_f) = x0 / (L_f + x0) = Z_st, i.e. x0 = L_f Z_st / (1 - Z_st).  The
    contour's radius is r = 2 beta (x + x0) sqrt(sqrt(Z_c / Z_st) - 1), whose maximum over x is
    2 beta x0 sqrt(s^1.5 - s^2) / Z_st at s = Z_st / Z_c = 9/16; that maximum is set to ``flame_radius``.

    Parameters
    ----------
    flame_length : float, height of the stoichiometric tip above the nozzle [m]
    flame_radius : float, largest radius of the stoichiometric surface [m]
    z_stoichiometric : float, Z_st [-]

    Returns
    -------
    x0 : float [m]
    beta : float [-], equal to sqrt(3) R / (2 x0) for a nozzle of radius R in Turns' solution (the jet
        Reynolds number follows as Re_d = 2 v_e R / nu = 8 / (sqrt(3) beta)).

    References
    ----------
    Turns, S. R. (2000). An Introduction to Combustion, 2nd ed., McGraw-Hill, ch. 9 (laminar jet flame
    length from the constant-density jet solution, Y_F,c(L_f) = Y_F,stoic).
    """
    if not (0.0 < z_stoichiometric < 1.0 and flame_length > 0.0 and flame_radius > 0.0):
        raise ValidationError("laminar_jet_parameters: need flame_length > 0, flame_radius > 0, 0 < Z_st < 1")
    x0 = flame_length * z_stoichiometric / (1.0 - z_stoichiometric)
    beta = flame_radius * z_stoichiometric / (_R_MAX_FACTOR * x0)
    return x0, beta


def laminar_jet_mixture_fraction(r, x, x0, beta):
    """Mixture fraction of a laminar round jet (Schlichting similarity solution, Sc = 1, constant density).

    Z(r, x) = Z_c(x) / (1 + xi^2 / 4)^2,   Z_c(x) = x0 / (x + x0),   xi = r / (beta (x + x0)).

    This is Turns' (2000) constant-density jet solution Y_F = (3 Q_F / (8 pi D x)) (1 + xi^2/4)^-2 with
    Sc = nu / D = 1 (so Z = Y_F), written with a virtual origin x0 = 3 Q_F / (8 pi nu) so that Z_c = 1 at
    the nozzle (x = 0) instead of diverging; xi = sqrt(3 J_e / (16 pi rho)) r / (nu (x + x0)).

    Parameters
    ----------
    r : array_like, radial distance from the jet axis [m]
    x : array_like, height above the nozzle [m], >= 0
    x0 : float, virtual origin [m] (see :func:`laminar_jet_parameters`)
    beta : float, spreading rate [-]

    Returns
    -------
    ndarray, Z in [0, 1] [-]

    References
    ----------
    Schlichting, H. (1979). Boundary-Layer Theory, 7th ed., McGraw-Hill (round laminar jet).
    Turns, S. R. (2000). An Introduction to Combustion, 2nd ed., ch. 9, "Simplified theoretical
    descriptions" of the laminar jet flame (velocity and fuel mass-fraction fields).
    """
    r = np.asarray(r, dtype=np.float64)
    s = np.asarray(x, dtype=np.float64) + x0
    xi = r / (beta * s)
    return (x0 / s) / (1.0 + 0.25 * xi * xi) ** 2


def _flamelet_fields(Z, table: FlameletTable, species, pressure):
    T = table.temperature(Z)
    n_tot = pressure / (C.k * T)  # ideal gas [m^-3]
    nd = {sp: table.mole_fraction(sp, Z) * n_tot for sp in species}
    return T, nd


def _soot_prescribed_laminar(Z, height, z_st, fv_peak, flame_length):
    """Prescribed soot in the rich sooting band of the laminar flame (see docs/flames.md).

    f_v = fv_peak exp(-0.5 (ln(Z / (2 Z_st)) / 0.3)^2) (1 - exp(-(h / (0.25 L_f))^2)):
    a log-normal band centred on Z = 2 Z_st (the rich side where C2H2-driven soot growth happens), switched
    on with height (inception needs residence time: the blue base).  Prescribed, not computed.
    """
    lz = np.log(np.maximum(Z, 1e-300) / (2.0 * z_st))
    return fv_peak * np.exp(-0.5 * (lz / 0.3) ** 2) * -np.expm1(-(height / (0.25 * flame_length)) ** 2)


def laminar_diffusion_flame(resolution: int = 64, *, flame_length: float = 0.05, flame_radius: float = 0.006,
                            soot: bool = True, soot_peak: float = 5e-7,
                            species=("H2O", "CO2", "CO"), table: str = "ch4_air",
                            height: float | None = None, half_width: float | None = None,
                            chemiluminescence: Mapping[str, float] | None = None) -> Volume:
    """A candle-sized laminar CH4/air jet diffusion flame at 1 atm.

    Mixture fraction from :func:`laminar_jet_mixture_fraction`; temperature and species from the shipped
    Cantera/GRI-Mech 3.0 counterflow flamelet (:func:`load_flamelet_table`); soot prescribed (see
    :func:`_soot_prescribed_laminar` and docs/flames.md).

    Parameters
    ----------
    resolution : int, cells per 1.5 flame lengths (voxel size 1.5 L_f / resolution; the default 2.5 L_f box has
        round(resolution * 2.5 / 1.5) cells along its vertical axis, see :func:`laminar_grid_cells`)
    flame_length : float, height of the stoichiometric flame tip [m] (candle: 0.03-0.08)
    flame_radius : float, largest radius of the stoichiometric surface [m]
    soot : bool, include the prescribed soot volume fraction
    soot_peak : float, peak soot volume fraction [-] (candle / small laminar flames: 1e-7 .. 1e-6)
    species : iterable of str, flamelet species to store (H2O, CO2, CO, H2, O2, CH4, N2, OH, C2H2)
    table : str, shipped flamelet table name
    height, half_width : float, box height (default :data:`DEFAULT_HEIGHT_FLAME_LENGTHS` = 2.5 L_f, tall enough that
        the hot plume above the tip is not cut visibly) and half-width (default 4 flame_radius) [m]
    chemiluminescence : optional peak excited-state mole fractions {"CH*": x, "C2*": x, "OH*": x}: adds the
        non-LTE emitters' densities in the reaction zone (:func:`flamespec.spectra.chemiluminescence.
        excited_state_densities`, about Z_st); None (default): no emitters, as before (no sourced yields ship)

    Returns
    -------
    Volume with temperature [K], pressure = table pressure [Pa], number densities [m^-3], f_v [-].

    References
    ----------
    Peters, N. (1984) Prog. Energy Combust. Sci. 10, 319 (flamelet state relationships);
    Turns, S. R. (2000) An Introduction to Combustion, ch. 9 (laminar jet);
    Smith, G. P. et al. GRI-Mech 3.0; Bilger, R. W. (1979) (mixture fraction).
    """
    vol, _ = _laminar(resolution, flame_length, flame_radius, soot, soot_peak, species, table, height, half_width,
                      chemiluminescence)
    return vol


#: Default box height in flame lengths: the plume above the tip stays hot (Z_c ~ x0 / x on the axis), and a box of
#: 1.5 L_f cut it at 1794 K, a flat top 92/227 and 72/227 bright in the displayed Cu and Na flames; at 2.5 L_f the
#: top layer is at 1383 K and the cut is invisible (benchmarks/results/laminar_height.md: image luminance lost
#: through the top face <= 4.8e-3 at 1.5 L_f, <= 2.1e-6 at 2.5 L_f for the eight lineup metals; 0/255 at the top
#: edge of every displayed flame).
DEFAULT_HEIGHT_FLAME_LENGTHS = 2.5
#: ``resolution`` counts the cells over this many flame lengths (the voxel size h = 1.5 L_f / resolution, as when
#: the box was 1.5 L_f tall), so a taller box gets more cells, not coarser ones.
RESOLUTION_FLAME_LENGTHS = 1.5


def laminar_grid_cells(resolution: int, flame_length: float, height: float) -> int:
    """Cells along the vertical axis of a laminar flame's box of ``height`` [m]: voxel size
    h = :data:`RESOLUTION_FLAME_LENGTHS` L_f / ``resolution``, round(height / h) cells (at least 2)."""
    resolution = require_int("resolution", int(resolution) if isinstance(resolution, np.integer) else resolution,
                             *RESOLUTION_RANGE, what="an integer number of cells per 1.5 flame lengths")
    n = int(round(resolution * height / (RESOLUTION_FLAME_LENGTHS * flame_length)))
    return max(RESOLUTION_RANGE[0], n)


def _laminar(resolution, flame_length, flame_radius, soot, soot_peak, species, table, height, half_width,
             chemiluminescence=None):
    tab = load_flamelet_table(table)
    z_st = tab.z_stoichiometric
    H = DEFAULT_HEIGHT_FLAME_LENGTHS * flame_length if height is None else float(height)
    hw = 4.0 * flame_radius if half_width is None else float(half_width)
    if not (H > 0 and hw > 0):
        raise ValidationError("laminar_diffusion_flame: height and half_width must be > 0 m")
    x0, beta = laminar_jet_parameters(flame_length, flame_radius, z_st)
    lo, hi = np.array([-hw, -hw, 0.0]), np.array([hw, hw, H])
    shape, (xc, yc, zc) = near_cubic_grid(laminar_grid_cells(resolution, flame_length, max(H, 2.0 * hw)), lo, hi)
    r = np.hypot(xc[:, None, None], yc[None, :, None])
    Z = laminar_jet_mixture_fraction(r, zc[None, None, :], x0, beta)
    T, nd = _flamelet_fields(Z, tab, tuple(species), tab.pressure)
    if chemiluminescence:
        nd.update(excited_state_densities(Z, T, tab.pressure, z_st, chemiluminescence))
    fv = (_soot_prescribed_laminar(Z, np.broadcast_to(zc[None, None, :], Z.shape), z_st, soot_peak, flame_length)
          if soot else None)
    meta = {
        "name": "laminar_diffusion_flame", "model": (
            f"laminar round-jet mixture fraction (Schlichting/Turns, Sc=1, virtual origin x0={x0:.4g} m, "
            f"beta={beta:.4g}) through a counterflow flamelet; flame length {flame_length} m, "
            f"radius {flame_radius} m; soot {'prescribed, peak ' + format(soot_peak, '.3g') if soot else 'none'}"),
        "sources": ("Turns 2000 ch.9; Schlichting 1979; Peters 1984; "
                    f"Cantera {tab.metadata['cantera_version']} {tab.metadata['mechanism']} counterflow flamelet, "
                    f"global strain {tab.metadata['strain_rate_global_per_s']} 1/s, {tab.metadata['date']}"),
        "flamelet_table": table, "z_stoichiometric": repr(z_st),
    }
    return Volume(lo, hi, T, tab.pressure, nd, fv, meta), Z


# ---------------------------------------------------------------------------------------------- seeded
def seeded_flame(metal: str, resolution: int = 64, number_density_peak: float = 1e18, *, soot: bool = False,
                 vaporisation_temperature: float = 1200.0, vaporisation_width: float = 50.0,
                 salt: str | None = None, chemistry: bool = True, **flame_kwargs) -> Volume:
    """The laminar flame of :func:`laminar_diffusion_flame` with a metal salt carried by the fuel.

    The metal is a passive tracer of the fuel stream, so its total elemental number density is
    n_M = c Z rho / W, i.e. proportional to the mixture fraction Z times the molar density p / (k T)
    of the gas; it is counted as gas phase only where the aerosol has evaporated, with a logistic switch
    g(T) = 1 / (1 + exp(-(T - T_vap) / dT)) (prescribed).  The constant c is set so the maximum over the
    volume equals ``number_density_peak``.

    Parameters
    ----------
    metal : str, one of :data:`SEED_METALS`
    resolution : int, cells per 1.5 flame lengths (as :func:`laminar_diffusion_flame`)
    number_density_peak : float, peak total gas-phase metal number density [m^-3]; realistic flame-photometry
        seeding is 1e16 .. 1e19 (see docs/flames.md for the estimate); must be > 0
    soot : bool, default False (a clean, blue base so the atomic emission dominates)
    vaporisation_temperature, vaporisation_width : float [K], the logistic evaporation switch
    salt : the salt fed (default :data:`flamespec.render.seeding.DEFAULT_SALTS`: the chloride, boric acid for B)
    chemistry : split the metal among atoms, ions and molecules by the flame equilibrium at each voxel's T and
        mixture fraction (:mod:`flamespec.render.seeding`); the volume then holds the metal's key (atoms + ions)
        and its molecules ("SrOH", "SrO2H2", ...).  False: the metal's total density under its key
    **flame_kwargs : passed to :func:`laminar_diffusion_flame`

    References
    ----------
    Alkemade, C. Th. J., Hollander, Tj., Snelleman, W., Zeegers, P. J. Th. (1982). Metal Vapours in
    Flames, Pergamon (metal salts aspirated into flames; passive transport with the fuel/unburnt gas).
    """
    if metal not in SEED_METALS:
        raise UnknownSpeciesError(f"seeded_flame: metal {metal!r} not one of {SEED_METALS}")
    if not (np.isfinite(number_density_peak) and number_density_peak > 0.0):
        raise ValidationError(f"seeded_flame: number_density_peak must be a finite positive density [m^-3], "
                              f"got {number_density_peak!r}")
    kw = dict(flame_length=0.05, flame_radius=0.006, soot_peak=5e-7, species=("H2O", "CO2", "CO"),
              table="ch4_air", height=None, half_width=None, chemiluminescence=None)
    unknown = set(flame_kwargs) - set(kw)
    if unknown:
        raise TypeError(f"seeded_flame: unexpected keyword arguments {sorted(unknown)}")
    kw.update(flame_kwargs)
    base, Z = _laminar(resolution, kw["flame_length"], kw["flame_radius"], soot, kw["soot_peak"], kw["species"],
                       kw["table"], kw["height"], kw["half_width"], kw["chemiluminescence"])
    T = base.temperature
    g = 0.5 * (1.0 + np.tanh(0.5 * (T - vaporisation_temperature) / vaporisation_width))  # logistic, overflow-free
    shape_fn = Z * base.pressure / (C.k * T) * g
    if not shape_fn.max() > 0.0:
        raise OutOfRangeError(f"seeded_flame: no voxel is above the vaporisation temperature "
                              f"{vaporisation_temperature} K")
    n_M = number_density_peak * shape_fn / shape_fn.max()
    nd = dict(base.number_density)
    nd[metal] = n_M
    if chemistry:
        tab = load_flamelet_table(kw["table"])
        g_n = 0.5 * (1.0 + np.tanh(0.5 * (tab.T - vaporisation_temperature) / vaporisation_width))
        n_nodes = number_density_peak * tab.Z * tab.pressure / (C.k * tab.T) * g_n / shape_fn.max()
        nd.update(seeded_species(salt or DEFAULT_SALTS[metal], Z, n_M, tab.Z, tab.T, n_nodes, tab.pressure))
    meta = dict(base.metadata)
    meta.update(name=f"seeded_flame_{metal}",
                model=meta["model"] + f"; {metal} carried with the fuel, n ~ Z p/(kT) x logistic evaporation "
                      f"(T_vap={vaporisation_temperature} K), peak {number_density_peak:.3g} m^-3",
                sources=meta["sources"] + "; Alkemade et al. 1982 (Metal Vapours in Flames)"
                + ("; flame chemistry: Cantera TP equilibrium on NASA Glenn thermodynamic data (McBride, Zehe & "
                   f"Gordon 2002), salt {salt or DEFAULT_SALTS[metal]}" if chemistry else ""))
    return Volume(base.bounds_min, base.bounds_max, T, base.pressure, nd, base.soot_volume_fraction, meta)
