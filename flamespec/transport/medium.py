"""The medium as the ray-marcher sees it: fields on a grid plus per-absorber tables in temperature.

The renderer knows nothing about species or spectra.  It marches ``nC`` channels (spectral bins, or the
three XYZ channels of Pegoraro & Parker's fast mode) through a medium given by primitive arrays:

* :class:`MediumTables` -- for each absorber ``a`` (a species, soot, ...), on an ascending temperature grid,
  the absorption coefficient per unit of absorber weight ``kappa[a, iT, c]`` and the emission coefficient
  per unit weight ``emission[a, iT, c]``.
* :class:`Medium` -- a :class:`~flamespec.transport.grid.GridSpec`, the temperature field and the absorber
  weights (number density [m^-3] for species, volume fraction for soot: whatever unit the table is per).

Coefficients at a point ``p`` (the model both back ends implement):

1. ``T(p)`` and ``w_a(p)`` by trilinear interpolation between voxel centres; outside the centres (within
   half a voxel of the box faces) the nearest centre value is used on that axis (clamped index);
2. linear interpolation of the tables in ``T``:
   ``kappa_c(p) = sum_a w_a(p) kappa[a, T(p), c]`` and ``j_c(p) = sum_a w_a(p) emission[a, T(p), c]``.

Temperatures are never clamped silently: a :class:`Medium` whose field leaves the table's range is rejected
with :class:`~flamespec.errors.ValidationError`.

The interpolation formulas are those of :mod:`flamespec.transport.interp` (pure arithmetic: the numpy back end
calls them on arrays, the numba back end compiles the same function objects for scalars); the majorant grid of
empty-space skipping is :mod:`flamespec.transport.majorant`.  Both are re-exported here under their old names.
"""

from __future__ import annotations

import copy
import functools
from dataclasses import dataclass

import numpy as np

from flamespec.arrays import readonly
from flamespec.errors import ValidationError
from flamespec.transport import interp
from flamespec.transport.grid import GridSpec
from flamespec.transport.interp import (  # noqa: F401  (re-exported: the medium's interpolation model)
    TABLE_GRID_GENERAL,
    TABLE_GRID_UNIFORM_INV_T,
    TABLE_GRID_UNIFORM_T,
    axis_cell,
    grid_cells,
    lerp,
    table_grid_map,
    table_position,
    trilinear,
    trilinear_field,
    voxel_coordinate,
)
from flamespec.transport.majorant import Majorant, build_majorant

__all__ = [
    "MediumTables", "Medium", "Majorant", "build_majorant", "source_function_bound",
    "coefficients_at", "grid_cells", "voxel_coordinate", "axis_cell", "trilinear", "trilinear_field", "table_position",
    "lerp", "table_grid_map", "TABLE_GRID_GENERAL", "TABLE_GRID_UNIFORM_T", "TABLE_GRID_UNIFORM_INV_T",
]

CHANNEL_KINDS = ("spectral", "xyz")


# ----------------------------------------------------------------------------------------------------------
# data
# ----------------------------------------------------------------------------------------------------------
def _frozen(a) -> np.ndarray:
    """``a`` as a read-only C-contiguous float64 array: shared when it already is one (e.g. a field of a frozen
    Volume: copying a 256^3 field costs ~0.05 s and its memory), else a read-only copy."""
    if isinstance(a, np.ndarray) and a.dtype == np.float64 and a.flags.c_contiguous and not a.flags.writeable:
        return a
    return readonly(a, np.float64)


