"""Fast ray-marcher: the reference scheme of :mod:`flamespec.transport.march_numpy`, compiled with numba.

Same inputs, same segments (:func:`flamespec.transport.rte.segment_end`), same midpoint sampling and the same
formulas: the one traversal (:mod:`flamespec.transport.walk_numba`, the compiled form of
:func:`flamespec.transport.walk.walk`) built by the kernel factory (:mod:`flamespec.transport.kernels`) from the
very function objects of :mod:`~flamespec.transport.rte`, :mod:`~flamespec.transport.interp`,
:mod:`~flamespec.transport.grid`, :mod:`~flamespec.transport.verlet` and :mod:`~flamespec.transport.majorant`
(one copy of each formula serves both back ends).  This module only prepares inputs and picks the kernel.
Parallel over blocks of rays: the serial ``nogil`` kernel in threads (:func:`run_walk`; no parfor variant).

Speed without changing the scheme (same segments, same midpoints; agreement with numpy to ~1e-15 relative):
an O(1) table index for temperature grids uniform in T or 1/T (:func:`flamespec.transport.interp.table_grid_map`,
verified against the nodes, so the interval is that of ``searchsorted``); temperature and weights packed per
voxel (:attr:`flamespec.transport.medium.Medium.packed_fields`) and the 8 corners re-read only when a sample
changes cell; three channels (XYZ) kept in registers; from ``VECTOR_MIN_CHANNELS`` channels on, the channel
loop is SIMD-vectorised with a libm-free ``exp`` whose polynomial also gives phi
(:func:`flamespec.transport.fastexp.exp_phi_fast`, a few ulp; the last absorber's coefficients and the update in
one loop), the table fraction is a multiplication by the interval's precomputed inverse width
(:func:`flamespec.transport.interp.table_inverse_spacing`), the phi series is evaluated in Estrin's scheme
and ``fastmath={"contract", "arcp"}`` (FMA and multiplication by reciprocals only); error_model="numpy" (no zero-division checks, which
block vectorisation; no division by zero occurs); two-level empty-space skipping (blocks of ``COARSEN^3``
majorant blocks first); rays visited in the order of their entry voxel
(:func:`flamespec.transport.ray_order.locality_order`: the fields' cache lines reused by neighbours) in blocks
of ``RAY_BLOCK`` handed to threads dynamically; from ``VECTOR_MIN_CHANNELS`` channels on, a sample thin in every
channel (a per-node kappa bound, :attr:`flamespec.transport.medium.MediumTables.kappa_node_max`) takes the
exponential-free series update with the node weights times the segment length formed once; in the
three-channel path, thin segments (``tau < TAU_SERIES``) take ``exp(-tau) = 1 - tau phi(tau)`` from the phi
series instead of calling libm (:func:`flamespec.transport.rte.segment_update_thin`; within ~1 ulp; 512^2
pool-fire XYZ march 2.43 -> 1.94 s on a 2-core machine, where nearly every soot segment is thin); the parallel
straight walks take their samples 8 at a time (:mod:`flamespec.transport.walk_batch`: cell, T, table interval,
weights and in XYZ the coefficients and phi series in vectorised lane loops; pool fire 512^2, XYZ 69.5 -> 45.1
and 80 bins 144.9 -> 108.0 core-ns per sample), and from ``VECTOR_MIN_CHANNELS`` channels on a sample whose
optical-depth bound is below :data:`flamespec.transport.rte.TAU_SHORT` takes the 4-term phi series (exact to
rounding there).

Agreement with the numpy reference (which keeps ``numpy.exp``): per segment the kernels differ from
:func:`flamespec.transport.rte.segment_update` by a few ulp -- the libm-free exponential (< 1e-15 relative,
``tests/transport/test_backends.py``), FMA contraction in the channel loop, the thin-segment identity (~1 ulp) --
so whole rays agree to ~1e-15 relative (tested to 1e-6, the brief's bound).

Two accelerations, each with a stated bound on what it changes:

Early ray termination (``t_min_transmittance``, default 1e-6)
    A ray stops once ``max_c T_acc,c < t_min``.  The radiance the rest of the ray would have added is
    ``T_acc,c * L_rest,c`` with ``L_rest,c <= max(S_c, background_c)``, ``S_c`` bounded by
    :func:`flamespec.transport.medium.source_function_bound` (``B(T_max)`` in LTE).  So per channel

        |L_ref,c - L_fast,c| = T_stop,c |L_rest,c - background_c| <= t_min * max(S_bound_c, background_c).

Empty-space skipping (``skip_empty=True``)
    Uses the :class:`~flamespec.transport.medium.Majorant` grid (built on the fly when the medium has none).
    Runs of segments whose midpoints lie in a block with ``kappa_max <= skip_kappa_eps`` and
    ``emission_max <= skip_emission_eps`` are skipped.  With the default thresholds 0 only blocks where the
    coefficients are exactly 0 are skipped, and the result is unchanged (bit for bit: such segments add
    ``T * 0`` and multiply by ``exp(0) = 1``).  With thresholds > 0, if ``S`` is the skipped length
    (<= the ray's chord through the box, ``ell``),

        |L_ref,c - L_fast,c| <= S * (skip_emission_eps + skip_kappa_eps * max(S_bound_c, background_c)),

    the first term from dropped emission, the second from dropped attenuation of what lies behind.
"""

