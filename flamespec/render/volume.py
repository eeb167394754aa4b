"""The :class:`Volume`: a voxel grid of temperature, pressure, species number densities and soot.

Conventions
-----------
* Arrays are indexed ``[ix, iy, iz]``; the grid spans the axis-aligned box ``[bounds_min, bounds_max]`` [m]
  and voxel ``(i, j, k)`` has its centre at ``bounds_min + (index + 0.5) * spacing`` with
  ``spacing = (bounds_max - bounds_min) / shape``.  Fields are constant over a voxel.
* ``temperature`` [K], ``pressure`` [Pa] (always stored with the grid's shape; a scalar given to the
  constructor is broadcast as a read-only zero-stride view, and a uniform pressure is written to files as
  one number), ``number_density[name]`` [m^-3], ``soot_volume_fraction`` [-] (or ``None``).
* ``number_density`` holds the TOTAL gas-phase amount of an element (``"Na"``) or molecule (``"H2O"``);
  ionisation, dissociation equilibria etc. are applied later by the renderer's tables, not stored here.
* All arrays are float64 and read-only; the dataclass is frozen.

Files: ``.npz`` (numpy, exact), netCDF-4 (``.nc``, via xarray + h5netcdf) and zarr stores (``.zarr``), the last
two CF datasets (:mod:`flamespec.render.fields`: variables found by standard_name or name, units converted, a time
dimension a sequence).  Writes are atomic (temporary file in the same directory, then ``os.replace``).
"""

from __future__ import annotations

import json
import zipfile
import zlib
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType
from typing import Mapping

import numpy as np

from flamespec import constants as C
from flamespec.arrays import readonly
from flamespec.errors import ParseError, UnknownSpeciesError, ValidationError
from flamespec.render.fields import (
    FORMAT_TAG,
    NETCDF_EXTS,
    ZARR_EXTS,
    dataset_fields,
    dataset_times,
    open_dataset,
    volume_dataset,
    write_dataset,
)
from flamespec.render.options import RESOLUTION_RANGE
from flamespec.render.output import atomic_path
from flamespec.species_names import ELEMENT_SYMBOLS, is_species_key
from flamespec.validate import require_int

__all__ = ["Volume", "ELEMENT_SYMBOLS", "is_valid_species_name", "load_volume", "iter_volumes", "near_cubic_grid",
           "FORMAT_TAG"]




#: A valid ``number_density`` key: an element symbol or a formula of element symbols with counts (``"Na"``,
#: ``"H2O"``; not ``"h2o"``, ``"Na+"``: charge states are not stored in a :class:`Volume`), or such a formula with a
#: trailing ``*`` for an electronically excited state (``"CH*"``, the chemiluminescent emitters).  The grammar is
#: :func:`flamespec.species_names.is_species_key`; the element table :data:`flamespec.species_names.ELEMENT_SYMBOLS`.
is_valid_species_name = is_species_key


def _is_frozen(a) -> bool:
    """True for an ndarray that nothing can write through: read-only, and so is every array it views (a read-only
    view of a writeable array is not: its owner could still change it)."""
    while isinstance(a, np.ndarray):
        if a.flags.writeable:
            return False
        a = a.base
    return a is None


def _as_field(name: str, value, shape: tuple[int, ...] | None) -> np.ndarray:
    """``value`` as a read-only C-contiguous float64 array: shared when it already is one that nothing can write
    through (a built-in flame hands its fields over frozen: a 256^3 copy costs ~30 ms and 62 MB), else a copy."""
    if (isinstance(value, np.ndarray) and value.dtype == np.float64 and value.flags.c_contiguous
            and _is_frozen(value)):
        a = value
    else:
        try:
            a = readonly(value, np.float64)
        except (TypeError, ValueError) as exc:
            raise ValidationError(f"Volume field {name!r}: not a numeric array ({exc})") from None
    if shape is not None and a.shape != shape:
        raise ValidationError(f"Volume field {name!r}: shape {a.shape} does not match the grid {shape}")
    return a


