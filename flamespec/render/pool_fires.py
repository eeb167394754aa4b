"""The turbulent built-in flame: a sooty n-heptane pool fire (:func:`pool_fire`) from the fire-plume
correlations of McCaffrey (centre-line temperature), Heskestad (flame height, plume width) and Babrauskas (heat
release rate), with seeded fractal turbulence (:func:`fractal_noise`).

Coordinates and ``resolution`` as in :mod:`flamespec.render.flames`; see ``docs/flames.md`` for the models and
their sources.
"""

from __future__ import annotations

import os

import numpy as np
import scipy.fft as sfft

from flamespec import constants as C
from flamespec.errors import OutOfRangeError, ValidationError
from flamespec.render.volume import Volume, near_cubic_grid

#: Threads of the noise FFTs (scipy.fft ``workers``).
_FFT_WORKERS = max(1, min(4, os.cpu_count() or 1))

__all__ = ["mccaffrey_centreline_temperature_rise", "heskestad_flame_height", "heskestad_plume_half_width",
           "babrauskas_pool_heat_release_rate", "fractal_noise", "pool_fire"]


def mccaffrey_centreline_temperature_rise(height, heat_release_rate, ambient_temperature: float = 293.15):
    """Mean centre-line excess temperature of a buoyant fire plume, McCaffrey (1979).

    dT_0 / T_inf = (kappa / (C sqrt(2 g)))^2 (z / Q^(2/5))^(2 eta - 1), C = 0.9, g = 9.81 m s^-2, with
    z / Q^(2/5) in m kW^-2/5 and the zones:
    continuous flame  z* < 0.08:        kappa = 6.8 m^1/2 s^-1,  eta = 1/2;
    intermittent      0.08 <= z* < 0.2: kappa = 1.9 m kW^-1/5 s^-1, eta = 0;
    plume             z* >= 0.2:        kappa = 1.1 m^4/3 kW^-1/3 s^-1, eta = -1/3.

    Parameters
    ----------
    height : array_like, height above the fire base z [m], >= 0
    heat_release_rate : float, total heat release rate Q [W] (converted to kW inside, as in the correlation)
    ambient_temperature : float, T_inf [K]

    Returns
    -------
    ndarray, dT_0 [K]

    References
    ----------
    McCaffrey, B. J. (1979). Purely buoyant diffusion flames: some experimental results. NBSIR 79-1910,
    National Bureau of Standards (Table 1 / eqs. for the three regions).
    """
    g = C.g_n
    z = np.asarray(height, dtype=np.float64)
    q_kw = float(heat_release_rate) / 1000.0
    if not q_kw > 0.0:
        raise ValidationError("heat_release_rate must be > 0 W")
    zs = np.maximum(z, 0.0) / q_kw**0.4
    kappa = np.where(zs < 0.08, 6.8, np.where(zs < 0.2, 1.9, 1.1))
    eta = np.where(zs < 0.08, 0.5, np.where(zs < 0.2, 0.0, -1.0 / 3.0))
    # z* = 0 only falls in the continuous zone, where the exponent 2 eta - 1 is 0 (0**0 = 1)
    return ambient_temperature * (kappa / (0.9 * np.sqrt(2.0 * g))) ** 2 * zs ** (2.0 * eta - 1.0)


def heskestad_flame_height(diameter, heat_release_rate):
    """Mean flame height of a pool fire, L = 0.235 Q^(2/5) - 1.02 D (Q in kW, L and D in m).

    References
    ----------
    Heskestad, G. (1983). Luminous heights of turbulent diffusion flames. Fire Safety J. 5, 103-108.
    """
    return 0.235 * (heat_release_rate / 1000.0) ** 0.4 - 1.02 * diameter


def heskestad_plume_half_width(height, diameter, heat_release_rate, centreline_rise, ambient_temperature=293.15):
    """Radius where the excess temperature is half its centre-line value, b = 0.12 sqrt(T_0/T_inf) (z - z_0).

    Virtual origin z_0 = 0.083 Q^(2/5) - 1.02 D (Q in kW).  Returns b [m] (0 below the virtual origin).

    References
    ----------
    Heskestad, G. (1984). Engineering relations for fire plumes. Fire Safety J. 7, 25-32.
    """
    z0 = 0.083 * (heat_release_rate / 1000.0) ** 0.4 - 1.02 * diameter
    T0 = ambient_temperature + np.asarray(centreline_rise)
    return 0.12 * np.sqrt(T0 / ambient_temperature) * np.maximum(np.asarray(height) - z0, 0.0)


