"""Bin-averaged absorption cross-sections per species, and their tables in temperature.

Emission is the renderer's job (Kirchhoff, j = kappa B, P&P eq. 4).

References
----------
Pegoraro, V., Parker, S. G. (2006). Physically-Based Realistic Fire Rendering. Eurographics Workshop on
Natural Phenomena, eqs. 3 (transfer along a ray), 4 (Kirchhoff) and 7-8 (line absorption with a profile).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from flamespec.arrays import readonly
from flamespec.backend import DEFAULT_BACKEND
from flamespec.errors import ValidationError
from flamespec.spectra.culling import cull_lines
from flamespec.spectra.deposit import DEFAULT_WING_CUTOFF, deposit_per_line
from flamespec.spectra.deposit_wavenumber import deposit_line_data
from flamespec.spectra.grid import SpectralGrid
from flamespec.spectra.linedata import LineData

__all__ = ["absorption_cross_section", "species_table", "SpeciesTable"]


def absorption_cross_section(grid: SpectralGrid, line_data: LineData, profile: str = "voigt", *,
                             wing_cutoff: float = DEFAULT_WING_CUTOFF, backend: str = DEFAULT_BACKEND) -> np.ndarray:
    """Bin-averaged absorption cross-section per particle of the species [m^2], shape (..., n_bins).

    sigma_k = sum_i S_i integral_{bin k} phi_i(lambda) d lambda / (bin width), the binned form of
    Pegoraro & Parker (2006) eq. 8 (kappa = n sigma); see :func:`flamespec.spectra.deposit.deposit`.

    Parameters
    ----------
    grid : SpectralGrid
    line_data : LineData
        Line strengths S_lambda [m^3] and widths [m] at the temperatures on its leading axes.
    profile : {"box", "gaussian", "lorentz", "voigt"}
    wing_cutoff : float
        Deposition window half width in Voigt HWHMs.
    backend : {"auto", "numba", "numpy"}
        Deposition back end (:mod:`flamespec.backend`); the results agree to ~1e-13.

    Returns
    -------
    ndarray
        (..., n_bins) [m^2].

    References
    ----------
    Pegoraro & Parker (2006), eqs. 7-8.
    """
    if len(line_data) == 0:
        return np.zeros(line_data.strength.shape[:-1] + (grid.n_bins,))
    # the profile symmetric in line_data.profile_axis, bins averaged over grid.axis
    return deposit_line_data(grid, line_data, profile, wing_cutoff=wing_cutoff, backend=backend)


def _select(ld: LineData, mask) -> LineData:
    return LineData(ld.wavelength[..., mask], ld.strength[..., mask],
                    np.broadcast_to(ld.doppler_hwhm, ld.strength.shape)[..., mask],
                    np.broadcast_to(ld.lorentz_hwhm, ld.strength.shape)[..., mask], ld.profile_axis)


@dataclass(frozen=True)
class SpeciesTable:
    """Bin-averaged absorption cross-section of one species on a grid, tabulated in temperature.

    Attributes
    ----------
    species : name of the species
    temperatures : (nT,) [K]
    cross_section : (nT, n_bins) [m^2] per particle of the species
    grid : SpectralGrid
    pressure : [Pa]
    profile : line shape used
    wing_cutoff : deposition window half width [Voigt HWHMs]
    n_lines_total, n_lines_kept : lines given by the species / deposited
    cull_epsilon : the requested relative error of culling (None: no culling)
    cull_bound : the achieved error (see :func:`cull_lines`); 0 without culling
    """

    species: str
    temperatures: np.ndarray
    cross_section: np.ndarray
    grid: SpectralGrid
    pressure: float
    profile: str
    wing_cutoff: float
    n_lines_total: int
    n_lines_kept: int
    cull_epsilon: float | None
    cull_bound: float

    def __post_init__(self):
        object.__setattr__(self, "temperatures", readonly(self.temperatures, dtype=float))
        object.__setattr__(self, "cross_section", readonly(self.cross_section, dtype=float))
        if self.cross_section.shape != (self.temperatures.size, self.grid.n_bins):
            raise ValidationError(f"SpeciesTable: cross_section shape {self.cross_section.shape} != "
                                  f"({self.temperatures.size}, {self.grid.n_bins})")


def species_table(grid: SpectralGrid, species: Any, temperatures, pressure: float, *, profile: str = "voigt",
                  cull_epsilon: float | None = None, wing_cutoff: float = DEFAULT_WING_CUTOFF,
                  margin: float = 0.05, backend: str = DEFAULT_BACKEND) -> SpeciesTable:
    """Tabulate a species' bin-averaged absorption cross-section over temperature.

    Parameters
    ----------
    grid : SpectralGrid
    species : object with ``line_data(T, p, *, wavelength_range=None) -> LineData`` (and ``name``)
        e.g. :class:`flamespec.spectra.species.AtomicSpecies` or the molecular species.
    temperatures : (nT,) array_like [K]
    pressure : float [Pa]
    profile : {"box", "gaussian", "lorentz", "voigt"}
    cull_epsilon : float or None
        If given, lines are culled with :func:`cull_lines` at this relative error.
    wing_cutoff : float
        Deposition window half width [Voigt HWHMs].
    margin : float
        With a finite ``wing_cutoff``, lines are requested over the grid's range widened by this fraction of its
        span on either side; with ``wing_cutoff = inf`` every line of the species is deposited (its whole
        profile), so a bin does not depend on the window it was asked in.
    backend : {"auto", "numba", "numpy"}
        Deposition back end (:mod:`flamespec.backend`); the results agree to ~1e-13.

    Returns
    -------
    SpeciesTable

    References
    ----------
    Pegoraro & Parker (2006), eqs. 7-8, tabulated as the renderer's kappa(T, lambda) / n.
    """
    T = np.atleast_1d(np.asarray(temperatures, dtype=float))
    if T.ndim != 1 or T.size == 0 or np.any(~np.isfinite(T)) or np.any(T <= 0):
        raise ValidationError("species_table: temperatures must be a non-empty 1-D array of finite T > 0 K")
    e = grid.edges
    span = e[-1] - e[0]
    # whole profiles (no wing cutoff): every line reaches the grid, so every line is asked for, and a bin's value
    # does not depend on the window around it; with a cutoff, lines beyond the widened range cannot reach it
    wr = None if not np.isfinite(wing_cutoff) else (max(e[0] - margin * span, e[0] * 1e-3), e[-1] + margin * span)
    ld = species.line_data(T, float(pressure), wavelength_range=wr)
    name = str(getattr(species, "name", species))
    L = len(ld)
    if L == 0:
        return SpeciesTable(name, T, np.zeros((T.size, grid.n_bins)), grid, float(pressure), profile,
                            float(wing_cutoff), 0, 0, cull_epsilon, 0.0)
    S = np.broadcast_to(ld.strength, (T.size, L))
    ld = LineData(ld.wavelength, S, np.broadcast_to(ld.doppler_hwhm, S.shape),
                  np.broadcast_to(ld.lorentz_hwhm, S.shape), ld.profile_axis)
    # culled: every line deposited once into its own row, so the full spectrum, the culling's trials and the kept
    # lines' spectrum are sums of rows, bit for bit the depositions they replace (deposit_per_line; None: deposit)
    direct = ld.profile_axis == "wavelength" and getattr(grid, "axis", "wavelength") == "wavelength"
    per = deposit_per_line(grid.edges, ld.wavelength, ld.strength, ld.doppler_hwhm, ld.lorentz_hwhm, profile,
                           wing_cutoff, backend=backend) if cull_epsilon is not None and direct else None
    full = per.sigma() if per is not None else \
        absorption_cross_section(grid, ld, profile, wing_cutoff=wing_cutoff, backend=backend)
    if cull_epsilon is None:
        return SpeciesTable(name, T, full, grid, float(pressure), profile, float(wing_cutoff), L, L, None, 0.0)
    positive = bool(np.all(ld.strength >= 0))            # the culling deposits |S|: the rows are S
    res = cull_lines(ld, grid, cull_epsilon, profile=profile, wing_cutoff=wing_cutoff, backend=backend,
                     full=full if positive else None, partial=per.sigma if per is not None and positive else None)
    if per is not None:
        xs = per.sigma(np.flatnonzero(res.keep))
    else:
        xs = absorption_cross_section(grid, _select(ld, res.keep), profile, wing_cutoff=wing_cutoff,
                                      backend=backend) if res.n_kept else np.zeros_like(full)
    return SpeciesTable(name, T, xs, grid, float(pressure), profile, float(wing_cutoff), L, res.n_kept,
                        float(cull_epsilon), res.bound)
