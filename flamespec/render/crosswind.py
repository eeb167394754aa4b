"""Fires in a crosswind (P&P 2006 Fig. 4): the pool fire of :mod:`flamespec.render.pool_fires` tilted and bent
downwind.

The flame leans by the angle of the AGA correlation (:func:`flame_tilt_angle`), its axis straight up to the flame
tip; above it the buoyant plume bends over along Briggs' "2/3 law" trajectory (:func:`plume_axis`), joined to the
flame axis with the same position and slope.  The fields themselves are those of the upright
:func:`~flamespec.render.pool_fires.pool_fire` (McCaffrey centre-line temperatures, Heskestad widths, fractal
turbulence, products and soot), built along the axis' arc length and mapped onto the bent axis: in the flame each
horizontal section is the upright fire's section at the same arc length shifted downwind (the tilted-cylinder
flame of the AGA model, its base the pool); in the plume each voxel is projected onto the bent axis (arc length,
offset perpendicular to it); the two maps are blended over one diameter above the flame tip (see :func:`_project`),
and the fields interpolated trilinearly.  Zero wind gives the upright fire back.

Coordinates and ``resolution`` as in :mod:`flamespec.render.flames` (z up, the pool centred on x = y = 0 at z = 0,
``resolution`` cells along the box's longest axis); the wind blows along ``wind_direction_deg`` (0: +x, 90: +y).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.ndimage import map_coordinates
from scipy.spatial import cKDTree

from flamespec import constants as C
from flamespec.errors import OutOfRangeError, ValidationError
from flamespec.render.pool_fires import (
    babrauskas_pool_heat_release_rate,
    heskestad_flame_height,
    heskestad_plume_half_width,
    mccaffrey_centreline_temperature_rise,
    pool_fire,
)
from flamespec.render.volume import Volume, near_cubic_grid

__all__ = ["characteristic_wind_speed", "flame_tilt_angle", "briggs_buoyancy_flux", "PlumeAxis", "plume_axis",
           "crosswind_fire", "heptane_pool_fire", "bonfire_crosswind", "AIR_MOLAR_MASS", "AIR_CP"]

#: Mean molar mass of dry air [kg mol^-1] (US Standard Atmosphere 1976: 28.9644 kg/kmol).
AIR_MOLAR_MASS = 28.9644e-3
#: Specific heat of air at constant pressure near 300 K [J kg^-1 K^-1] (Briggs' buoyancy flux).
AIR_CP = 1005.0
#: Heptane's heat of combustion [J kg^-1] (Babrauskas 1983, as :func:`babrauskas_pool_heat_release_rate`).
HEPTANE_HEAT_OF_COMBUSTION = 44.6e6
#: Arc length of the fire's axis the volume holds, in flame heights (the upright pool fire's box is 1.5 L tall).
AXIS_LENGTH_FLAME_HEIGHTS = 1.5


def _air_density(ambient_temperature: float, pressure: float = C.atm) -> float:
    """Ideal-gas density of dry air [kg m^-3]."""
    return pressure * AIR_MOLAR_MASS / (C.k * C.N_A * ambient_temperature)


def characteristic_wind_speed(mass_flux, diameter, density):
    """u_c = (g m'' D / rho)^(1/3) [m s^-1], the velocity scale of the fire's buoyancy (Thomas 1963).

    Parameters
    ----------
    mass_flux : float, burning rate per unit pool area m'' [kg m^-2 s^-1]
    diameter : float, pool diameter D [m]
    density : float, the reference density rho [kg m^-3] (air in Thomas' scaling; see :func:`flame_tilt_angle`)
    """
    if not (mass_flux > 0 and diameter > 0 and density > 0):
        raise ValidationError("characteristic_wind_speed: mass_flux, diameter and density must be > 0")
    return (C.g_n * mass_flux * diameter / density) ** (1.0 / 3.0)


def flame_tilt_angle(wind_speed, mass_flux, diameter, density):
    """Flame tilt from the vertical [rad] in a crosswind, the AGA correlation (AGA 1974, as reviewed by Mudan 1984):

    cos(theta) = 1 for u* <= 1,  cos(theta) = u*^(-1/2) for u* > 1,  u* = U / (g m'' D / rho)^(1/3).

    Parameters
    ----------
    wind_speed : array_like, U [m s^-1], >= 0
    mass_flux : float, burning rate per unit pool area m'' [kg m^-2 s^-1]
    diameter : float, D [m]
    density : float, rho [kg m^-3]: ambient air as in Thomas (1963); some reviews (e.g. the SFPE handbook) write the
        fuel vapour's density here instead - pass it to follow them

    References
    ----------
    Mudan 1984 (the American Gas Association's 1974 correlation, LNG Safety Program, Project IS-3-1, as used for
    pool-fire radiation); Thomas 1963 (the scaling velocity).
    """
    U = np.asarray(wind_speed, dtype=np.float64)
    if np.any(~np.isfinite(U)) or np.any(U < 0):
        raise ValidationError("flame_tilt_angle: wind_speed must be finite and >= 0 m/s")
    u_star = U / characteristic_wind_speed(mass_flux, diameter, density)
    cos_t = np.where(u_star <= 1.0, 1.0, 1.0 / np.sqrt(np.maximum(u_star, 1.0)))
    return np.arccos(cos_t)


def briggs_buoyancy_flux(heat_release_rate, ambient_temperature: float = 293.15, radiative_fraction: float = 0.3):
    """Buoyancy flux of a fire plume, F = g Q_c / (pi rho_a c_p T_a) [m^4 s^-3] (Briggs 1975), Q_c = (1 - chi_r) Q
    the convective heat release rate [W]; rho_a the ideal-gas density of dry air at T_a and 1 atm."""
    q_c = (1.0 - radiative_fraction) * float(heat_release_rate)
    return C.g_n * q_c / (np.pi * _air_density(ambient_temperature) * AIR_CP * ambient_temperature)


@dataclass(frozen=True)
class PlumeAxis:
    """The bent axis of a fire in a crosswind, sampled densely from the pool centre.

    Attributes
    ----------
    s : ndarray (n,), arc length along the axis [m], from 0 at the pool centre
    rho : ndarray (n,), horizontal distance downwind [m]
    z : ndarray (n,), height [m]
    tilt : ndarray (n,), the axis' angle from the vertical [rad]
    flame_tilt : float, the flame's tilt (AGA) [rad]
    """

    s: np.ndarray
    rho: np.ndarray
    z: np.ndarray
    tilt: np.ndarray
    flame_tilt: float


def plume_axis(length, flame_height, flame_tilt, wind_speed, buoyancy_flux, n: int = 4001) -> PlumeAxis:
    """The axis of a fire in a crosswind up to arc length ``length`` [m].

    The flame (arc length s <= L, the flame height along its axis) is straight, tilted by ``flame_tilt``; above its
    tip the plume follows Briggs' 2/3 law, z - z_v = a (x - x_v)^(2/3), a = 1.6 F^(1/3) / U (Briggs 1975), with the
    virtual origin (x_v, z_v) chosen so that the curve passes through the flame tip with the flame's slope
    (x - x_v = (2 a tan(theta) / 3)^3 there): position and direction are continuous (a prescribed join).  With no
    wind the axis is vertical.
    """
    if not (length > 0 and flame_height > 0):
        raise ValidationError("plume_axis: length and flame_height must be > 0 m")
    th = float(flame_tilt)
    s = np.linspace(0.0, float(length), int(n))
    if wind_speed <= 0:
        return PlumeAxis(s, np.zeros_like(s), s.copy(), np.zeros_like(s), 0.0)
    a = 1.6 * buoyancy_flux ** (1.0 / 3.0) / float(wind_speed)
    L = min(float(flame_height), float(length))
    rho_t, z_t = L * np.sin(th), L * np.cos(th)
    X_t = (2.0 * a * np.tan(th) / 3.0) ** 3
    x_v, z_v = rho_t - X_t, z_t - a * X_t ** (2.0 / 3.0)
    # above the tip: sample the 2/3-law curve by its horizontal coordinate, then resample by arc length
    X = X_t + np.linspace(0.0, 1.0, int(n)) ** 2 * max(float(length), 1e-9) * 2.0   # dense near the tip
    zb = z_v + a * np.cbrt(X * X)
    dzdx = np.where(X > 0, (2.0 / 3.0) * a / np.cbrt(np.maximum(X, 1e-300)), np.inf)
    seg = np.hypot(np.diff(X), np.diff(zb))
    sb = L + np.concatenate([[0.0], np.cumsum(seg)])
    tilt_b = np.arctan2(1.0, dzdx)                       # angle from the vertical: tan = dx/dz
    flame = s <= L
    rho = np.where(flame, s * np.sin(th), np.interp(s, sb, x_v + X))
    z = np.where(flame, s * np.cos(th), np.interp(s, sb, zb))
    tilt = np.where(flame, th, np.interp(s, sb, tilt_b))
    return PlumeAxis(s, rho, z, tilt, th)


def crosswind_fire(resolution: int = 64, *, diameter: float = 1.0, wind_speed: float = 2.0,
                   wind_direction_deg: float = 0.0, mass_flux: float | None = None,
                   heat_of_combustion: float = HEPTANE_HEAT_OF_COMBUSTION, ambient_temperature: float = 293.15,
                   tilt_density: float | None = None, radiative_fraction: float = 0.3, seed: int = 0,
                   **pool_kwargs) -> Volume:
    """A pool fire in a crosswind: the upright :func:`~flamespec.render.pool_fires.pool_fire` mapped onto the bent
    axis of :func:`plume_axis` (see the module docstring).

    Parameters
    ----------
    resolution : int, cells along the box's longest axis
    diameter : float, pool (fire-bed) diameter D [m]
    wind_speed : float, U [m s^-1], >= 0
    wind_direction_deg : float, the direction the wind blows towards, from +x towards +y [deg]
    mass_flux : float or None, burning rate per unit area m'' [kg m^-2 s^-1]; None: n-heptane's (Babrauskas 1983,
        m''_inf (1 - exp(-k beta D)))
    heat_of_combustion : float [J kg^-1]; Q = m'' dH_c pi D^2 / 4
    ambient_temperature : float [K]
    tilt_density : float or None, the density in the AGA correlation's u* [kg m^-3]; None: ambient air
    radiative_fraction : float, chi_r (the products' dilution in pool_fire, and the convective part of Q in F)
    seed : int, the turbulence's seed
    **pool_kwargs : passed to :func:`~flamespec.render.pool_fires.pool_fire` (turbulence_intensity, soot_peak,
        adiabatic_temperature, fuel_formula); its box (height, half_width) is set here

    Returns
    -------
    Volume with T [K], H2O and CO2 [m^-3], f_v [-]; the metadata records Q, L, the tilt and u*.

    References
    ----------
    Mudan 1984 (AGA flame tilt); Thomas 1963; Briggs 1975 (plume trajectory); the pool fire's: McCaffrey 1979,
    Heskestad 1983 and 1984, Babrauskas 1983.
    """
    bad = set(pool_kwargs) & {"height", "half_width", "heat_release_rate", "diameter", "noise_shift_m",
                              "noise_resolution"}
    if bad:
        raise TypeError(f"crosswind_fire: {sorted(bad)} are set by crosswind_fire itself")
    if not (diameter > 0 and np.isfinite(wind_speed) and wind_speed >= 0):
        raise ValidationError("crosswind_fire: need diameter > 0 m and a finite wind_speed >= 0 m/s")
    area = 0.25 * np.pi * diameter**2
    if mass_flux is None:
        mass_flux = babrauskas_pool_heat_release_rate(diameter) / (HEPTANE_HEAT_OF_COMBUSTION * area)
    Q = float(mass_flux) * float(heat_of_combustion) * area
    L = heskestad_flame_height(diameter, Q)
    if not L > 0:
        raise OutOfRangeError(f"crosswind_fire: Heskestad flame height {L:.3g} m <= 0 for D={diameter} m, Q={Q:.3g} W")
    rho_a = _air_density(ambient_temperature)
    theta = float(flame_tilt_angle(wind_speed, mass_flux, diameter, tilt_density or rho_a))
    u_star = wind_speed / characteristic_wind_speed(mass_flux, diameter, tilt_density or rho_a)
    s_max = AXIS_LENGTH_FLAME_HEIGHTS * L
    axis = plume_axis(s_max, L, theta, wind_speed, briggs_buoyancy_flux(Q, ambient_temperature, radiative_fraction))
    # the upright fire's half-width, as pool_fire's default: max(D, 2.5 b_H) at the top of its box
    dT_top = mccaffrey_centreline_temperature_rise(s_max, Q, ambient_temperature)
    hw = max(diameter, 2.5 * float(heskestad_plume_half_width(s_max, diameter, Q, dT_top, ambient_temperature)))
    lo, hi, e_w, e_c = _box(axis, hw, np.deg2rad(wind_direction_deg))
    shape, (xc, yc, zc) = near_cubic_grid(resolution, lo, hi)
    h = float(np.max((hi - lo) / np.asarray(shape)))
    up_res = int(max(2, round(max(s_max, 2.0 * hw) / h)))
    up = pool_fire(up_res, diameter=diameter, heat_release_rate=Q, ambient_temperature=ambient_temperature,
                   seed=seed, radiative_fraction=radiative_fraction, height=s_max, half_width=hw, **pool_kwargs)
    X = np.stack(np.meshgrid(xc, yc, zc, indexing="ij"), axis=-1).reshape(-1, 3)
    a_up, c_up, s_up = _project(X, axis, e_w, e_c, L, diameter)
    # voxel-centre index coordinates in the upright volume (centres at lo + (i + 1/2) h_u)
    h_u = (np.asarray(up.bounds_max) - np.asarray(up.bounds_min)) / np.asarray(up.shape)
    idx = np.stack([(a_up - up.bounds_min[0]) / h_u[0] - 0.5, (c_up - up.bounds_min[1]) / h_u[1] - 0.5,
                    (s_up - up.bounds_min[2]) / h_u[2] - 0.5])
    inside = (np.abs(a_up) <= hw) & (np.abs(c_up) <= hw) & (s_up <= s_max)

    def sample(field, outside):
        v = map_coordinates(np.asarray(field, dtype=np.float64), idx, order=1, mode="nearest")
        return np.where(inside, v, outside).reshape(shape)

    T = sample(up.temperature, ambient_temperature)
    nd = {k: sample(v, 0.0) for k, v in up.number_density.items()}
    fv = sample(up.soot_volume_fraction, 0.0) if up.soot_volume_fraction is not None else None
    meta = dict(up.metadata)
    meta.update(name="crosswind_fire",
                model=meta["model"] + f"; crosswind U={wind_speed} m/s towards {wind_direction_deg} deg, u*="
                      f"{u_star:.3g}, flame tilt {np.rad2deg(theta):.1f} deg (AGA), plume bent by Briggs' 2/3 law",
                sources=meta["sources"] + "; AGA 1974 flame tilt via Mudan 1984 Prog. Energy Combust. Sci.; Thomas 1963; "
                        "Briggs 1975 plume rise",
                flame_tilt_deg=repr(float(np.rad2deg(theta))), u_star=repr(float(u_star)),
                wind_speed_m_s=repr(float(wind_speed)), wind_direction_deg=repr(float(wind_direction_deg)))
    return Volume(lo, hi, T, float(np.mean(up.pressure)), nd, fv, meta)


def _box(axis: PlumeAxis, hw: float, alpha: float):
    """Box around the axis: at each axis point a disc of radius ``hw``, horizontally (the flame's oblique sections,
    at most hw along and across the wind) and perpendicular to the axis (up to hw sin(tilt) above the axis point);
    the ground z = 0 is the floor."""
    e_w = np.array([np.cos(alpha), np.sin(alpha), 0.0])
    e_c = np.array([-np.sin(alpha), np.cos(alpha), 0.0])
    ca, sa = abs(np.cos(alpha)), abs(np.sin(alpha))
    dw = np.full_like(axis.tilt, hw)          # the flame's horizontal sections keep the full radius (oblique map)
    ext = []
    for k in (0, 1):
        centre = axis.rho * e_w[k]
        half = dw * (ca if k == 0 else sa) + hw * (sa if k == 0 else ca)
        ext.append((float(np.min(centre - half)), float(np.max(centre + half))))
    z_hi = float(np.max(axis.z + hw * np.sin(axis.tilt)))
    lo = np.array([ext[0][0], ext[1][0], 0.0])
    hi = np.array([ext[0][1], ext[1][1], max(z_hi, float(axis.z[-1]))])
    return lo, hi, e_w, e_c


def _project(X, axis: PlumeAxis, e_w, e_c, flame_height: float, blend: float):
    """Each point's coordinates (a, c, s) in the upright fire's frame: offsets along and across the wind, and the
    arc length along the axis whose upright height s the point takes.

    In the flame (arc length <= L) the map is oblique, as the tilted-cylinder flame of the AGA model: the horizontal
    section at height z is the upright fire's section at s(z), shifted downwind by rho(z) (so the fire's base is the
    pool itself).  In the plume above (arc length >= L + ``blend``) it is the projection onto the bent axis: the
    nearest axis point's arc length and the offset perpendicular to the axis (a horizontal section would smear a
    plume bent towards the horizontal).  In between, the two maps' coordinates are blended (smoothstep)."""
    # oblique map: z -> (s, rho) along the axis (z rises monotonically along it: the tilt stays below 90 deg)
    s_o = np.interp(X[:, 2], axis.z, axis.s)
    r_o = np.interp(X[:, 2], axis.z, axis.rho)
    h = X[:, :2] - r_o[:, None] * e_w[None, :2]
    a_o, c_o = h @ e_w[:2], h @ e_c[:2]
    # perpendicular map: the nearest of ~256 axis points, then the projection onto its tangent line (first order in
    # the point spacing; exact for a straight axis).  A denser tree costs more than it gains: nearest-neighbour
    # queries against a near-straight curve visit many nodes (4001 points: 19 s for 1.2e6 voxels, 256: ~1 s).
    k = max(1, axis.s.size // 256)
    sub = np.arange(0, axis.s.size, k)
    P = np.stack([axis.rho[sub] * e_w[0], axis.rho[sub] * e_w[1], axis.z[sub]], axis=-1)
    tl = axis.tilt[sub]
    t = np.stack([np.sin(tl) * e_w[0], np.sin(tl) * e_w[1], np.cos(tl)], axis=-1)
    n_a = np.stack([np.cos(tl) * e_w[0], np.cos(tl) * e_w[1], -np.sin(tl)], axis=-1)
    _, j = cKDTree(P).query(X, workers=-1)
    d = X - P[j]
    s_p = np.clip(axis.s[sub][j] + np.einsum("ij,ij->i", d, t[j]), 0.0, None)
    a_p, c_p = np.einsum("ij,ij->i", d, n_a[j]), d @ e_c
    u = np.clip((s_p - flame_height) / blend, 0.0, 1.0)
    w = 1.0 - u * u * (3.0 - 2.0 * u)                 # 1 in the flame, 0 in the plume
    return w * a_o + (1 - w) * a_p, w * c_o + (1 - w) * c_p, w * s_o + (1 - w) * s_p


def heptane_pool_fire(resolution: int = 64, **kw) -> Volume:
    """P&P Fig. 4: a 1 m n-heptane pool fire (Babrauskas burning rate, Q ~ 2.4 MW) in a 1 m/s breeze (u* ~ 1.2,
    tilt ~ 25 deg by the AGA correlation)."""
    args = dict(diameter=1.0, wind_speed=1.0)
    args.update(kw)
    return crosswind_fire(resolution, **args)


def bonfire_crosswind(resolution: int = 64, **kw) -> Volume:
    """P&P Fig. 4: a 1 m wood bonfire in a 3 m/s crosswind.

    Prescribed fuel (not from a correlation): burning rate 0.025 kg m^-2 s^-1 of a well-ventilated wood fire bed,
    heat of combustion of the volatiles 17.5 MJ/kg (dry wood 17-20 MJ/kg), so Q ~ 344 kW and the Heskestad flame
    height ~ 1.4 m; products of C6H10 (cellulose's C/H ratio; its oxygen ignored, which lowers X_CO2 and X_H2O by
    ~20 %), adiabatic flame temperature 2000 K, soot peak 1e-6 (less sooty than heptane)."""
    args = dict(diameter=1.0, wind_speed=3.0, mass_flux=0.025, heat_of_combustion=17.5e6, fuel_formula=(6, 10),
                adiabatic_temperature=2000.0, soot_peak=1e-6)
    args.update(kw)
    return crosswind_fire(resolution, **args)