from __future__ import annotations

import threading

import numba
import numpy as np

from flamespec.backend import compiled_or_cached
from flamespec.errors import ValidationError
from flamespec.transport.interrupt import deferred_interrupt
from flamespec.transport.majorant import COARSEN, build_majorant, coarsen_max
from flamespec.transport.march_numpy import prepare_march, resolve_background
from flamespec.transport.medium import Medium, source_function_bound
from flamespec.transport.options import DEFAULT_STEP_FRACTION
from flamespec.transport.ray_order import LOCALITY_MIN_RAYS, locality_order
from flamespec.transport.walk_batch import box_kernel
from flamespec.transport.walk_numba import MAX_LANE_ABSORBERS, VECTOR_MIN_CHANNELS, walk_kernel

__all__ = ["march_numba", "ray_box_numba", "march_interval_numba", "DEFAULT_T_MIN", "skip_error_bound", "termination_error_bound",
           "use_parallel", "run_walk", "chunk_rays", "kernels_ready", "medium_arguments", "operation_arguments", "COARSEN", "VECTOR_MIN_CHANNELS"]

#: Default early-termination threshold of the fast back end (see the module docstring for the bound).
DEFAULT_T_MIN = 1e-6
#: Rays per work item of a walk (neighbouring rays share voxels: cache locality).
RAY_BLOCK = 32
#: Rays per kernel call of a thread of a parallel walk (:func:`run_walk`): 32 blocks.
THREAD_RAYS = 32 * RAY_BLOCK
#: Work per kernel call of :func:`run_walk`, in rays of 8 channels (see :func:`chunk_rays`).
CHUNK_WORK = 2 ** 16
#: Below this many rays the interval marcher runs serially (thread start-up costs more than it saves).
PARALLEL_MIN_RAYS = 256


def medium_arguments(medium: Medium) -> tuple:
    """The medium as the kernels read it: ``(lo, 1/h, packed fields, T grid, inverse T spacing, table-grid map (3),
    kappa, emission, per-node kappa maximum over the channels)``."""
    g = medium.grid
    tab = medium.tables
    kind, origin, inv_step = tab.grid_map
    return (g.bounds_min, 1.0 / g.spacing, medium.packed_fields, tab.temperature, tab.inverse_spacing, int(kind),
            float(origin), float(inv_step), tab.kappa, tab.emission, tab.kappa_node_max)


def _no_skip():
    z = np.zeros((1, 1, 1))
    one = np.ones(3)
    return (one, one, one, z, z, z, z, np.ones(3, dtype=np.int64), False, 1, 1, 0.0, 0.0)


def operation_arguments(n_channels, sigma_s=None, weight=None, emission=True, t_min=0.0):
    has_sig = sigma_s is not None
    sig = np.zeros(n_channels) if sigma_s is None else np.ascontiguousarray(sigma_s, dtype=np.float64)
    has_w = has_sig and weight is not None
    W = np.ascontiguousarray(weight, dtype=np.float64)[..., None] if has_w else np.zeros((1, 1, 1, 1))
    return (sig, W, has_sig, has_w, bool(emission), float(t_min))


