"""Tests of flamespec.render.crosswind: the AGA flame tilt, the bent plume axis, and the crosswind fires (P&P Fig. 4)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from flamespec.errors import ValidationError
from flamespec.render import crosswind as W
from flamespec.render import flames as F
from flamespec.render.scene import load_scene

RES = 32
D, MF, RHO = 1.0, 0.0674, 1.2    # a 1 m heptane pool's burning rate (0.101 (1 - e^-1.1) kg m^-2 s^-1), air


@pytest.mark.parametrize("u_star, theta_deg", [(0.0, 0.0), (0.5, 0.0), (1.0, 0.0), (2.0, 45.0), (4.0, 60.0),
                                               (9.0, 70.528779)])
def test_tilt_follows_the_aga_correlation(u_star, theta_deg):
    """cos(theta) = 1 for u* <= 1 and u*^(-1/2) above (AGA 1974; Mudan 1984): u* = 2, 4, 9 give 45, 60 and
    arccos(1/3) = 70.53 deg."""
    U = u_star * (9.80665 * MF * D / RHO) ** (1.0 / 3.0)
    assert np.rad2deg(W.flame_tilt_angle(U, MF, D, RHO)) == pytest.approx(theta_deg, abs=1e-6)


def test_tilt_is_monotonic_and_checked():
    U = np.linspace(0.0, 20.0, 201)
    th = W.flame_tilt_angle(U, MF, D, RHO)
    assert np.all(np.diff(th) >= 0) and th.max() < np.pi / 2
    with pytest.raises(ValidationError):
        W.flame_tilt_angle(-1.0, MF, D, RHO)
    with pytest.raises(ValidationError):
        W.characteristic_wind_speed(0.0, D, RHO)


def test_axis_is_continuous_and_bends_over():
    """The flame's axis is straight at the AGA tilt up to the tip; above, Briggs' 2/3-law plume joins it with the
    same position and slope and bends further towards the wind (its tilt grows, staying below 90 deg)."""
    L, th = 2.0, np.deg2rad(30.0)
    ax = W.plume_axis(3.0, L, th, 2.0, W.briggs_buoyancy_flux(1e6))
    flame = ax.s <= L
    np.testing.assert_allclose(ax.rho[flame], ax.s[flame] * np.sin(th), atol=1e-12)
    np.testing.assert_allclose(ax.z[flame], ax.s[flame] * np.cos(th), atol=1e-12)
    ds = np.hypot(np.diff(ax.rho), np.diff(ax.z))
    np.testing.assert_allclose(ds, np.diff(ax.s), rtol=2e-3)           # s is the arc length
    plume = ~flame
    assert ax.tilt[plume][0] == pytest.approx(th, abs=2e-3)             # slope continuous at the tip
    assert np.all(np.diff(ax.tilt[plume]) >= -1e-9) and ax.tilt.max() < np.pi / 2
    still = W.plume_axis(3.0, L, 0.0, 0.0, 1.0)
    assert np.all(still.rho == 0) and np.array_equal(still.z, still.s)


def test_zero_wind_is_the_upright_pool_fire():
    """With no wind the mapping onto the axis is the identity: the upright pool fire's fields on its own grid."""
    a = W.crosswind_fire(RES, diameter=0.3, wind_speed=0.0)
    b = F.pool_fire(RES, diameter=0.3)
    assert a.shape == b.shape
    np.testing.assert_allclose(a.bounds_max, b.bounds_max, rtol=1e-12)
    np.testing.assert_allclose(a.temperature, b.temperature, rtol=1e-12)
    np.testing.assert_allclose(a.soot_volume_fraction, b.soot_volume_fraction, rtol=1e-9, atol=1e-20)
    np.testing.assert_allclose(a.number_density["CO2"], b.number_density["CO2"], rtol=1e-9)


def _soot_centroid_slope(v, z_max):
    """Tilt [deg] of the soot-weighted horizontal centroid against height in the layers below ``z_max``."""
    fv = v.soot_volume_fraction
    x, y, z = (v.axis_centres(k) for k in range(3))
    w = fv.sum(axis=(0, 1))
    xm = (fv * x[:, None, None]).sum(axis=(0, 1)) / np.maximum(w, 1e-300)
    ym = (fv * y[None, :, None]).sum(axis=(0, 1)) / np.maximum(w, 1e-300)
    k = (z < z_max) & (w > 0.05 * w.max())
    return np.rad2deg(np.arctan(np.polyfit(z[k], xm[k], 1)[0])), np.rad2deg(np.arctan(np.polyfit(z[k], ym[k], 1)[0]))