def _broadcast_number(value, shape):
    """The one number of ``value`` as a 0-d float64 array when ``value`` is a grid-shaped array that is a single
    number broadcast (every stride 0: another volume's uniform pressure or density), else None.  Such a field is
    kept as a zero-stride view of it again instead of being copied out to the whole grid (62 MB at 256^3)."""
    if (isinstance(value, np.ndarray) and value.shape == shape and value.size and value.dtype.kind in "fiu"
            and not any(value.strides)):
        return np.asarray(value.flat[0], dtype=np.float64)
    return None


def _check_finite(name: str, a: np.ndarray) -> None:
    bad = ~np.isfinite(a)
    if bad.any():
        idx = tuple(int(i) for i in np.argwhere(bad)[0])
        raise ValidationError(f"Volume field {name!r}: non-finite value {a[idx].item()!r} at index {idx}")


def _check_bound(name: str, a: np.ndarray, bad: np.ndarray, what: str) -> None:
    if bad.any():
        idx = tuple(int(i) for i in np.argwhere(bad)[0])
        raise ValidationError(f"Volume field {name!r}: value {a[idx].item()!r} at index {idx}; expected {what}")


def _check_range(name: str, a: np.ndarray, lo: float, hi: float | None, lo_open: bool, what: str) -> tuple:
    """Finite and within ``[lo, hi]`` (``(lo, hi]`` when ``lo_open``; no upper bound when ``hi`` is None).

    One pass for the common case: the field's min and max (NaN propagates through both) decide; only a field
    that fails is searched again for its first bad index, with :func:`_check_finite` then :func:`_check_bound`
    (the same messages as checking each voxel).  A zero-stride broadcast of a scalar is checked on that scalar.
    Returns ``(min, max)`` of the (valid) field.
    """
    v = a
    if a.ndim and all(st == 0 for st in a.strides):
        v = a.reshape(-1)[:1]
    amin, amax = float(v.min()), float(v.max())
    ok = np.isfinite(amin) and np.isfinite(amax) and (amin > lo if lo_open else amin >= lo) and \
        (hi is None or amax <= hi)
    if ok:
        return amin, amax
    _check_finite(name, a)
    low = ~(a > lo) if lo_open else a < lo
    _check_bound(name, a, low if hi is None else low | (a > hi), what)


