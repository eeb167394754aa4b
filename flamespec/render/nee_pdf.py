"""The solid-angle density of a direction toward a point sampled in the volume: ``p(w) = int_0^inf q(x + t w) t^2 dt``.

Points ``y`` drawn with a volume density ``q`` [m^-3] that is constant in each voxel (the flame's
:class:`~flamespec.render.pathtrace.EmissionSampler`) give, seen from ``x``, directions ``w = (y - x) / |y - x|``
with density ``p(w) = int q(x + t w) t^2 dt`` [sr^-1] (``dV = t^2 dt dw``).  With ``q`` piecewise constant the
integral is exact: the sum over the voxels the ray crosses of ``q_v (t_out^3 - t_in^3) / 3``, the voxels found by
a 3-D DDA (Amanatides & Woo 1987).  The numba kernel and the numpy reference walk the same voxels and use the same
:func:`segment_t2`.

References
----------
Amanatides, J., Woo, A. (1987), A fast voxel traversal algorithm for ray tracing, Eurographics 87;
Pharr, Jakob & Humphreys (2023), PBR 4th ed., §4.2.3 (the change of variables dV = t^2 dt dw).
"""

from __future__ import annotations

import numpy as np

from flamespec.backend import with_globals

__all__ = ["segment_t2", "direction_pdf", "ray_box_span"]


def segment_t2(t0, t1):
    """``int_{t0}^{t1} t^2 dt = (t1^3 - t0^3) / 3``."""
    return (t1 * t1 * t1 - t0 * t0 * t0) / 3.0


_SPAN = None


def _span_kernel():
    global _SPAN
    if _SPAN is None:
        import numba

        @numba.njit(nogil=True, cache=True)
        def span(o, d, lo, hi, t0, t1):  # pragma: no cover - compiled
            for r in range(o.shape[0]):
                a, b = 0.0, np.inf
                for k in range(3):
                    if d[r, k] != 0.0:
                        inv = 1.0 / d[r, k]
                        ta, tb = (lo[k] - o[r, k]) * inv, (hi[k] - o[r, k]) * inv
                        if ta > tb:
                            ta, tb = tb, ta
                        a = max(a, ta)
                        b = min(b, tb)
                    elif o[r, k] < lo[k] or o[r, k] > hi[k]:
                        a = np.inf
                t0[r], t1[r] = a, b

        _SPAN = span
    return _SPAN


def ray_box_span(o, d, lo, hi, backend: str = "auto"):
    """Entry and exit parameters (t >= 0) of rays through the box ``[lo, hi]`` (empty when exit <= entry); the
    slab method (Kay & Kajiya 1986), numba or the numpy reference."""
    if backend != "numpy":
        try:
            kernel = _span_kernel()
        except ImportError:
            kernel = None
        if kernel is not None:
            o = np.ascontiguousarray(o, dtype=np.float64).reshape(-1, 3)
            t0, t1 = np.empty(o.shape[0]), np.empty(o.shape[0])
            kernel(o, np.ascontiguousarray(d, dtype=np.float64).reshape(-1, 3), np.asarray(lo, dtype=np.float64),
                   np.asarray(hi, dtype=np.float64), t0, t1)
            return t0, t1
    with np.errstate(divide="ignore", invalid="ignore"):
        inv = 1.0 / d
        ta, tb = (lo - o) * inv, (hi - o) * inv
    t0 = np.nanmax(np.where(np.isnan(ta), -np.inf, np.minimum(ta, tb)), axis=1)
    t1 = np.nanmin(np.where(np.isnan(ta), np.inf, np.maximum(ta, tb)), axis=1)
    return np.maximum(t0, 0.0), t1


def _numpy_pdf(o, d, lo, h, shape, q, t0, t1, rows):
    n = o.shape[0]
    out = np.zeros(n)
    idx = np.flatnonzero(t1 > t0)
    if not idx.size:
        return out
    o, d, t, t1, rows = o[idx], d[idx], t0[idx].copy(), t1[idx], rows[idx]
    shp = np.asarray(shape)
    p = o + (t + 1e-12 * (t1 - t))[:, None] * d
    cell = np.clip(np.floor((p - lo) / h).astype(np.int64), 0, shp - 1)
    step = np.where(d > 0, 1, -1)
    with np.errstate(divide="ignore", invalid="ignore"):
        nxt = lo + (cell + (d > 0)) * h
        tmax = np.where(d != 0, (nxt - o) / d, np.inf)
        tdel = np.where(d != 0, h / np.abs(d), np.inf)
    acc = np.zeros(idx.size)
    live = np.arange(idx.size)
    while live.size:
        ax = np.argmin(tmax[live], axis=1)
        te = np.minimum(tmax[live, ax], t1[live])
        c = cell[live]
        acc[live] += q[rows[live], c[:, 0], c[:, 1], c[:, 2]] * segment_t2(t[live], te)
        t[live] = te
        cell[live, ax] += step[live, ax]
        tmax[live, ax] += tdel[live, ax]
        ok = (te < t1[live]) & np.all((cell[live] >= 0) & (cell[live] < shp), axis=1)
        live = live[ok]
    out[idx] = acc
    return out