@dataclass(frozen=True)
class MediumTables:
    """Per-absorber absorption and emission coefficients on a temperature grid.

    Parameters
    ----------
    temperature : array_like, shape (nT,)
        Strictly ascending temperature grid [K], nT >= 2.
    kappa : array_like, shape (nA, nT, nC)
        Absorption coefficient per unit absorber weight [m^-1 per weight unit], >= 0, finite.
    emission : array_like, shape (nA, nT, nC)
        Emission coefficient per unit absorber weight [W m^-3 sr^-1 m^-1 per weight unit for spectral
        channels; W m^-3 sr^-1 per weight unit (tristimulus-weighted) for "xyz"], >= 0, finite.  In LTE it is
        ``kappa * B(T)`` averaged over the bin (Kirchhoff; Pegoraro & Parker 2006, P&P eq. 4).
    names : sequence of str, length nA
        Absorber names (e.g. ``("soot", "H2O")``).
    channel_kind : {"spectral", "xyz"}
        What the channels are.
    channel_axis : array_like, shape (nC,), optional
        Channel centres (e.g. wavelengths [m]) for bookkeeping; not used by the marcher.
    """

    temperature: np.ndarray
    kappa: np.ndarray
    emission: np.ndarray
    names: tuple
    channel_kind: str = "spectral"
    channel_axis: np.ndarray | None = None

    def __post_init__(self):
        T = readonly(self.temperature, np.float64).reshape(-1)
        k = readonly(self.kappa, np.float64)
        e = readonly(self.emission, np.float64)
        names = tuple(str(n) for n in (self.names if not isinstance(self.names, str) else [self.names]))
        if T.size < 2:
            raise ValidationError(f"MediumTables needs at least 2 temperatures, got {T.size}")
        if not np.all(np.isfinite(T)) or not np.all(np.diff(T) > 0) or T[0] <= 0:
            raise ValidationError("MediumTables temperature grid must be finite, positive, strictly ascending")
        if k.ndim != 3 or e.shape != k.shape:
            raise ValidationError(f"kappa and emission must both be (nA, nT, nC); got {k.shape}, {e.shape}")
        if k.shape[1] != T.size:
            raise ValidationError(f"tables have nT={k.shape[1]} but the temperature grid has {T.size}")
        if k.shape[0] != len(names):
            raise ValidationError(f"{k.shape[0]} absorbers in the tables but {len(names)} names")
        if k.shape[2] < 1:
            raise ValidationError("tables need at least one channel")
        for label, arr in (("kappa", k), ("emission", e)):
            if not np.all(np.isfinite(arr)):
                raise ValidationError(f"MediumTables.{label} has non-finite entries")
            if np.any(arr < 0):
                raise ValidationError(f"MediumTables.{label} has negative entries (min {arr.min():g})")
        if self.channel_kind not in CHANNEL_KINDS:
            raise ValidationError(f"channel_kind must be one of {CHANNEL_KINDS}, got {self.channel_kind!r}")
        axis = None if self.channel_axis is None else readonly(self.channel_axis, np.float64).reshape(-1)
        if axis is not None and axis.size != k.shape[2]:
            raise ValidationError(f"channel_axis has {axis.size} entries for {k.shape[2]} channels")
        object.__setattr__(self, "temperature", T)
        object.__setattr__(self, "kappa", k)
        object.__setattr__(self, "emission", e)
        object.__setattr__(self, "names", names)
        object.__setattr__(self, "channel_axis", axis)

    @property
    def n_absorbers(self) -> int:
        return self.kappa.shape[0]

    @property
    def n_channels(self) -> int:
        return self.kappa.shape[2]

    @functools.cached_property
    def inverse_spacing(self) -> np.ndarray:
        """``1 / (T[i+1] - T[i])`` per interval of the temperature grid (:func:`interp.table_inverse_spacing`,
        computed once: the table fraction is then a multiplication)."""
        return readonly(interp.table_inverse_spacing(self.temperature), np.float64)

    @functools.cached_property
    def kappa_node_max(self) -> np.ndarray:
        """``max_c kappa[a, iT, c]``, shape (nA, nT): the kernels' per-sample optical-depth bound (with
        :func:`interp.mix_bound`), which lets a sample that is thin in every channel skip the exponential."""
        return readonly(self.kappa.max(axis=2), np.float64)

    @functools.cached_property
    def grid_map(self) -> tuple:
        """``(kind, origin, inv_step)`` of the temperature grid, see :func:`table_grid_map` (computed once)."""
        return table_grid_map(self.temperature)