@dataclass(frozen=True, eq=False)
class Volume:
    """A rectilinear voxel volume of a flame.

    Parameters
    ----------
    bounds_min, bounds_max : array_like, shape (3,)
        Corners of the axis-aligned box [m]; ``bounds_max > bounds_min`` component-wise.
    temperature : array_like, shape (nx, ny, nz)
        Gas temperature [K], >= 0.
    pressure : float or array_like, shape (nx, ny, nz)
        Gas pressure [Pa], > 0.  A scalar is broadcast to the grid (read-only view, no copy).
    number_density : Mapping[str, array_like]
        Total gas-phase number density [m^-3] of each element or molecule, keyed by symbol/formula
        (``"Na"``, ``"H2O"``, ``"CO2"``...), each (nx, ny, nz) or a scalar, >= 0.
    soot_volume_fraction : array_like, shape (nx, ny, nz), or None
        Soot volume fraction f_v [-], 0 <= f_v <= 1.
    metadata : Mapping[str, str]
        Free text: ``name``, ``model``, ``sources``...

    Raises
    ------
    ValidationError
        Naming the field (and the first bad index) when shapes disagree, values are non-finite or out of
        their physical range, or a species name is not an element symbol / formula.
    """

    bounds_min: np.ndarray
    bounds_max: np.ndarray
    temperature: np.ndarray
    pressure: np.ndarray
    number_density: Mapping[str, np.ndarray] = field(default_factory=dict)
    soot_volume_fraction: np.ndarray | None = None
    metadata: Mapping[str, str] = field(default_factory=dict)

    def __post_init__(self):
        set_ = object.__setattr__
        bmin = _as_field("bounds_min", self.bounds_min, (3,))
        bmax = _as_field("bounds_max", self.bounds_max, (3,))
        _check_finite("bounds_min", bmin)
        _check_finite("bounds_max", bmax)
        _check_bound("bounds_max", bmax, bmax <= bmin, f"> bounds_min = {bmin.tolist()}")
        T = _as_field("temperature", self.temperature, None)
        if T.ndim != 3 or min(T.shape) < 1:
            raise ValidationError(f"Volume field 'temperature': expected a non-empty 3-D array, got shape {T.shape}")
        shape = T.shape
        ranges = {"temperature": _check_range("temperature", T, 0.0, None, False, ">= 0 K")}

        p = np.asarray(self.pressure, dtype=np.float64) if np.ndim(self.pressure) == 0 else \
            _broadcast_number(self.pressure, shape)
        if p is not None:
            p = np.broadcast_to(p, shape)          # a read-only zero-stride view
        else:
            p = _as_field("pressure", self.pressure, shape)
        _check_range("pressure", p, 0.0, None, True, "> 0 Pa")

        if not isinstance(self.number_density, Mapping):
            raise ValidationError("Volume field 'number_density': expected a mapping of species name -> array")
        nd = {}
        for key, val in self.number_density.items():
            if not is_valid_species_name(key):
                raise ValidationError(
                    f"Volume field 'number_density': key {key!r} is not an element symbol or a formula of "
                    f"element symbols (e.g. 'Na', 'H2O', 'CO2'; 'CH*' for an excited state)")
            fname = f"number_density[{key!r}]"
            v0 = np.asarray(val, dtype=np.float64) if np.ndim(val) == 0 else _broadcast_number(val, shape)
            if v0 is not None:
                a = np.broadcast_to(v0, shape)   # read-only view
            else:
                a = _as_field(fname, val, shape)
            ranges[key] = _check_range(fname, a, 0.0, None, False, ">= 0 m^-3")
            nd[key] = a

        fv = self.soot_volume_fraction
        if fv is not None:
            fv = _as_field("soot_volume_fraction", fv, shape)
            _check_range("soot_volume_fraction", fv, 0.0, 1.0, False, "0 <= f_v <= 1")

        if not isinstance(self.metadata, Mapping):
            raise ValidationError("Volume field 'metadata': expected a mapping of str -> str")
        meta = {}
        for k, v in self.metadata.items():
            if not isinstance(k, str) or not isinstance(v, str):
                raise ValidationError(f"Volume field 'metadata': entry {k!r} must map str -> str, "
                                      f"got {type(v).__name__}")
            meta[k] = v

        set_(self, "bounds_min", bmin)
        set_(self, "bounds_max", bmax)
        set_(self, "temperature", T)
        set_(self, "pressure", p)
        set_(self, "number_density", MappingProxyType(nd))
        set_(self, "soot_volume_fraction", fv)
        set_(self, "metadata", MappingProxyType(meta))
        set_(self, "_ranges", ranges)       # (min, max) of T and of each density, from the checks above

    # ------------------------------------------------------------------ geometry
    @property
    def shape(self) -> tuple[int, int, int]:
        """Grid shape (nx, ny, nz)."""
        return self.temperature.shape

    @property
    def spacing(self) -> np.ndarray:
        """Voxel size along x, y, z [m], shape (3,)."""
        return (self.bounds_max - self.bounds_min) / np.asarray(self.shape, dtype=np.float64)

    def axis_centres(self, axis: int) -> np.ndarray:
        """Voxel-centre coordinates along ``axis`` (0, 1, 2) [m]."""
        n = self.shape[axis]
        return self.bounds_min[axis] + (np.arange(n) + 0.5) * self.spacing[axis]

    @property
    def species(self) -> tuple[str, ...]:
        """Names of the species with a nonzero number density somewhere."""
        return tuple(k for k, v in self.number_density.items() if self._range(k, v)[1] > 0.0)

    @property
    def uniform_pressure(self) -> float | None:
        """The pressure [Pa] if it is the same in every voxel, else None."""
        p = self.pressure
        p0 = p.flat[0]
        return float(p0) if (p.strides == (0, 0, 0) or np.all(p == p0)) else None

    # ------------------------------------------------------------------ composition
    def mole_fraction(self, name: str) -> np.ndarray:
        """Mole fraction of ``name``, X = n k T / p (ideal gas) [-], shape (nx, ny, nz).

        Raises :class:`~flamespec.errors.UnknownSpeciesError` (a ``KeyError``) naming the species if it is not in
        the volume.
        """
        if name not in self.number_density:
            raise UnknownSpeciesError(f"species {name!r} not in this volume (has {sorted(self.number_density)})")
        return self.number_density[name] * C.k * self.temperature / self.pressure

    @classmethod
    def from_mole_fractions(cls, bounds_min, bounds_max, temperature, pressure, mole_fractions: Mapping,
                            soot_volume_fraction=None, metadata=None) -> "Volume":
        """Build a volume from mole fractions: n = X p / (k T) (ideal gas law).

        Parameters
        ----------
        bounds_min, bounds_max : array_like (3,) [m]
        temperature : array_like (nx, ny, nz) [K], must be > 0 where converted
        pressure : float or array_like [Pa]
        mole_fractions : Mapping[str, array_like]
            Mole fraction X [-] per species (scalar or grid-shaped), 0 <= X <= 1.
        soot_volume_fraction, metadata : as for :class:`Volume`.
        """
        T = np.asarray(temperature, dtype=np.float64)
        _check_finite("temperature", T)
        _check_bound("temperature", T, ~(T > 0.0), "> 0 K to convert mole fractions to number densities")
        p = np.asarray(pressure, dtype=np.float64)
        _check_finite("pressure", p)
        _check_bound("pressure", p, ~(p > 0.0), "> 0 Pa")
        nd = {}
        for key, X in mole_fractions.items():
            X = np.asarray(X, dtype=np.float64)
            fname = f"mole_fractions[{key!r}]"
            _check_finite(fname, X)
            _check_bound(fname, X, (X < 0.0) | (X > 1.0), "0 <= X <= 1")
            n = X * p / (C.k * T)
            n.flags.writeable = False          # ours alone: the Volume shares it instead of copying
            nd[key] = np.broadcast_to(n, T.shape)
        return cls(bounds_min, bounds_max, T, p, nd, soot_volume_fraction,
                   metadata or {})

    def drop_empty(self) -> "Volume":
        """This volume without the species whose number density is zero everywhere (itself when there are none).

        The fields kept are this volume's own, already validated: they are not checked or copied again."""
        keep = {k: v for k, v in self.number_density.items() if self._range(k, v)[1] > 0.0}
        if len(keep) == len(self.number_density):
            return self
        new = object.__new__(Volume)
        for name in ("bounds_min", "bounds_max", "temperature", "pressure", "soot_volume_fraction", "metadata",
                     "_ranges"):
            object.__setattr__(new, name, getattr(self, name))
        object.__setattr__(new, "number_density", MappingProxyType(keep))
        return new

    def _range(self, key: str, a: np.ndarray) -> tuple:
        """(min, max) of the temperature (``key`` "temperature") or of a density, as found by the checks."""
        r = getattr(self, "_ranges", {}).get(key)
        return r if r is not None else (float(a.min()), float(a.max()))

    @property
    def temperature_range(self) -> tuple[float, float]:
        """``(T.min(), T.max())`` [K] of the temperature field (found once, by the volume's checks)."""
        return self._range("temperature", self.temperature)

    def _replace(self, **changes) -> "Volume":
        kw = dict(bounds_min=self.bounds_min, bounds_max=self.bounds_max, temperature=self.temperature,
                  pressure=self.pressure, number_density=dict(self.number_density),
                  soot_volume_fraction=self.soot_volume_fraction, metadata=dict(self.metadata))
        kw.update(changes)
        return Volume(**kw)

    # ------------------------------------------------------------------ files
    def save(self, path) -> Path:
        """Write to ``path``; the format follows the extension (``.npz`` or ``.nc``/``.nc4``/``.netcdf``)."""
        ext = Path(path).suffix.lower()
        if ext == ".npz":
            return self.save_npz(path)
        if ext in NETCDF_EXTS:
            return self.save_netcdf(path)
        if ext in ZARR_EXTS:
            return write_dataset(self.to_dataset(), path)
        raise ValidationError(f"{path}: unknown volume file extension {ext!r}; expected .npz, .nc or .zarr")

    def save_npz(self, path) -> Path:
        """Write an uncompressed ``.npz`` file atomically (exact round trip with :func:`load_volume`)."""
        payload = {"format": np.array(FORMAT_TAG), "bounds_min": self.bounds_min, "bounds_max": self.bounds_max,
                   "temperature": self.temperature, "metadata": np.array(json.dumps(dict(self.metadata)))}
        up = self.uniform_pressure
        payload["pressure"] = np.array(up) if up is not None else self.pressure
        for k, v in self.number_density.items():
            payload[f"n_{k}"] = np.ascontiguousarray(v)
        if self.soot_volume_fraction is not None:
            payload["soot_volume_fraction"] = self.soot_volume_fraction

        def write(tmp: str):
            with open(tmp, "wb") as fh:
                np.savez(fh, **payload)
        return _atomic_write(path, write)

    def save_netcdf(self, path) -> Path:
        """Write a netCDF-4 file (xarray, engine h5netcdf) atomically: :func:`flamespec.render.fields.volume_dataset`
        (CF attributes; variables ``temperature`` [K], ``pressure`` [Pa] (0-d when uniform), ``n_<species>`` [m-3],
        ``soot_volume_fraction`` [1] on dims (x, y, z); voxel-centre coordinates with exact cell bounds [m])."""
        return write_dataset(self.to_dataset(), path)

    def to_dataset(self):
        """This volume as a CF ``xarray.Dataset`` (:func:`flamespec.render.fields.volume_dataset`)."""
        return volume_dataset(self)

    @classmethod
    def from_dataset(cls, ds, *, time_index: int | None = None, source: str = "<dataset>", **conversion) -> "Volume":
        """A volume from an ``xarray.Dataset`` (CF names and units, converted: :func:`flamespec.render.fields.
        dataset_fields`; ``time_index`` picks a frame of a time series; ``conversion``: ``soot_density``,
        ``mean_molar_mass``).  A ValidationError of the contents starts with ``source``."""
        fields = dataset_fields(ds, source=source, time_index=time_index, **conversion)
        try:
            return cls(**fields)
        except ValidationError as exc:
            raise ValidationError(f"{source}: {exc}") from exc