def babrauskas_pool_heat_release_rate(diameter, mass_flux_inf=0.101, heat_of_combustion=44.6e6, k_beta=1.1):
    """Heat release rate of a pool fire, Q = m''_inf dH_c (pi D^2 / 4) (1 - exp(-k beta D)) [W].

    Defaults are Babrauskas' values for n-heptane: m''_inf = 0.101 kg m^-2 s^-1, dH_c = 44.6 MJ kg^-1,
    k beta = 1.1 m^-1.

    References
    ----------
    Babrauskas, V. (1983). Estimating large pool fire burning rates. Fire Technology 19, 251-261.
    """
    return mass_flux_inf * heat_of_combustion * 0.25 * np.pi * diameter**2 * -np.expm1(-k_beta * diameter)


def fractal_noise(shape, spacing, integral_scale, seed: int = 0, exponent: float = 11.0 / 6.0,
                  shift=None, synthesis_shape=None) -> np.ndarray:
    """Seeded Gaussian random field with a Kolmogorov-like spectrum, zero mean and unit variance.

    White Gaussian noise is filtered in Fourier space by the amplitude spectrum (k^2 + k0^2)^(-exponent/2),
    k0 = 2 pi / integral_scale, so that the 3-D energy spectrum E(k) ~ k^2 |A|^2 ~ k^(-5/3) above k0
    (exponent 11/6).  The field is periodic over the box (a property of the FFT synthesis).

    Parameters
    ----------
    shape : tuple of 3 int
    spacing : array_like (3,), voxel size [m]
    integral_scale : float, the largest eddy size [m]
    seed : int, numpy Generator seed (same seed -> same field)
    exponent : float, amplitude-spectrum exponent
    shift : None or array_like (3,), translate the (periodic) field by this distance [m]: a Fourier phase
        factor exp(-i k.s), exact for the band-limited field (used to advect turbulence in time)
    synthesis_shape : None or tuple of 3 int, synthesise the field on this grid over the same box (spacing
        ``spacing * shape / synthesis_shape``) and return its band-limited (trigonometric) interpolant at this
        grid's voxel centres: the same turbulence sampled at any resolution (None: synthesise on ``shape``)

    References
    ----------
    Kolmogorov, A. N. (1941); the Fourier synthesis of fractal fields e.g. Saupe, D. (1988), in
    The Science of Fractal Images, Springer, ch. 2 (spectral synthesis).
    """
    if synthesis_shape is not None and tuple(int(n) for n in synthesis_shape) != tuple(shape):
        fine = tuple(int(n) for n in synthesis_shape)
        h = np.asarray(spacing, dtype=np.float64) * np.asarray(shape) / np.asarray(fine)
        spec = _noise_spectrum(fine, h, integral_scale, seed, exponent, shift)
        sd = sfft.irfftn(spec, s=fine, axes=(0, 1, 2), workers=_FFT_WORKERS).std()
        return _evaluate_spectrum(spec, fine, shape, 1.0 / sd if sd > 0 else 1.0)
    spec = _noise_spectrum(shape, spacing, integral_scale, seed, exponent, shift)
    # irfftn(spec, s=shape) step by step, as pocketfft runs it (complex inverse transforms along x, then y, then the
    # real one along z, then the 1/N factor), bit for bit, but the x and y transforms in place in spec (ours alone):
    # irfftn itself would copy it into a second complex full-size array first
    for axis in (0, 1):
        spec = sfft.ifft(spec, axis=axis, norm="forward", overwrite_x=True, workers=_FFT_WORKERS)
    f = sfft.irfft(spec, n=shape[2], axis=2, norm="forward", workers=_FFT_WORKERS)
    del spec                # its memory takes std's temporary
    f *= float(1 / np.longdouble(np.prod(shape)))     # pocketfft's factor, 1/N in long double rounded to double
    sd = f.std()
    if sd > 0:
        f /= sd
    return f


