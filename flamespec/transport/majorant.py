"""Majorants and empty-space skipping: per-block bounds of the coefficients and the block walk of the kernels.

:func:`build_majorant` bounds the coefficients of a :class:`~flamespec.transport.medium.Medium` per block of
voxels; the numba straight marcher skips runs of segments whose midpoints lie in blocks below given thresholds
(two levels: blocks of ``COARSEN^3`` majorant blocks first, :func:`coarsen_max`).  The skip formulas
(:func:`block_of`, :func:`block_exit`, :func:`skip_to`) are written here once and compiled into the kernels by
:mod:`flamespec.transport.kernels`.  The error bound of skipping is stated in
:mod:`flamespec.transport.march_numba`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from flamespec.errors import ValidationError
from flamespec.transport.rte import segment_end

__all__ = ["Majorant", "build_majorant", "block_extremum", "coarsen_max", "range_max", "block_of", "block_exit", "skip_to", "skip_test", "COARSEN"]

#: Empty-space skipping looks first at blocks of COARSEN^3 majorant blocks (one jump over a large empty region).
COARSEN = 4


@dataclass(frozen=True)
class Majorant:
    """Coarse per-block upper bounds of the coefficients, for empty-space skipping.

    Block ``(bx, by, bz)`` covers voxels ``[b*block, (b+1)*block)`` on each axis (the last block may be
    smaller).  The bounds hold for every point of the block's region, including the trilinear footprint
    (one voxel beyond the block) plus one extra voxel of safety margin against rounding at block faces.

    Attributes
    ----------
    block : int
        Block edge in voxels.
    kappa_max : ndarray, shape (nbx, nby, nbz)
        Upper bound over the block and over channels of the total absorption coefficient [m^-1].
    emission_max : ndarray, shape (nbx, nby, nbz)
        Upper bound over the block and over channels of the total emission coefficient [radiance m^-1].
    """

    block: int
    kappa_max: np.ndarray
    emission_max: np.ndarray

    @property
    def shape(self) -> tuple:
        return self.kappa_max.shape


def block_extremum(a: np.ndarray, block: int, margin: int, take_max: bool) -> np.ndarray:
    """Max (or min) of a 3-D array over each block of ``block^3`` voxels widened by ``margin`` voxels on every
    side (clipped at the array edges).  Separable, axis by axis, so the work shrinks after each axis (the first,
    x, takes whole planes, the largest stride).  Along an axis, each block's rows are reduced in place by strided
    views ``a[k::block]`` (row k of every block; the short last block has fewer), and row ``k`` outside each block
    on either side by one more strided view per offset, or by a gather of those rows where the window is clipped
    at an array end (indices clipped to the array repeat its end rows, which lie in the clipped window anyway), so
    the result is exactly that of the clipped window.  (A single block has no neighbours: its window is the whole
    axis.)  No array is transposed or copied whole; min and max are exact, so any order gives the same bounds."""
    red = np.maximum if take_max else np.minimum
    a = np.asarray(a)
    for axis in range(3):
        n = a.shape[axis]
        nb = -(-n // block)

        def rows(start, stop=None, step=block):
            sl = [slice(None)] * 3
            sl[axis] = slice(start, stop, step)
            return a[tuple(sl)]

        out = rows(0).copy()                        # row 0 of every block
        for k in range(1, min(block, n)):
            r = rows(k)                             # row k of every block that has one (the short last may not)
            o = out[tuple(slice(0, r.shape[axis]) if d == axis else slice(None) for d in range(3))]
            red(o, r, out=o)
        if margin and nb > 1:
            head = tuple(slice(1, None) if d == axis else slice(None) for d in range(3))
            tail = tuple(slice(0, nb - 1) if d == axis else slice(None) for d in range(3))
            for k in range(1, margin + 1):
                below = block * np.arange(1, nb) - k        # row k below blocks 1 .. nb-1
                above = block * np.arange(1, nb) - 1 + k    # row k above blocks 0 .. nb-2
                for idx, dst in ((below, head), (above, tail)):
                    if idx[0] >= 0 and idx[-1] <= n - 1:
                        r = rows(int(idx[0]), int(idx[-1]) + 1)
                    else:
                        r = np.take(a, np.clip(idx, 0, n - 1), axis=axis)
                    red(out[dst], r, out=out[dst])
        a = out
    return np.ascontiguousarray(a)


def build_majorant(medium, block: int = 8) -> Majorant:
    """Per-block upper bounds of total kappa and total emission, max over channels.

    For block ``b`` the bound is ``sum_a max_w_a * max_{T nodes} max_c table[a, T, c]``, where ``max_w_a`` is
    the largest weight of absorber ``a`` on the block's voxels dilated by 2 voxels (the trilinear footprint
    reaches 1 voxel beyond the block; the second voxel is a margin against rounding of block exits), and the
    table maximum runs over the table nodes bracketing the dilated block's temperature range (linear
    interpolation in T stays below the bracketing nodes).  Hence for every point ``p`` of the block and every
    channel ``c``: ``kappa_c(p) <= kappa_max[b]`` and ``j_c(p) <= emission_max[b]``.  A block whose bounds are
    exactly 0 contributes exactly nothing.

    Parameters
    ----------
    medium : Medium
    block : int
        Block edge in voxels (>= 1).

    Returns
    -------
    Majorant
    """
    block = int(block)
    if block < 1:
        raise ValidationError(f"majorant block must be >= 1, got {block}")
    margin = 2  # trilinear footprint (1 voxel) + 1 voxel against rounding at block exits
    T = medium.temperature
    Tlo = block_extremum(T, block, margin, take_max=False)
    Thi = block_extremum(T, block, margin, take_max=True)
    tg = medium.tables.temperature
    nT = tg.size
    ilo = np.clip(np.searchsorted(tg, Tlo, side="right") - 1, 0, nT - 1)
    ihi = np.clip(np.searchsorted(tg, Thi, side="left"), 0, nT - 1)
    kmax = np.zeros(Tlo.shape)
    emax = np.zeros(Tlo.shape)
    for a in range(medium.tables.n_absorbers):
        wmax = block_extremum(medium.weights[a], block, margin, take_max=True)
        if not np.any(wmax > 0):
            continue
        kt = medium.tables.kappa[a].max(axis=-1)  # (nT,)
        et = medium.tables.emission[a].max(axis=-1)
        kmax += wmax * range_max(kt, ilo, ihi)
        emax += wmax * range_max(et, ilo, ihi)
    kmax.flags.writeable = False
    emax.flags.writeable = False
    return Majorant(block=block, kappa_max=kmax, emission_max=emax)


def range_max(values, lo, hi):
    """``max(values[lo:hi + 1])`` for arrays of inclusive index ranges ``lo <= hi`` (any shape), by a sparse
    table: maxima over windows of 2^k entries, then the max of the two windows of the largest 2^k <= the range
    length that cover it (O(n log n) set-up, two look-ups per range; Bender & Farach-Colton 2000)."""
    v = np.asarray(values, dtype=np.float64)
    lo = np.asarray(lo, dtype=np.intp)
    hi = np.asarray(hi, dtype=np.intp)
    levels = [v]
    while (1 << len(levels)) <= v.size:       # level k: maxima of the windows v[i : i + 2^k]
        half = 1 << (len(levels) - 1)
        levels.append(np.maximum(levels[-1][:-half], levels[-1][half:]))
    table = np.zeros((len(levels), v.size))
    for i, lv in enumerate(levels):
        table[i, :lv.size] = lv
    length = np.maximum(hi - lo + 1, 1)
    k = np.floor(np.log2(length)).astype(np.intp)
    k = np.where((1 << (k + 1)) <= length, k + 1, np.where((1 << k) > length, k - 1, k))  # exact floor(log2)
    out = np.maximum(table[k, lo], table[k, np.maximum(hi - (1 << k) + 1, lo)])
    return np.where(hi >= lo, out, 0.0)


def coarsen_max(a, f):
    """Max of a 3-D array over blocks of f^3 entries (zero padded at the far ends; the entries are >= 0):
    a bound of a bound, so a coarse block that is <= eps has only fine blocks <= eps."""
    a = np.asarray(a, dtype=np.float64)
    pad = [(0, (-n) % f) for n in a.shape]
    a = np.pad(a, pad)
    nx, ny, nz = (n // f for n in a.shape)
    return np.ascontiguousarray(a.reshape(nx, f, ny, f, nz, f).max(axis=(1, 3, 5)))


def block_of(x, lo, inv_hb, nb):
    """Index of the block containing world coordinate ``x`` on one axis (``inv_hb`` = 1 / block edge [m^-1]),
    clamped to ``[0, nb - 1]``."""
    return min(max(int(np.floor((x - lo) * inv_hb)), 0), nb - 1)


def block_exit(o, d, t_ref, lo, h, b, block, n):
    """Ray parameter where the ray ``o + t d`` leaves the block ``b`` (3 ints) of ``block`` voxels per edge
    (the exit face of the slab test, Williams et al. 2005); ``t_ref`` at least; inf when parallel on all axes."""
    t_exit = np.inf
    for a in range(3):
        if d[a] > 0.0:
            hi = lo[a] + min((b[a] + 1) * block, n[a]) * h[a]
            t = (hi - o[a]) / d[a]
            if t < t_exit:
                t_exit = t
        elif d[a] < 0.0:
            lw = lo[a] + b[a] * block * h[a]
            t = (lw - o[a]) / d[a]
            if t < t_exit:
                t_exit = t
    return max(t_exit, t_ref)


def skip_to(t_exit, a0, a1, ur, k, ds):
    """Where a march resumes after skipping an empty block left at ``t_exit``: the end of the last segment
    (:func:`flamespec.transport.rte.segment_end`) whose full-step midpoint lies inside the block, and the number
    of the next segment."""
    if t_exit >= a1:
        return a1, k  # the block contains the box exit: nothing left to add
    kn = k + 1
    kk = int(np.floor((t_exit - a0) / ds - ur + 1.5)) + 1
    if kk > kn:
        kn = kk
    return segment_end(a0, a1, ur, kn - 1, ds), kn


def skip_test(px, py, pz, t, o, d, lo, h, inv_hb, inv_hc, kmaj, emaj, ckmaj, cemaj, n, block, cblock, keps, jeps):
    """The skip test of the straight stepper at the point ``p = o + t d`` of a ray: whether its block may be skipped
    (majorant bounds of kappa and emission at most ``keps``, ``jeps``), the coarse level first (``COARSEN^3`` blocks
    of ``block`` voxels at a time, ``cblock = block * COARSEN``), and where the ray leaves the block that decided
    (:func:`block_exit`: the coarse block when it may be skipped, else the fine one).  Scalars (the kernels)."""
    bx = block_of(px, lo[0], inv_hc[0], ckmaj.shape[0])
    by = block_of(py, lo[1], inv_hc[1], ckmaj.shape[1])
    bz = block_of(pz, lo[2], inv_hc[2], ckmaj.shape[2])
    if ckmaj[bx, by, bz] <= keps and cemaj[bx, by, bz] <= jeps:
        return True, block_exit(o, d, t, lo, h, (bx, by, bz), cblock, n)
    bx = block_of(px, lo[0], inv_hb[0], kmaj.shape[0])
    by = block_of(py, lo[1], inv_hb[1], kmaj.shape[1])
    bz = block_of(pz, lo[2], inv_hb[2], kmaj.shape[2])
    t_exit = block_exit(o, d, t, lo, h, (bx, by, bz), block, n)
    return kmaj[bx, by, bz] <= keps and emaj[bx, by, bz] <= jeps, t_exit