def near_cubic_grid(resolution: int, lo, hi):
    """A near-cubic voxel grid over the box ``[lo, hi]`` [m] with ``resolution`` cells on its longest axis.

    The other axes get the same spacing, rounded to whole cells (at least one).  Returns ``(shape, centres)``:
    the grid shape (nx, ny, nz) and the three arrays of voxel-centre coordinates [m], ``lo + (i + 0.5) h``, as
    :meth:`Volume.axis_centres` gives them for a volume on this box.
    """
    resolution = require_int("resolution", int(resolution) if isinstance(resolution, np.integer) else resolution,
                             *RESOLUTION_RANGE, what="an integer number of cells along the longest axis")
    lo = np.asarray(lo, dtype=np.float64)
    hi = np.asarray(hi, dtype=np.float64)
    ext = hi - lo
    h = ext.max() / resolution
    shape = tuple(int(max(1, round(e / h))) for e in ext)
    shape = tuple(resolution if e == ext.max() else s for e, s in zip(ext, shape))
    centres = [lo[i] + (np.arange(shape[i]) + 0.5) * ext[i] / shape[i] for i in range(3)]
    return shape, centres


def _atomic_write(path, write) -> Path:
    """Call ``write(tmp)`` on a temporary file next to ``path`` and rename it into place
    (:func:`flamespec.render.output.atomic_path`)."""
    with atomic_path(path, ".tmp") as tmp:
        write(str(tmp))
    return Path(path)


