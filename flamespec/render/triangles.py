"""Ray-triangle intersection: the Moller & Trumbore (1997) test, written once, run by two back ends.

:func:`moller_trumbore` is the formula for one ray and one triangle, in plain arithmetic on scalars (or on numpy
arrays of rays against one triangle).  The numpy back end applies it to all rays at once, looping over the
triangles; the numba back end compiles the *same function* (``numba.njit(inline="always")``) into a kernel that
loops over rays and triangles (``nogil``, so tiles can run in threads).  One epsilon, :data:`EPS_DET`, decides
when a ray is parallel to a triangle in both.  Brute force: meant for the small procedural meshes of the
showcase scenes (up to a few thousand triangles).

References
----------
Moller, T., Trumbore, B. (1997). Fast, minimum storage ray/triangle intersection. J. Graphics Tools 2(1), 21-28.
"""

from __future__ import annotations

import numpy as np

from flamespec.backend import DEFAULT_BACKEND, resolve_backend, with_globals
from flamespec.errors import MissingDependencyError

__all__ = ["EPS_DET", "moller_trumbore", "intersect_triangles"]

#: |det| at or below which a ray counts as parallel to the triangle's plane (no hit); det = (d x e2) . e1 is
#: in the units of |d| |e1| |e2| [m^2 for unit directions].
EPS_DET = 1e-14


def moller_trumbore(ox, oy, oz, dx, dy, dz, v0x, v0y, v0z, e1x, e1y, e1z, e2x, e2y, e2z):
    """Moller-Trumbore test of the ray ``o + t d`` against the triangle ``v0 + u e1 + v e2``.

    Branch-free, so that the same code runs on floats (the numba kernel) and on numpy arrays of rays (the numpy
    back end).

    Returns
    -------
    t, u, v : ray parameter and barycentric coordinates of the intersection with the triangle's plane
    hit : whether the ray hits the triangle in front of its origin: |det| > :data:`EPS_DET`, u >= 0, v >= 0,
        u + v <= 1 and t > 0
    """
    px = dy * e2z - dz * e2y                      # p = d x e2
    py = dz * e2x - dx * e2z
    pz = dx * e2y - dy * e2x
    det = px * e1x + py * e1y + pz * e1z
    ok = abs(det) > EPS_DET
    inv = 1.0 / (det + (1.0 - ok))                # det where ok, else det + 1 (never 0): no division by zero
    sx = ox - v0x                                 # s = o - v0
    sy = oy - v0y
    sz = oz - v0z
    u = (sx * px + sy * py + sz * pz) * inv
    qx = sy * e1z - sz * e1y                      # q = s x e1
    qy = sz * e1x - sx * e1z
    qz = sx * e1y - sy * e1x
    v = (dx * qx + dy * qy + dz * qz) * inv
    t = (e2x * qx + e2y * qy + e2z * qz) * inv
    hit = ok & (u >= 0.0) & (v >= 0.0) & (u + v <= 1.0) & (t > 0.0)
    return t, u, v, hit


def _intersect_numpy(o, d, v0, e1, e2, t_max):
    """The numpy back end: all rays against one triangle at a time."""
    n = o.shape[0]
    t_best = np.array(t_max, dtype=np.float64, copy=True)
    tri = np.full(n, -1, dtype=np.int64)
    bu = np.zeros(n)
    bv = np.zeros(n)
    ray = (o[:, 0], o[:, 1], o[:, 2], d[:, 0], d[:, 1], d[:, 2])
    for f in range(v0.shape[0]):
        t, u, v, hit = moller_trumbore(*ray, *v0[f], *e1[f], *e2[f])
        hit &= t < t_best
        t_best = np.where(hit, t, t_best)
        tri = np.where(hit, f, tri)
        bu = np.where(hit, u, bu)
        bv = np.where(hit, v, bv)
    return t_best, tri, bu, bv