def _evaluate_spectrum(spec, fine, shape, scale: float = 1.0) -> np.ndarray:
    """``scale`` times the real field of the half spectrum ``spec`` (``rfftn`` on the grid ``fine``) at the voxel
    centres of a grid ``shape`` over the same (periodic) box: ``(1/N) Re sum_k c_k F_k exp(2 pi i k.xi / n)`` with
    ``xi`` the centres in fine-index units, ``k`` the ``rfftn`` frequencies (``fftfreq`` on x and y, 0..n_z/2 on z)
    and ``c_k`` = 2 for the half spectrum's doubled z modes (trigonometric interpolation).

    Evaluated axis by axis as three matrix products, y, then x on the small fine-grid spectrum, then z, where
    ``Re(G E) = Re G Re E - Im G Im E`` gives the real result directly (one real product into the returned array,
    no complex full-size array); the same sum as in any other axis order up to rounding (tested against the
    direct triple sum to 1e-12)."""
    n = [int(v) for v in fine]
    xi = [(np.arange(m) + 0.5) * nf / m - 0.5 for m, nf in zip(shape, n)]
    nkz = spec.shape[2]
    ky = np.fft.fftfreq(n[1], 1.0 / n[1])
    Ey = np.exp(2j * np.pi * np.outer(xi[1], ky) / n[1])                                   # (my, ny)
    g = np.einsum("yk,xkz->xyz", Ey, spec, optimize=True)                                  # (nx, my, nkz)
    kx = np.fft.fftfreq(n[0], 1.0 / n[0])
    Ex = np.exp(2j * np.pi * np.outer(xi[0], kx) / n[0])                                   # (mx, nx)
    g = Ex @ g.reshape(n[0], -1)                                                           # (mx, my * nkz)
    kz = np.arange(nkz)
    cz = np.where((kz == 0) | ((n[2] % 2 == 0) & (kz == n[2] // 2)), 1.0, 2.0)
    Ez = (cz * (scale / float(np.prod(n))))[:, None] * np.exp(2j * np.pi * np.outer(kz, xi[2]) / n[2])  # (nkz, mz)
    # g viewed as reals interleaves (Re, Im) per mode: the matching rows of the real matrix are (Re Ez, -Im Ez)
    w = np.empty((2 * nkz, shape[2]))
    w[0::2], w[1::2] = Ez.real, -Ez.imag
    out = np.empty(tuple(int(m) for m in shape))
    np.matmul(g.view(np.float64).reshape(-1, 2 * nkz), w, out=out.reshape(-1, shape[2]))
    return out


def _noise_spectrum(shape, spacing, integral_scale, seed, exponent, shift) -> np.ndarray:
    """Half spectrum (``rfftn`` layout) of the filtered white noise of :func:`fractal_noise`."""
    rng = np.random.default_rng(seed)
    w = rng.standard_normal(shape)
    spec = sfft.rfftn(w, workers=_FFT_WORKERS)
    del w
    ks = [2.0 * np.pi * np.fft.fftfreq(n, d) for n, d in zip(shape[:2], spacing[:2])]
    kz = 2.0 * np.pi * np.fft.rfftfreq(shape[2], spacing[2])
    k0 = 2.0 * np.pi / integral_scale
    # amplitude (k^2 + k0^2)^(-exponent/2) on the half spectrum (scipy.fft: pocketfft; same field as numpy.fft to
    # ~1e-15), built and applied one kx plane at a time: the same operations in the same order as on the whole
    # array, so the same numbers, without a full-size amplitude (and phase) array
    kx2 = ks[0] ** 2
    ky2 = ks[1][:, None] ** 2
    kz2 = kz[None, :] ** 2
    s = None if shift is None else np.asarray(shift, dtype=float)
    for i in range(shape[0]):
        amp = (kx2[i] + ky2) + kz2
        amp += k0 * k0
        np.power(amp, -0.5 * exponent, out=amp)
        if i == 0:
            amp.flat[0] = 0.0  # zero mean
        spec[i] *= amp
        if s is not None:
            spec[i] *= np.exp(-1j * (ks[0][i] * s[0] + ks[1][:, None] * s[1] + kz[None, :] * s[2]))
    return spec


def _fuel_stoichiometric_products(n_c: int, n_h: int, o2_in_air: float = 0.21):
    """Mole fractions of CO2 and H2O in the stoichiometric complete-combustion products of C_nH_m in air."""
    a = n_c + n_h / 4.0
    n2 = a * (1.0 - o2_in_air) / o2_in_air
    tot = n_c + n_h / 2.0 + n2
    return n_c / tot, (n_h / 2.0) / tot


def pool_fire(resolution: int = 64, *, diameter: float = 0.3, heat_release_rate: float | None = None,
              ambient_temperature: float = 293.15, turbulence_intensity: float = 0.3, seed: int = 0,
              soot_peak: float = 3e-6, radiative_fraction: float = 0.3, adiabatic_temperature: float = 2274.0,
              fuel_formula: tuple[int, int] = (7, 16), height: float | None = None,
              half_width: float | None = None, noise_shift_m=None, noise_resolution: int | None = None) -> Volume:
    """A soot-dominated turbulent n-heptane pool fire at 1 atm (time-frozen instance of the mean fields).

    Mean centre-line excess temperature from McCaffrey (1979); radial Gaussian profile
    dT = dT_0(z) exp(-ln 2 (r / b)^2) with b = sqrt(b_H^2 + (D/2 max(0, 1 - z/L))^2) (Heskestad plume
    half-width b_H blended with the pool radius over the flame height L - a prescribed blend);
    turbulence: dT -> dT (1 + a tanh N) with N the seeded unit-variance field of :func:`fractal_noise`
    (integral scale D).  Products: complete combustion of C_nH_m diluted with air, X_k = X_k,st f,
    f = clip(dT / ((1 - chi_r)(T_ad - T_inf)), 0, 1).  Soot: f_v = soot_peak clip(dT / dT_c, 0, 1)^2 with
    dT_c = McCaffrey's continuous-zone excess (prescribed).

    Parameters
    ----------
    resolution : int, cells along the longest (vertical) axis
    diameter : float, pool diameter D [m]
    heat_release_rate : float or None, Q [W]; None -> :func:`babrauskas_pool_heat_release_rate` (heptane)
    ambient_temperature : float [K]
    turbulence_intensity : float, a in [0, 1): bounded relative temperature fluctuation
    seed : int, noise seed
    soot_peak : float, peak f_v [-] (heavily sooting pool fires: 1e-6 .. 1e-5)
    radiative_fraction : float, chi_r, fraction of Q radiated away (dilutes the product-to-dT relation)
    adiabatic_temperature : float, stoichiometric adiabatic flame temperature of the fuel in air [K]
        (n-heptane ~ 2274 K)
    fuel_formula : (n_C, n_H)
    height, half_width : box size [m]; defaults 1.5 L and max(D, 2.5 b_H(top))
    noise_resolution : None or int, synthesise the turbulence on the grid of this resolution (same box) and sample
        its band-limited interpolant at this grid's centres (:func:`fractal_noise` ``synthesis_shape``): the same
        flame at any resolution, for convergence studies (None: the noise of this grid itself, the default)
    noise_shift_m : None or (3,) [m], the turbulence translated by this distance (periodic in the box): frozen
        turbulence advected with the flow (:mod:`flamespec.render.animated`)

    References
    ----------
    McCaffrey, B. J. (1979) NBSIR 79-1910; Heskestad, G. (1983) Fire Safety J. 5, 103;
    Heskestad, G. (1984) Fire Safety J. 7, 25; Babrauskas, V. (1983) Fire Technology 19, 251.
    """
    if not (0.0 <= turbulence_intensity < 1.0):
        raise ValidationError("pool_fire: turbulence_intensity must be in [0, 1)")
    if not diameter > 0:
        raise ValidationError("pool_fire: diameter must be > 0 m")
    Q = babrauskas_pool_heat_release_rate(diameter) if heat_release_rate is None else float(heat_release_rate)
    L = heskestad_flame_height(diameter, Q)
    if not L > 0:
        raise OutOfRangeError(f"pool_fire: Heskestad flame height {L:.3g} m <= 0 for D={diameter} m, Q={Q:.3g} W")
    H = 1.5 * L if height is None else float(height)
    dT_top = mccaffrey_centreline_temperature_rise(H, Q, ambient_temperature)
    b_top = heskestad_plume_half_width(H, diameter, Q, dT_top, ambient_temperature)
    hw = max(diameter, 2.5 * float(b_top)) if half_width is None else float(half_width)
    lo, hi = np.array([-hw, -hw, 0.0]), np.array([hw, hw, H])
    shape, (xc, yc, zc) = near_cubic_grid(resolution, lo, hi)

    dT0 = mccaffrey_centreline_temperature_rise(zc, Q, ambient_temperature)                 # (nz,)
    bH = heskestad_plume_half_width(zc, diameter, Q, dT0, ambient_temperature)
    b = np.hypot(bH, 0.5 * diameter * np.maximum(0.0, 1.0 - zc / L))                        # (nz,)
    r2 = xc[:, None, None] ** 2 + yc[None, :, None] ** 2
    N = None
    if turbulence_intensity > 0:
        spacing = (hi - lo) / np.asarray(shape)
        fine = None if noise_resolution is None else near_cubic_grid(noise_resolution, lo, hi)[0]
        N = fractal_noise(shape, spacing, integral_scale=diameter, seed=seed, shift=noise_shift_m,
                          synthesis_shape=fine)
    # The fields are built one x-plane at a time into the Volume's own arrays (the noise's array becomes T): the
    # same operations in the same order as on whole arrays, so the same numbers, without whole-array temporaries
    # (at 256^3 each is 62 MB, and fresh memory costs more than the arithmetic on it).
    p = C.atm
    x_co2, x_h2o = _fuel_stoichiometric_products(*fuel_formula)
    dilution = (1.0 - radiative_fraction) * (adiabatic_temperature - ambient_temperature)
    dTc = mccaffrey_centreline_temperature_rise(0.0, Q, ambient_temperature)
    g = -np.log(2.0) * r2                                                                   # (nx, ny, 1)
    b2 = b ** 2
    T = np.empty(shape) if N is None else N
    h2o, co2, fv = np.empty(shape), np.empty(shape), np.empty(shape)
    for i in range(shape[0]):
        dT = g[i] / b2                              # dT = dT_0 exp(-ln 2 r^2 / b^2) (1 + a tanh N)
        np.exp(dT, out=dT)
        dT *= dT0
        if N is not None:
            n = N[i]
            np.tanh(n, out=n)
            n *= turbulence_intensity
            n += 1.0
            dT *= n
        np.add(ambient_temperature, dT, out=T[i])
        f = dT / dilution                           # products: X_k = X_k,st clip(dT / dilution, 0, 1)
        np.clip(f, 0.0, 1.0, out=f)
        n_tot = C.k * T[i]
        np.divide(p, n_tot, out=n_tot)
        np.multiply(x_h2o, f, out=h2o[i])
        h2o[i] *= n_tot
        np.multiply(f, x_co2, out=co2[i])
        co2[i] *= n_tot
        s = fv[i]                                   # soot: f_v = soot_peak clip(dT / dT_c, 0, 1)^2
        np.divide(dT, dTc, out=s)
        np.clip(s, 0.0, 1.0, out=s)
        np.square(s, out=s)
        s *= soot_peak
    nd = {"H2O": h2o, "CO2": co2}
    meta = {
        "name": "pool_fire",
        "model": (f"n-heptane-like pool fire D={diameter} m, Q={Q / 1e3:.4g} kW, L={L:.3g} m; McCaffrey mean "
                  f"centre-line T, Gaussian radial profile (Heskestad width), multiplicative fractal noise "
                  f"a={turbulence_intensity}, seed={seed}; products by dilution; soot prescribed peak {soot_peak:.3g}"),
        "sources": "McCaffrey 1979 NBSIR 79-1910; Heskestad 1983, 1984 Fire Safety J.; Babrauskas 1983 Fire Technol.",
        "heat_release_rate_W": repr(float(Q)), "flame_height_m": repr(float(L)),
    }
    for a in (T, h2o, co2, fv):
        a.flags.writeable = False       # ours alone: the Volume shares them instead of copying 4 x 62 MB at 256^3
    return Volume(lo, hi, T, p, nd, fv, meta)