def load_volume(path, time_index: int | None = None) -> Volume:
    """Read a volume (format from the extension: ``.npz``, netCDF ``.nc`` or a ``.zarr`` store; netCDF and zarr
    follow CF conventions, :mod:`flamespec.render.fields`; ``time_index`` picks a frame of a time series).

    Raises
    ------
    ParseError
        The file is missing a required variable or is not a flamespec volume (names the file).
    ValidationError
        The contents fail :class:`Volume` validation (the message starts with the file name).
    """
    path = Path(path)
    ext = path.suffix.lower()
    if ext == ".npz":
        fields = _read_npz(path)
    elif ext in NETCDF_EXTS + ZARR_EXTS:
        with open_dataset(path) as ds:
            fields = dataset_fields(ds, source=str(path), time_index=time_index)
    else:
        raise ParseError(path, None, None, "a volume file ending in .npz, .nc or .zarr", path.suffix)
    try:
        return Volume(**fields)
    except ValidationError as exc:
        raise ValidationError(f"{path}: {exc}") from exc


def iter_volumes(path):
    """``(time [s], Volume)`` for each frame of a netCDF/zarr time series (a file without a time dimension: one
    frame at time 0).  Lazy: each frame is read when the iteration reaches it."""
    path = Path(path)
    with open_dataset(path) as ds:
        times = dataset_times(ds, str(path))
        if times is None:
            yield 0.0, Volume.from_dataset(ds, source=str(path))
            return
        for i, t in enumerate(times):
            yield float(t), Volume.from_dataset(ds, time_index=i, source=str(path))


