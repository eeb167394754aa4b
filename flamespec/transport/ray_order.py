"""The order in which the numba walk visits rays: neighbours in the grid's memory order, for cache reuse.

Each ray is marched alone (:mod:`flamespec.transport.walk_numba`), so the order changes no result (bit for bit);
it decides how often the 8 interpolation corners of a sample are still in the core's caches.  The fields are
stored with the last grid axis contiguous (``F[i, j, k, q]``), so rays whose entry voxels share ``i`` and ``j``
and follow each other in ``k`` read the same cache lines along their way.  :func:`locality_order` sorts the rays
by the linear index of their entry voxel (stable); the walk hands blocks of neighbours in that order to the
threads.  For the pool fire seen from the side (rays along y, image rows along x) this turns the image's
horizontal 32-ray strips into strips two to three pixels wide along the image's vertical (grid z): 512^2-ray XYZ
march 2.7 -> 2.05 s CPU on one thread (same process, load ~5; benchmarks/results/march.md).  Sorting costs
about 20 ms per 262144 rays, so small batches keep their given order (:data:`LOCALITY_MIN_RAYS`).

With more than one thread, the parallel walk hands consecutive shares of 32 blocks of that order to the threads in
turn (:func:`flamespec.transport.march_numba.run_walk`); the 2-thread march then scales (pool fire 512^2 XYZ on
the idle machine: 0.684 s wall for 1.303 s CPU, benchmarks/results/march.md, session 3), so the blocks are no
longer dealt out of far-apart segments as they were for numba's prange (``interleave_blocks``, removed).
"""

from __future__ import annotations

import numpy as np

__all__ = ["locality_order", "LOCALITY_MIN_RAYS"]

#: Below this many rays the walk keeps the given order (sorting would cost more than the cache reuse saves).
LOCALITY_MIN_RAYS = 4096


def locality_order(o, d, t0, t1, lo, inv_h, shape) -> np.ndarray:
    """Ray indices sorted by the linear index ``(i n_y + j) n_z + k`` of each ray's entry voxel.

    Parameters
    ----------
    o, d : ndarray, shape (N, 3)
        Ray origins [m] and directions.
    t0, t1 : ndarray, shape (N,)
        Ray parameters of box entry and exit [m]; rays with ``t1 <= t0`` miss the box and come first.
    lo : ndarray, shape (3,)
        Box lower corner [m].
    inv_h : ndarray, shape (3,)
        Inverse voxel spacing [m^-1].
    shape : tuple of 3 int
        Grid shape (nx, ny, nz).

    Returns
    -------
    ndarray of int64, shape (N,)
        A permutation of ``range(N)`` (stable: rays of one entry voxel keep their given order).
    """
    hit = t1 > t0
    t = np.where(hit, t0, 0.0)
    n = np.asarray(shape, dtype=np.int64)
    p = (o + t[:, None] * d - lo) * inv_h
    ijk = np.clip(np.nan_to_num(p, nan=0.0, posinf=0.0, neginf=0.0), 0, n - 1).astype(np.int64)
    key = (ijk[:, 0] * n[1] + ijk[:, 1]) * n[2] + ijk[:, 2]
    key = np.where(hit, key, -1)
    return np.argsort(key, kind="stable").astype(np.int64)
