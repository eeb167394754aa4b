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
                                      electron_density_background=options.electron_density_background,
                                      stack_rows=1)
    T = volume.temperature
    T_lo, T_hi = volume.temperature_range
    if T_lo <= 0:
        raise ValidationError("the volume has cells at T <= 0 K; the renderer's tables need T > 0 K everywhere "
                              "(set empty cold cells to ambient temperature)")
    extent = np.asarray(volume.bounds_max) - np.asarray(volume.bounds_min)
    pressure = volume.uniform_pressure
    pressure = float(np.mean(volume.pressure)) if pressure is None else pressure
    spectra = scene_spectra(fields, T_lo, T_hi, pressure, float(np.linalg.norm(extent)), options)
    skipped = {**skipped, **spectra.skipped}
    spectra = SceneSpectra(spectra.grid, spectra.temperature, spectra.names, spectra.kappa, spectra.emission,
                           spectra.cmf, skipped, spectra.report, spectra.seconds)
    shape = tuple(T.shape)
    weights = _row_stack([fields[n] for n in spectra.names])
    if len(spectra.names) == 1 and not fields[spectra.names[0]].flags.writeable:
        weights = fields[spectra.names[0]][None]      # the volume's own read-only field (e.g. soot): no copy
    elif weights is None:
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


def _row_stack(arrays):
    """The weight stack of ``arrays`` without copying the ion stages: when all but possibly the last are rows
    0, 1, ... of the array that :func:`absorber_fields` (``stack_rows=1``) wrote them into, the last (soot) is
    copied into the row after them and that array is the stack (read-only from then on); else None."""
    buf = arrays[0].base if arrays and isinstance(arrays[0], np.ndarray) else None
    if not isinstance(buf, np.ndarray) or buf.ndim != 4 or not buf.flags.writeable or len(arrays) > buf.shape[0]:
        return None
    k = 0                                       # the leading arrays that are rows 0, 1, ... of buf
    while k < len(arrays) and arrays[k].base is buf and arrays[k].ctypes.data == buf[k].ctypes.data:
        k += 1
    if k < len(arrays) - 1:
        return None
    if k < len(arrays):
        buf[k] = arrays[k]
    buf.flags.writeable = False
    return buf[:len(arrays)]