def _read_npz(path: Path) -> dict:
    """The arrays of a flamespec ``.npz`` volume; every way the file can be broken is a ParseError naming it."""
    if path.is_dir():
        raise ParseError(path, None, None, "a numpy .npz archive", "a directory")
    try:
        with open(path, "rb") as fh:
            head = fh.read(4)
    except OSError as exc:
        raise ParseError(path, None, None, "a readable numpy .npz archive", exc.strerror or str(exc)) from exc
    if not head:
        raise ParseError(path, None, None, "a numpy .npz archive", "an empty file")
    if head != b"PK\x03\x04":
        raise ParseError(path, None, None, "a numpy .npz archive (a zip file)", "no zip signature at the start")
    try:
        with np.load(path, allow_pickle=False) as z:
            names = set(z.files)
            for req in ("bounds_min", "bounds_max", "temperature", "pressure"):
                if req not in names:
                    raise ParseError(path, None, req, f"an array named {req!r}")
            if "format" in names and str(z["format"]) != FORMAT_TAG:
                raise ParseError(path, None, "format", FORMAT_TAG, str(z["format"]))
            meta = {}
            if "metadata" in names:
                try:
                    meta = json.loads(str(z["metadata"]))
                except json.JSONDecodeError as exc:
                    raise ParseError(path, None, "metadata", "a JSON object",
                                     f"{exc.msg} at character {exc.pos}") from None
                if not isinstance(meta, dict):
                    raise ParseError(path, None, "metadata", "a JSON object", type(meta).__name__)
            return dict(bounds_min=z["bounds_min"], bounds_max=z["bounds_max"], temperature=z["temperature"],
                        pressure=z["pressure"],
                        number_density={n[2:]: z[n] for n in z.files if n.startswith("n_")},
                        soot_volume_fraction=z["soot_volume_fraction"] if "soot_volume_fraction" in names else None,
                        metadata=meta)
    except ParseError:
        raise
    except (OSError, ValueError, EOFError, zipfile.BadZipFile, zlib.error) as exc:
        raise ParseError(path, None, None, "a complete numpy .npz archive",
                         f"{type(exc).__name__}: {exc}" if str(exc) else type(exc).__name__) from exc
