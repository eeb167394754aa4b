"""Volume -> Medium: the scene's absorbers as the marcher sees them (the one place render joins optics and transport).

volume --(:func:`flamespec.optics.tables.absorber_fields`, Saha split)--> absorber weight fields
--(:func:`flamespec.optics.tables.scene_spectra`)--> per-absorber tables in T --(channel projection)-->
:class:`~flamespec.transport.medium.MediumTables` + fields on a :class:`~flamespec.transport.grid.GridSpec`
--> :class:`~flamespec.transport.medium.Medium`.
"""

from __future__ import annotations

import numpy as np

from flamespec.errors import ValidationError
from flamespec.optics.tables import (
    SceneSpectra,
    SpectralOptions,
    absorber_fields,
    scene_spectra,
)
from flamespec.transport.grid import GridSpec
from flamespec.transport.medium import Medium, MediumTables

__all__ = ["build_medium", "medium_tables"]


def medium_tables(spectra: SceneSpectra, mode: str = "spectral") -> MediumTables:
    """The marcher's :class:`MediumTables` of a scene's spectra, in ``mode`` ("spectral" or "xyz")."""
    kappa, emission, axis = spectra.channel_tables(mode)
    return MediumTables(spectra.temperature, kappa, emission, spectra.names, mode, axis)


def build_medium(volume, mode: str = "spectral", options: SpectralOptions = SpectralOptions()):
    """A :class:`~flamespec.transport.medium.Medium` for a volume: the scene's absorbers only.

    Returns
    -------
    medium : Medium
    spectra : SceneSpectra (with ``skipped`` listing what was left out and why)
    """

    volume = volume.drop_empty()
    fields, skipped = absorber_fields(volume.temperature, volume.number_density, volume.soot_volume_fraction,
                                      electron_density_background=options.electron_density_background)
    T = volume.temperature
    T_lo = float(T.min())
    if T_lo <= 0:
        raise ValidationError("the volume has cells at T <= 0 K; the renderer's tables need T > 0 K everywhere "
                              "(set empty cold cells to ambient temperature)")
    extent = np.asarray(volume.bounds_max) - np.asarray(volume.bounds_min)
    pressure = volume.uniform_pressure
    pressure = float(np.mean(volume.pressure)) if pressure is None else pressure
    spectra = scene_spectra(fields, T_lo, float(T.max()), pressure, float(np.linalg.norm(extent)), options)
    skipped = {**skipped, **spectra.skipped}
    spectra = SceneSpectra(spectra.grid, spectra.temperature, spectra.names, spectra.kappa, spectra.emission,
                           spectra.cmf, skipped, spectra.report, spectra.seconds)
    shape = tuple(T.shape)
    if len(spectra.names) == 1 and not fields[spectra.names[0]].flags.writeable:
        weights = fields[spectra.names[0]][None]      # the volume's own read-only field (e.g. soot): no copy
    else:
        weights = np.stack([fields[n] for n in spectra.names]) if spectra.names else np.zeros((0,) + shape)
        weights.flags.writeable = False  # ours alone: Medium shares it instead of copying
    grid = GridSpec(volume.bounds_min, volume.bounds_max, shape)
    tables = medium_tables(spectra, mode)
    if tables.n_absorbers == 0:
        # an empty scene: one absorber of zero weight keeps the marcher's shapes valid (it returns the background)
        nC = tables.n_channels
        tables = MediumTables(spectra.temperature, np.zeros((1, spectra.temperature.size, nC)),
                              np.zeros((1, spectra.temperature.size, nC)), ("empty",), tables.channel_kind)
        weights = np.zeros((1,) + shape)
    return Medium(grid, T, weights, tables), spectra