def chunk_rays(n_channels: int) -> int:
    """Rays per kernel call of :func:`run_walk`: ``CHUNK_WORK / (1 + n_channels / 8)`` (about 0.1-0.3 s of march
    per call on 2 cores, so Ctrl-C is answered within that), a whole number of ``RAY_BLOCK`` blocks."""
    n = int(CHUNK_WORK / (1.0 + n_channels / 8.0))
    return max(RAY_BLOCK, n - n % RAY_BLOCK)


def run_walk(stepper: str, o, d, t0, t1, u, ds, bg, med, step, op, n_extra: int, *, parallel: bool,
             xyz: bool, kernels=None, chunk: int | None = None, keep_transmittance: bool = True,
             batched: bool | None = None, order=None):
    """Run the compiled walk (:func:`flamespec.transport.walk_numba.walk_kernel`) on prepared arrays.

    The rays go to the kernel in chunks of ``chunk`` rays (default :func:`chunk_rays`); between chunks a Ctrl-C
    is raised as ``KeyboardInterrupt`` (:class:`flamespec.transport.interrupt.deferred_interrupt`).  Each ray is
    marched alone, so the result does not depend on the chunking (bit for bit).

    From :data:`flamespec.transport.ray_order.LOCALITY_MIN_RAYS` rays on, the kernel visits them in the order of
    :func:`flamespec.transport.ray_order.locality_order` (neighbours in the fields' memory order: fewer cache
    misses), writing each ray's result at its own index -- again bit for bit the result of the given order.

    Returns ``(radiance, transmittance, extra)``: (N, nC), (N, nC) and (N, n_extra) (the stepper's record:
    skipped length, or exit point and direction).  ``keep_transmittance=False``: a batched walk allocates no
    transmittance (it returns 0 rows): fresh memory costs ~2.5-14 ms of system time per MB on this VM (first
    touch of 168 MB in a new process: 2.3 s of system time at load 2.4), and 80 channels x 512^2 rays is 168 MB.
    ``order``: the rays' visiting order when the caller has it (:func:`ray_box_numba`)."""
    n = o.shape[0]
    nC = med[8].shape[2]
    # samples in vectorised batches (walk_batch): parallel straight walks in XYZ, and with channels without
    # extra extinction and with at most MAX_LANE_ABSORBERS absorbers; the serial walks (the path tracer's
    # small batches) keep the generic kernel, so a cold start compiles no extra kernel (batched=None; the bent
    # march passes its own choice: batched in serial and parallel walks alike, refractive_numba)
    if batched is None:
        batched = parallel
    batched = batched and (xyz or (not op[2] and med[2].shape[3] - 1 <= MAX_LANE_ABSORBERS))
    out_L = np.empty((n, nC))
    out_T = np.empty((n if keep_transmittance or not batched else 0, nC))
    out_x = np.zeros((n, n_extra))
    if n:
        # one compiled kernel for serial and parallel walks: a parallel walk runs it (nogil) in threads
        kern = walk_kernel(stepper, "xyz" if xyz else "channels", False, kernels, batched=batched)
        rays = [np.ascontiguousarray(a, dtype=np.float64) for a in (o, d, t0, t1, u)]
        bg = np.ascontiguousarray(bg, dtype=np.float64)
        size = chunk_rays(nC) if chunk is None else max(1, int(chunk))
        if order is not None:
            order = np.ascontiguousarray(order, dtype=np.int64)
        elif n >= LOCALITY_MIN_RAYS:
            order = locality_order(rays[0], rays[1], rays[2], rays[3], med[0], med[1], med[2].shape[:3])
        else:
            order = np.arange(n, dtype=np.int64)
        with deferred_interrupt() as stop:
            if parallel:
                _walk_threads(kern, (*rays, float(ds), bg, med, step, op, RAY_BLOCK), order, (out_L, out_T, out_x),
                              stop)
            else:
                for s in range(0, n, size):
                    kern(*rays, float(ds), bg, med, step, op, RAY_BLOCK, order[s:s + size], out_L, out_T, out_x)
                    stop.check()
    return out_L, out_T, out_x