@dataclass(frozen=True)
class Medium:
    """Fields on a grid plus the tables that turn them into coefficients.

    Parameters
    ----------
    grid : GridSpec
        Geometry [m].
    temperature : array_like, shape (nx, ny, nz)
        Temperature at voxel centres [K]; finite, positive, within the table's temperature range.
    weights : array_like, shape (nA, nx, ny, nz)
        Absorber weights at voxel centres (number density [m^-3], volume fraction, ...: the unit the
        corresponding table is "per"), >= 0 and finite.
    tables : MediumTables
        Coefficients per unit weight.
    majorant : Majorant, optional
        Coarse bounds for empty-space skipping; see :func:`build_majorant` and :meth:`with_majorant`.

    Raises
    ------
    ValidationError
        Shapes disagree, values are not finite / negative, or the field's temperature range is not spanned
        by the table (no silent clamping).
    """

    grid: GridSpec
    temperature: np.ndarray
    weights: np.ndarray
    tables: MediumTables
    majorant: Majorant | None = None

    def __post_init__(self):
        if not isinstance(self.grid, GridSpec):
            raise ValidationError(f"Medium.grid must be a GridSpec, got {type(self.grid).__name__}")
        if not isinstance(self.tables, MediumTables):
            raise ValidationError(f"Medium.tables must be MediumTables, got {type(self.tables).__name__}")
        T = _frozen(self.temperature)
        W = _frozen(self.weights)
        shape = self.grid.shape
        if T.shape != shape:
            raise ValidationError(f"temperature field has shape {T.shape}, grid is {shape}")
        if W.ndim == 3 and self.tables.n_absorbers == 1:
            W = readonly(W[None], np.float64)
        if W.shape != (self.tables.n_absorbers, *shape):
            raise ValidationError(
                f"weights must be (nA={self.tables.n_absorbers}, {shape[0]}, {shape[1]}, {shape[2]}), got {W.shape}")
        # one min and one max pass per field (NaN propagates through both, +-inf shows in one of them)
        tmin, tmax = (float(T.min()), float(T.max())) if T.size else (1.0, 1.0)
        if not (np.isfinite(tmin) and np.isfinite(tmax)) or tmin <= 0:
            raise ValidationError("temperature field must be finite and positive [K]")
        wmin, wmax = (float(W.min()), float(W.max())) if W.size else (0.0, 0.0)
        if not (np.isfinite(wmin) and np.isfinite(wmax)) or wmin < 0:
            raise ValidationError("absorber weights must be finite and >= 0")
        Tg = self.tables.temperature
        if tmin < Tg[0] or tmax > Tg[-1]:
            raise ValidationError(
                f"temperature field spans [{tmin:g}, {tmax:g}] K but the tables cover only "
                f"[{Tg[0]:g}, {Tg[-1]:g}] K; extend the tables (temperatures are never clamped)")
        if self.majorant is not None and not isinstance(self.majorant, Majorant):
            raise ValidationError("Medium.majorant must be a Majorant or None")
        object.__setattr__(self, "temperature", T)
        object.__setattr__(self, "weights", W)

    @property
    def n_channels(self) -> int:
        return self.tables.n_channels

    @functools.cached_property
    def packed_fields(self) -> np.ndarray:
        """Temperature and weights interleaved voxel by voxel, for one memory gather per interpolation corner.

        Returns
        -------
        ndarray, shape (nx, ny, nz, 1 + nA), read-only
            ``[..., 0]`` is the temperature [K], ``[..., 1 + a]`` the weight of absorber ``a`` (the same values
            as :attr:`temperature` and :attr:`weights`; built once per medium, then cached).
        """
        F = np.empty((*self.grid.shape, 1 + self.tables.n_absorbers))
        F[..., 0] = self.temperature
        F[..., 1:] = np.moveaxis(self.weights, 0, -1)
        F.flags.writeable = False
        return F

    def with_majorant(self, block: int = 8) -> "Medium":
        """This medium with a majorant grid attached (built by :func:`build_majorant`)."""
        m = copy.copy(self)     # fields and tables as validated when this medium was built: not checked again
        object.__setattr__(m, "majorant", build_majorant(self, block=block))
        return m


def coefficients_at(medium: Medium, points) -> tuple[np.ndarray, np.ndarray]:
    """Absorption and emission coefficients at world points (the model stated in the module docstring; the
    mixture of P&P eq. 4, trilinear fields and tables linear in T, :mod:`flamespec.transport.interp`).

    Parameters
    ----------
    medium : Medium
    points : array_like, shape (N, 3)
        Points [m] inside the grid's box.

    Returns
    -------
    kappa : ndarray, shape (N, nC)
        Absorption coefficient [m^-1].
    j : ndarray, shape (N, nC)
        Emission coefficient [radiance units m^-1].
    """
    p = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    cell = interp.grid_cells(medium.grid, p)
    T = interp.trilinear_field(medium.temperature, *cell)
    it, ft = interp.table_position(medium.tables.temperature, T, medium.tables.inverse_spacing)
    ft = ft[:, None]
    nC = medium.n_channels
    kap = np.zeros((p.shape[0], nC))
    jj = np.zeros((p.shape[0], nC))
    for a in range(medium.tables.n_absorbers):
        w = interp.trilinear_field(medium.weights[a], *cell)[:, None]
        kt = medium.tables.kappa[a]
        et = medium.tables.emission[a]
        kap = interp.mix(kap, w, kt[it], kt[it + 1], ft)
        jj = interp.mix(jj, w, et[it], et[it + 1], ft)
    return kap, jj


# ----------------------------------------------------------------------------------------------------------
# bounds
# ----------------------------------------------------------------------------------------------------------
def source_function_bound(tables: MediumTables) -> np.ndarray:
    """Upper bound per channel of the source function ``S_c = j_c / kappa_c`` anywhere in a medium.

    For a mixture ``S_c = sum_a w_a e_a / sum_a w_a k_a <= max_a (e_a / k_a)`` (a weighted mean), and linear
    interpolation in T keeps the ratio below the larger node ratio.  The radiance any remainder of a ray can
    deliver is at most ``max(S_c bound, background_c)`` (formal solution of the RTE; Pegoraro & Parker 2006,
    P&P eq. 2).  In LTE, ``S = B(T) <= B(T_max)`` (Kirchhoff).

    Parameters
    ----------
    tables : MediumTables

    Returns
    -------
    ndarray, shape (nC,)
        Bound [radiance units]; ``inf`` for a channel where some entry emits with zero absorption.
    """
    k = tables.kappa
    e = tables.emission
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = np.where(k > 0, e / np.where(k > 0, k, 1.0), np.where(e > 0, np.inf, 0.0))
    return ratio.max(axis=(0, 1))