def _kernel(o, d, v0, e1, e2, t_max, t_out, tri_out, u_out, v_out):  # pragma: no cover - compiled
    """Nearest hit of each ray over all triangles (the numba back end; ``_mt`` is :func:`moller_trumbore`
    compiled inline).  Triangles as (3, F) arrays: the loop over f reads contiguous memory."""
    for i in range(o.shape[0]):
        best = t_max[i]
        bt = -1
        bu = 0.0
        bv = 0.0
        ox, oy, oz, dx, dy, dz = o[i, 0], o[i, 1], o[i, 2], d[i, 0], d[i, 1], d[i, 2]
        for f in range(v0.shape[1]):
            t, u, v, hit = _mt(ox, oy, oz, dx, dy, dz, v0[0, f], v0[1, f], v0[2, f],  # noqa: F821 (bound)
                               e1[0, f], e1[1, f], e1[2, f], e2[0, f], e2[1, f], e2[2, f])
            if hit and t < best:
                best = t
                bt = f
                bu = u
                bv = v
        t_out[i] = best
        tri_out[i] = bt
        u_out[i] = bu
        v_out[i] = bv


_numba_kernel = None


def _get_numba_kernel():
    """The numba back end, compiled (or loaded from the cache) on first use from :func:`moller_trumbore`
    (:func:`flamespec.backend.with_globals`: the same cached kernel in every process)."""
    global _numba_kernel
    if _numba_kernel is None:
        try:
            import numba  # optional: the numpy back end works without it
        except ImportError as exc:
            raise MissingDependencyError("backend='numba' needs numba: pip install numba") from exc
        # error_model="numpy": the formula never divides by zero, so numba's zero-division checks are only a cost
        _numba_kernel = numba.njit(nogil=True, cache=True, error_model="numpy")(
            with_globals(_kernel, {"_mt": numba.njit(inline="always")(moller_trumbore)}))
    return _numba_kernel


def intersect_triangles(origins, directions, v0, e1, e2, t_max=None, backend: str = DEFAULT_BACKEND):
    """Nearest ray-triangle intersections (Moller-Trumbore), brute force over triangles.

    Parameters
    ----------
    origins, directions : ndarray, shape (N, 3)
        Rays ``o + t d`` [m] (directions need not be unit; t is in their length units).
    v0, e1, e2 : ndarray, shape (F, 3)
        First vertex and the two edges ``v1 - v0``, ``v2 - v0`` of each triangle [m].
    t_max : ndarray, shape (N,), optional
        Only hits with ``0 < t < t_max`` count (default inf).
    backend : {"auto", "numba", "numpy"}
        :mod:`flamespec.backend`: "numpy" is the reference, "numba" the compiled kernel of the same formula
        (:func:`moller_trumbore`), "auto" numba when importable.

    Returns
    -------
    t : ndarray (N,)
        Hit parameter (``t_max`` / inf for misses).
    tri : ndarray (N,) int
        Triangle index, -1 for misses; of two hits at the same t the lower index wins.
    u, v : ndarray (N,)
        Barycentric coordinates of the hit (point = (1-u-v) v0 + u v1 + v v2).

    References
    ----------
    Moller, T., Trumbore, B. (1997). Fast, minimum storage ray/triangle intersection. J. Graphics Tools 2(1),
    21-28.
    """
    which = resolve_backend(backend)
    o = np.ascontiguousarray(origins, dtype=np.float64).reshape(-1, 3)
    d = np.ascontiguousarray(directions, dtype=np.float64).reshape(-1, 3)
    v0 = np.ascontiguousarray(v0, dtype=np.float64).reshape(-1, 3)
    e1 = np.ascontiguousarray(e1, dtype=np.float64).reshape(-1, 3)
    e2 = np.ascontiguousarray(e2, dtype=np.float64).reshape(-1, 3)
    n = o.shape[0]
    tm = np.full(n, np.inf) if t_max is None else np.ascontiguousarray(
        np.broadcast_to(np.asarray(t_max, dtype=np.float64), (n,)))
    if v0.shape[0] == 0 or n == 0:
        return tm.copy(), np.full(n, -1, dtype=np.int64), np.zeros(n), np.zeros(n)
    if which == "numpy":
        return _intersect_numpy(o, d, v0, e1, e2, tm)
    kernel = _get_numba_kernel()
    t = np.empty(n)
    tri = np.empty(n, dtype=np.int64)
    u = np.empty(n)
    v = np.empty(n)
    kernel(o, d, np.ascontiguousarray(v0.T), np.ascontiguousarray(e1.T), np.ascontiguousarray(e2.T), tm, t, tri, u, v)
    return t, tri, u, v