@pytest.mark.parametrize("U", [1.0, 2.0])
def test_flame_leans_by_the_correlation(U):
    """The soot's centroid moves downwind with height at the AGA angle (mean field, no turbulence)."""
    v = W.crosswind_fire(48, diameter=1.0, wind_speed=U, turbulence_intensity=0.0)
    theta = float(v.metadata["flame_tilt_deg"])
    L = float(v.metadata["flame_height_m"])
    sx, sy = _soot_centroid_slope(v, 0.8 * L * np.cos(np.deg2rad(theta)))
    assert sx == pytest.approx(theta, abs=3.0) and abs(sy) < 0.5
    assert theta > 10.0


@pytest.mark.parametrize("direction, sign", [(90.0, (0, 1)), (180.0, (-1, 0)), (270.0, (0, -1))])
def test_wind_direction_respected(direction, sign):
    v = W.crosswind_fire(RES, diameter=1.0, wind_speed=2.0, wind_direction_deg=direction, turbulence_intensity=0.0)
    fv = v.soot_volume_fraction
    x, y = v.axis_centres(0), v.axis_centres(1)
    xm = (fv * x[:, None, None]).sum() / fv.sum()
    ym = (fv * y[None, :, None]).sum() / fv.sum()
    for m, sg in zip((xm, ym), sign):
        assert (abs(m) < 0.03) if sg == 0 else (np.sign(m) == sg and abs(m) > 0.2)


@pytest.mark.parametrize("name", ["heptane-pool-fire", "bonfire-crosswind"])
def test_emission_stays_in_the_box(name):
    """Every face but the ground (where the pool is) carries under 1 % of the peak soot emission, whose power density
    scales as f_v T^5 (Planck-mean absorption of Rayleigh soot ~ f_v T, times sigma T^4); the visible part falls
    off faster still.  Temperatures stay between ambient and the upright fire's bound."""
    v = F.EXAMPLES[name](resolution=RES)
    T, fv = v.temperature, v.soot_volume_fraction
    e = fv * T**5
    faces = (e[0], e[-1], e[:, 0], e[:, -1], e[..., -1])
    assert max(float(f.max()) for f in faces) < 1e-2 * e.max()
    assert T.min() >= 293.15 - 1e-9 and T.max() <= 293.15 + 1.3 * 853.0 + 1.0
    assert float(v.metadata["flame_tilt_deg"]) > 20.0
    assert v.metadata["name"] == "crosswind_fire" and "AGA" in v.metadata["sources"]


def test_bonfire_and_heptane_defaults():
    """The examples' stated sizes: heptane D = 1 m -> Babrauskas Q = 2.36 MW (0.101 x 44.6e6 x pi/4 x (1 - e^-1.1));
    the bonfire 0.025 kg m^-2 s^-1 x 17.5 MJ/kg x pi/4 = 344 kW; tilt 25 and 64 deg."""
    h = W.heptane_pool_fire(16)
    b = W.bonfire_crosswind(16)
    assert float(h.metadata["heat_release_rate_W"]) == pytest.approx(0.101 * 44.6e6 * np.pi / 4 * -np.expm1(-1.1),
                                                                     rel=1e-9)
    assert float(b.metadata["heat_release_rate_W"]) == pytest.approx(0.025 * 17.5e6 * np.pi / 4, rel=1e-9)
    assert float(h.metadata["flame_tilt_deg"]) == pytest.approx(25.2, abs=0.5)
    assert float(b.metadata["flame_tilt_deg"]) == pytest.approx(63.7, abs=0.5)
    with pytest.raises(TypeError):
        W.crosswind_fire(16, height=2.0)


@pytest.mark.parametrize("name", ["heptane_pool_fire", "bonfire_crosswind"])
def test_fig4_scene_files_load(name):
    """The gallery's scene files load, name the crosswind examples and look at the flame (inside its box)."""
    scene = load_scene(Path(__file__).resolve().parents[2] / "examples" / f"{name}.toml")
    assert scene.volume.example == name.replace("_", "-") and scene.volume.example in F.EXAMPLES
    v = F.EXAMPLES[scene.volume.example](resolution=16)
    assert np.all(np.asarray(scene.camera.look_at) >= v.bounds_min) and np.all(np.asarray(scene.camera.look_at)
                                                                               <= v.bounds_max)
