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

With more than one thread, blocks that are neighbours in that order must not run at the same time: two cores
marching adjacent strips share the cache lines of the fields and of the output rows, and the sorted order alone
cost the 2-thread march its scaling (pool fire 512^2 XYZ, idle machine: 1.65 s unsorted, 2.22 s sorted, 2.27 s on
one thread).  :func:`interleave_blocks` deals the sorted blocks out of ``ways`` far-apart segments in turn, so the
threads (which take the next block dynamically) work in different parts of the volume: 1.38 s.
"""

from __future__ import annotations

import numpy as np

__all__ = ["locality_order", "interleave_blocks", "LOCALITY_MIN_RAYS"]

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


def interleave_blocks(order: np.ndarray, block: int, ways: int) -> np.ndarray:
    """``order`` cut into blocks of ``block`` rays, split into ``ways`` consecutive segments of blocks, and dealt
    out one block of each segment in turn (segment 0 block 0, segment 1 block 0, ..., segment 0 block 1, ...).

    Each block keeps its rays (and their locality); blocks handed out at the same time to ``ways`` threads lie
    ``1 / ways`` of the order apart.  ``ways <= 1`` returns ``order`` itself.

    Parameters
    ----------
    order : ndarray of int64, shape (N,)
    block : int, rays per block (the walk's work item)
    ways : int, number of segments (the number of threads)

    Returns
    -------
    ndarray of int64, shape (N,), a permutation of ``order``
    """
    n_full = order.size // block          # a last partial block stays last, so every work item stays whole
    if ways <= 1 or n_full < 2 * ways:
        return order
    per = -(-n_full // ways)
    idx = np.arange(per * ways).reshape(ways, per).T.ravel()      # segment-major -> dealt round-robin
    idx = idx[idx < n_full]
    dealt = order[:n_full * block].reshape(n_full, block)[idx].ravel()
    return np.ascontiguousarray(np.concatenate([dealt, order[n_full * block:]]), dtype=np.int64)