def _walk_threads(kern, head, order, tail, stop):
    """``kern(*head, order[s : s + share], *tail)`` for consecutive shares of ``order`` (``THREAD_RAYS``, fewer for
    small walks: at least 4 shares per thread), handed out in turn
    to ``numba.get_num_threads()`` threads (dynamic load balance; the kernel is ``nogil``).  One kernel serves the
    serial and the parallel walks, so a cold start compiles no parallel (parfor) variant: numba re-optimises a
    parfor kernel's callees in its own module (measured: 7.7 -> 5.9 s CPU for the XYZ straight kernel, march time
    unchanged).  After a SIGINT (``stop``) no thread takes another share; it is raised here."""
    lock = threading.Lock()
    nxt = [0]
    errors = []
    n = order.shape[0]
    n_threads = max(1, numba.get_num_threads())
    share = max(RAY_BLOCK, min(THREAD_RAYS, n // (4 * n_threads) // RAY_BLOCK * RAY_BLOCK))   # >= 4 per thread

    def work():
        try:
            while not stop.pending:
                with lock:
                    s = nxt[0]
                    nxt[0] = s + share
                if s >= n:
                    return
                kern(*head, order[s:s + share], *tail)
        except BaseException as e:  # noqa: BLE001 -- re-raised in the caller's thread
            errors.append(e)

    threads = [threading.Thread(target=work, daemon=True) for _ in range(n_threads)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    if errors:
        raise errors[0]
    stop.check()


def kernels_ready(n_channels: int) -> bool:
    """Whether the straight-march kernel for ``n_channels`` channels is compiled in this process or waits in
    numba's disk cache with a current source stamp (then a first render loads it in about a second instead of
    compiling it, ~20 s on an idle 2-core machine).  A heuristic for the "compiling kernels, once" notice: it
    looks at numba's cache index, not at the exact argument types."""
    return compiled_or_cached(walk_kernel("straight", "xyz" if n_channels == 3 else "channels", False))


def ray_box_numba(grid, o, d, kernels=None):
    """``grid.ray_box(o, d)`` (:func:`flamespec.transport.grid.ray_box_intersection`) by the compiled
    :func:`flamespec.transport.walk_batch.box_kernel`: the same entry and exit parameters; with the rays' order of
    :func:`flamespec.transport.ray_order.locality_order` (the same permutation; None below ``LOCALITY_MIN_RAYS``
    rays, where the walk keeps the given order).  Returns ``(t_near, t_far, order)``."""
    o = np.ascontiguousarray(o, dtype=np.float64)
    d = np.ascontiguousarray(d, dtype=np.float64)
    n = o.shape[0]
    t0 = np.empty(n)
    t1 = np.empty(n)
    key = np.empty(n, dtype=np.int64)
    box_kernel(kernels)(o, d, np.ascontiguousarray(grid.bounds_min, dtype=np.float64),
                        np.ascontiguousarray(grid.bounds_max, dtype=np.float64),
                        np.ascontiguousarray(1.0 / grid.spacing, dtype=np.float64), np.asarray(grid.shape, dtype=np.int64),
                        t0, t1, key)
    order = np.argsort(key, kind="stable").astype(np.int64) if n >= LOCALITY_MIN_RAYS else None
    return t0, t1, order


def march_numba(medium: Medium, origins, directions, *, step_fraction: float = DEFAULT_STEP_FRACTION,
                jitter: bool = True, seed=0, offsets=None, background=None, t_min_transmittance: float = DEFAULT_T_MIN,
                return_transmittance: bool = False, skip_empty: bool = True, skip_kappa_eps: float = 0.0,
                skip_emission_eps: float = 0.0, majorant_block: int = 8, return_skipped: bool = False, kernels=None):
    """March rays through a medium with numba (fast back end).

    Parameters are those of :func:`flamespec.transport.march_numpy.march_numpy`, plus:

    t_min_transmittance : float
        Early-termination threshold (default ``DEFAULT_T_MIN = 1e-6``; 0 = off); error bound in the module
        docstring and :func:`termination_error_bound`.
    skip_empty : bool
        Empty-space skipping with the medium's majorant (built with ``majorant_block`` when absent).
    skip_kappa_eps : float
        Blocks with total-kappa bound <= this [m^-1] may be skipped (default 0: exactly empty only).
    skip_emission_eps : float
        ... and emission bound <= this [radiance m^-1] (default 0).
    return_skipped : bool
        Also return the skipped path length per ray [m] (for the error bound :func:`skip_error_bound`).
    kernels : flamespec.transport.kernels.Factory, optional
        Build the kernels with this factory (tests of the one-copy rule); default the cached one.

    Returns
    -------
    radiance : ndarray, shape (N, nC)
    transmittance : ndarray, shape (N, nC)
        When ``return_transmittance``.
    skipped : ndarray, shape (N,)
        When ``return_skipped``: path length skipped [m].

    References
    ----------
    Pegoraro, V., Parker, S. G. (2006). Physically-Based Realistic Fire Rendering, P&P eqs. 1-3.
    """
    o, d, ds, u, bg = prepare_march(medium, origins, directions, step_fraction, jitter, seed, offsets, background)
    t_min = float(t_min_transmittance)
    keps = float(skip_kappa_eps)
    jeps = float(skip_emission_eps)
    if not (t_min >= 0 and keps >= 0 and jeps >= 0):
        raise ValidationError("t_min_transmittance and skip thresholds must be >= 0")
    g = medium.grid
    t0, t1, order = ray_box_numba(g, o, d, kernels)
    if skip_empty:
        maj = medium.majorant if medium.majorant is not None else build_majorant(medium, majorant_block)
        kmaj = np.ascontiguousarray(maj.kappa_max)
        emaj = np.ascontiguousarray(maj.emission_max)
        block = int(maj.block)
        inv_h = 1.0 / g.spacing
        step = (g.spacing, inv_h / block, inv_h / (block * COARSEN), kmaj, emaj, coarsen_max(kmaj, COARSEN),
                coarsen_max(emaj, COARSEN), np.asarray(g.shape, dtype=np.int64), True, block, block * COARSEN, keps, jeps)
    else:
        step = _no_skip()
    op = operation_arguments(medium.n_channels, t_min=t_min)
    out_L, out_T, out_s = run_walk("straight", o, d, t0, t1, u, ds, bg, medium_arguments(medium), step, op, 1,
                                   parallel=True, xyz=medium.n_channels == 3, kernels=kernels,
                                   keep_transmittance=return_transmittance, order=order)
    result = [out_L]
    if return_transmittance:
        result.append(out_T)
    if return_skipped:
        result.append(out_s[:, 0])
    return result[0] if len(result) == 1 else tuple(result)


def termination_error_bound(medium: Medium, t_min_transmittance: float, background=None) -> np.ndarray:
    """Per-channel bound on the radiance omitted by early termination [radiance units]:
    ``t_min * max(source_function_bound, background)``."""
    bg = resolve_background(background, medium.n_channels)
    return float(t_min_transmittance) * np.maximum(source_function_bound(medium.tables), bg)


def skip_error_bound(medium: Medium, skipped_length, skip_kappa_eps: float, skip_emission_eps: float,
                     background=None) -> np.ndarray:
    """Per-ray, per-channel bound on the change from skipping near-empty blocks [radiance units]:
    ``S * (eps_j + eps_kappa * max(source_function_bound, background))``, ``S`` the skipped length [m]."""
    bg = resolve_background(background, medium.n_channels)
    lmax = np.maximum(source_function_bound(medium.tables), bg)
    s = np.asarray(skipped_length, dtype=np.float64)[:, None]
    return s * (float(skip_emission_eps) + float(skip_kappa_eps) * lmax[None, :])


# ----------------------------------------------------------------------------------------------------------
# interval marcher (shadow rays, bounce rays, rays cut by a surface): the scheme of march_numpy.march_segments
# ----------------------------------------------------------------------------------------------------------
def use_parallel(n_rays: int, parallel=None) -> bool:
    """Whether to run a kernel over ``n_rays`` rays in parallel: ``parallel`` if given, else only from the main
    thread (worker threads of a pool already share the cores) and for at least ``PARALLEL_MIN_RAYS`` rays."""
    if parallel is not None:
        return bool(parallel)
    return n_rays >= PARALLEL_MIN_RAYS and threading.current_thread() is threading.main_thread()


def march_interval_numba(medium: Medium, o, d, t_start=0.0, t_end=np.inf, *, ds: float, offsets=None,
                         emission: bool = True, t_min_transmittance: float = 0.0, sigma_s=None, weight=None,
                         parallel=None, kernels=None):
    """March rays over ``[t_start, t_end]`` clipped to the box with numba: the scheme of
    :func:`flamespec.transport.march_numpy.march_segments` (as called by :func:`flamespec.transport.scatter.march_interval`).

    Same segments (a first partial step ``u ds`` from the clipped start, full steps, the last one cut at the
    end; :func:`flamespec.transport.rte.segment_end`), coefficients at the midpoints, the update of P&P eq. 3
    (:func:`flamespec.transport.rte.segment_update`, compiled from the same function).  No early termination
    beyond ``t_min_transmittance`` and no empty-space skipping, so the results equal the numpy reference to
    rounding (~1e-15 relative; from ``VECTOR_MIN_CHANNELS`` channels on the channel loop uses the vectorised
    exponential of the straight marcher, a few ulp).

    Parameters
    ----------
    medium : Medium
    o, d : array_like, shape (N, 3)
        Ray origins [m] and unit directions.
    t_start, t_end : float or array_like, shape (N,)
        Interval of the ray parameter [m] (intersected with the box).
    ds : float
        Step [m].
    offsets : array_like, shape (N,), optional
        Jitter offsets in [0, 1) (zeros when None).
    emission : bool
        Add the medium's emission (False: transmittance only, radiance 0).
    t_min_transmittance : float
        Stop a ray once every channel's transmittance is below this (0 = never).
    sigma_s : array_like, shape (nC,) or scalar, optional
        Extra extinction [m^-1] per channel (scattering), added to kappa in the attenuation only.
    weight : array_like, shape (nx, ny, nz), optional
        Dimensionless field on the medium's grid multiplying ``sigma_s`` (trilinear); None = 1.
    parallel : bool, optional
        Run over rays in parallel; None = :func:`use_parallel` decides.
    kernels : flamespec.transport.kernels.Factory, optional
        Build the kernels with this factory; default the cached one.

    Returns
    -------
    radiance, transmittance : ndarray, shape (N, nC)

    References
    ----------
    Pegoraro & Parker (2006), P&P eq. 3.
    """
    o = np.ascontiguousarray(o, dtype=np.float64).reshape(-1, 3)
    d = np.ascontiguousarray(d, dtype=np.float64).reshape(-1, 3)
    n = o.shape[0]
    nC = medium.n_channels
    u = np.zeros(n) if offsets is None else np.ascontiguousarray(offsets, dtype=np.float64).reshape(-1)
    g = medium.grid
    tb0, tb1 = g.ray_box(o, d)
    t0 = np.maximum(tb0, np.broadcast_to(np.asarray(t_start, dtype=np.float64), (n,)))
    t1 = np.minimum(tb1, np.broadcast_to(np.asarray(t_end, dtype=np.float64), (n,)))
    sig = None
    if sigma_s is not None:
        sig = np.ascontiguousarray(np.broadcast_to(np.asarray(sigma_s, dtype=np.float64).reshape(-1), (nC,)))
    if sig is not None and weight is not None and np.shape(weight) != g.shape:
        raise ValidationError(f"scattering weight has shape {np.shape(weight)}, grid is {g.shape}")
    op = operation_arguments(nC, sig, weight if sig is not None else None, emission, t_min_transmittance)
    out_L, out_T, _ = run_walk("straight", o, d, t0, t1, u, ds, np.zeros(nC), medium_arguments(medium), _no_skip(),
                               op, 1, parallel=use_parallel(n, parallel), xyz=nC == 3 and sig is None and emission,
                               kernels=kernels)
    return out_L, out_T