def _pdf_kernel(o, d, lo, h, nx, ny, nz, q, t0, t1, rows, out):  # pragma: no cover - compiled
    """``p(w)`` of each ray by the 3-D DDA (the numba back end of :func:`direction_pdf`; ``_prange`` is
    ``numba.prange`` and ``_seg`` :func:`segment_t2` compiled inline, bound at build time)."""
    for r in _prange(o.shape[0]):  # noqa: F821 (bound by _numba_kernel)
        k = rows[r]
        t, tend = t0[r], t1[r]
        if not tend > t:
            out[r] = 0.0
            continue
        cell = np.empty(3, np.int64)
        step = np.empty(3, np.int64)
        tmax = np.empty(3)
        tdel = np.empty(3)
        dims = (nx, ny, nz)
        for a in range(3):
            pa = o[r, a] + (t + 1e-12 * (tend - t)) * d[r, a]
            c = int(np.floor((pa - lo[a]) / h[a]))
            cell[a] = min(max(c, 0), dims[a] - 1)
            if d[r, a] > 0:
                step[a] = 1
                tmax[a] = (lo[a] + (cell[a] + 1) * h[a] - o[r, a]) / d[r, a]
                tdel[a] = h[a] / d[r, a]
            elif d[r, a] < 0:
                step[a] = -1
                tmax[a] = (lo[a] + cell[a] * h[a] - o[r, a]) / d[r, a]
                tdel[a] = -h[a] / d[r, a]
            else:
                step[a] = 0
                tmax[a] = np.inf
                tdel[a] = np.inf
        acc = 0.0
        while True:
            ax = 0
            if tmax[1] < tmax[ax]:
                ax = 1
            if tmax[2] < tmax[ax]:
                ax = 2
            te = min(tmax[ax], tend)
            acc += q[k, cell[0], cell[1], cell[2]] * _seg(t, te)  # noqa: F821
            t = te
            cell[ax] += step[ax]
            tmax[ax] += tdel[ax]
            if t >= tend or cell[ax] < 0 or cell[ax] >= dims[ax]:
                break
        out[r] = acc


_KERNEL = None


def _numba_kernel():
    global _KERNEL
    if _KERNEL is None:
        import numba
        # a module-level body with its callees bound as globals: the same cached kernel in every process
        # (flamespec.backend.with_globals)
        _KERNEL = numba.njit(parallel=True, cache=True)(
            with_globals(_pdf_kernel, {"_prange": numba.prange, "_seg": numba.njit(inline="always")(segment_t2)}))
    return _KERNEL


def direction_pdf(points, directions, grid, density, backend: str = "auto", rows=None) -> np.ndarray:
    """``p(w) = int_0^inf q(x + t w) t^2 dt`` [sr^-1] for rays from ``points`` along unit ``directions``.

    Parameters
    ----------
    points, directions : ndarray (N, 3)
    grid : GridSpec of the voxels
    density : ndarray (nx, ny, nz), or (K, nx, ny, nz) with ``rows``
        The sampling density q per voxel [m^-3] (K densities: ray r uses ``density[rows[r]]``).
    backend : {"auto", "numba", "numpy"}
    rows : ndarray (N,) int, optional
        The density of each ray (with a 4-D ``density``).
    """
    o = np.ascontiguousarray(points, dtype=np.float64).reshape(-1, 3)
    d = np.ascontiguousarray(directions, dtype=np.float64).reshape(-1, 3)
    lo, hi = np.asarray(grid.bounds_min, dtype=float), np.asarray(grid.bounds_max, dtype=float)
    h = np.asarray(grid.spacing, dtype=float)
    q = np.ascontiguousarray(density, dtype=np.float64)
    if q.ndim == 3:
        q = q[None]
    rows = np.zeros(o.shape[0], dtype=np.int64) if rows is None else np.ascontiguousarray(rows, dtype=np.int64)
    t0, t1 = ray_box_span(o, d, lo, hi, backend=backend)
    if backend != "numpy":
        try:
            kernel = _numba_kernel()
        except ImportError:
            kernel = None
        if kernel is not None:
            out = np.empty(o.shape[0])
            kernel(o, d, lo, h, q.shape[1], q.shape[2], q.shape[3], q, t0, t1, rows, out)
            return out
    return _numpy_pdf(o, d, lo, h, q.shape[1:], q, t0, t1, rows)
