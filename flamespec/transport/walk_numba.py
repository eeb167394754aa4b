"""The one traversal of the numba back end: :func:`flamespec.transport.walk.walk`, ray by ray, compiled.

:func:`_walk` is written once.  For each ray it asks a *stepper* for the next segment (``_step_next``: its
midpoint and length, and whether another follows) and hands it to a *per-segment operation* (``_op_segment``:
the coefficients at the midpoint and the RTE update of P&P eq. 3), as pbrt-v4's ``SampleT_maj`` hands majorant
segments to a callback (Pharr, Jakob & Humphreys, PBR 4th ed., section 14.2.2).  The kernel factory
(:mod:`flamespec.transport.kernels`) binds the names ``_step_*`` and ``_op_*`` and compiles:

steppers
    ``straight`` -- the segments of :func:`~flamespec.transport.rte.segment_end` over ``[t0, t1]`` (straight,
    shadow/interval and scattering rays), with optional two-level empty-space skipping
    (:mod:`flamespec.transport.majorant`); ``bent`` -- velocity-Verlet chords (:mod:`flamespec.transport.verlet`)
    cut at the box by the slab test (:func:`flamespec.transport.grid.slab_axis`), each sampled at
    ``chord_samples`` pieces (:mod:`flamespec.transport.walk_bent`).
operations
    ``xyz`` -- three channels in registers, :func:`~flamespec.transport.rte.segment_update_thin`; with the
    ``straight`` stepper the block walk is :func:`flamespec.transport.walk_batch.walk_xyz_block` (the same
    walk with the samples taken 8 at a time in vectorised loops);
    ``channels`` -- any number of channels, extra extinction, transmittance only; from
    ``VECTOR_MIN_CHANNELS`` channels on the channel loop is SIMD-vectorised with ``exp_neg`` bound to
    :func:`~flamespec.transport.fastexp.exp_neg_fast`.

Nothing here computes physics itself: every formula is a call of a shared function (the AST test
``tests/transport/test_one_copy.py`` checks that these bodies hold no division, no power, no ``exp``/``sqrt``
and no float constant other than 0 and 1).  The medium sample re-reads the 8 corners of the packed fields
only when a sample changes cell.
"""

from __future__ import annotations

import numpy as np
from numba import prange

from flamespec.transport.fastexp import FASTMATH, exp_phi_fast
from flamespec.transport.interp import (mix, mix_bound, node_pair, node_sum, node_weights, table_interval, trilinear,
                                       upper_node)
from flamespec.transport.kernels import Spec, default_factory
from flamespec.transport.majorant import skip_test, skip_to
from flamespec.transport.rte import (add_background, is_short, is_thin, segment_update, segment_update_optical,
                                    segment_update_short, segment_update_thin)
from flamespec.transport.walk_batch import (MAX_LANE_ABSORBERS, channel_lanes, straight_fill, straight_sample,
                                          walk_channels_block, walk_xyz_block)
from flamespec.transport.walk_bent import (bent_fill, bent_finish, bent_next, bent_next_batch, bent_start, field_value,
                                          lower_cell)

__all__ = ["STEPPERS", "OPERATIONS", "VECTOR_MIN_CHANNELS", "MAX_LANE_ABSORBERS", "walk_kernel"]

#: From this many channels on, the channel loop uses the vectorisable exponential (no libm call).
VECTOR_MIN_CHANNELS = 8

#: P&P eq. 3 with the libm-free exponential and phi from the same polynomial (vectorisable channel loop).
segment_update_vec = Spec(segment_update, rebind={"exp_phi": exp_phi_fast})
#: The three-channel update, its own function with the channel loop's fastmath flags (FMA, reciprocals).
segment_update_xyz = Spec(segment_update_thin, fastmath=FASTMATH, error_model="numpy")


# ----------------------------------------------------------------------------------------------------------
# the walk
# ----------------------------------------------------------------------------------------------------------
def _unbound(*args):
    """Placeholder of a stepper or operation: :func:`walk_kernel` binds the real one by name."""
    raise NotImplementedError("the walk's stepper and operation are bound by walk_kernel()")


_step_start = _step_next = _step_finish = _op_start = _op_segment = _op_finish = _unbound


def _walk(o, d, t0, t1, u, ds, bg, med, step, op, ray_block, order, out_L, out_T, out_x):
    """March the rays ``order[:]`` (indices into the ray and output arrays): blocks of ``ray_block`` neighbours
    in that order (cache locality, :func:`flamespec.transport.ray_order.locality_order`) per work item."""
    n_blocks = (order.shape[0] + ray_block - 1) // ray_block
    F = med[2]
    n_channels = out_L.shape[1]
    for rb in prange(n_blocks):
        cc, wa, kap, jj, tt = _scratch(F, n_channels)
        # rb is uint64 under prange and int64 in the serial variant: one int64 signature, so the block walk (the
        # costliest compile of a cold start) is compiled once for both
        _walk_block(np.int64(rb), o, d, t0, t1, u, ds, bg, med, step, op, ray_block, order, out_L, out_T, out_x, cc,
                    wa, kap, jj, tt)


def _walk_block(rb, o, d, t0, t1, u, ds, bg, med, step, op, ray_block, order, out_L, out_T, out_x, cc, wa, kap, jj,
                tt):
    """The walk of the rays ``order[rb ray_block : (rb + 1) ray_block]``: the stepper's segments handed to the
    per-segment operation.

    ``cc, wa, kap, jj`` are the thread's scratch arrays (:func:`_scratch`).  ``step`` has 8 arrays,
    3 integers and 2 floats (the stepper names them), ``op`` is ``(sigma_s, weight, has_sigma, has_weight,
    emission, t_min)``.  (Its own function, so the parallel loop around it sees one call: numba's parfor
    analysis never meets the stepper's and operation's tuples; see ``_BLOCK``.)"""
    n_rays = order.shape[0]
    lo, inv_h, F, tg, tdi, tkind, torig, tinv, ktab, etab, kb = med
    s1, s2, s3, s4, s5, s6, s7, s8, s9, s10, s11, s12, s13 = step
    sig, W, has_sig, has_w, emission, t_min = op
    for q in range(rb * ray_block, min((rb + 1) * ray_block, n_rays)):
        r = order[q]
        L = out_L[r]
        Tc = out_T[r]
        acc = _op_start(L, Tc)
        st, active = _step_start(r, o, d, t0, t1, u, ds, lo, inv_h,
                                 s1, s2, s3, s4, s5, s6, s7, s8, s9, s10, s11, s12, s13)
        while active:
            st, found, mx, my, mz, seg, more = _step_next(st, r, o, d, ds, lo, inv_h,
                                                          s1, s2, s3, s4, s5, s6, s7, s8, s9, s10, s11, s12, s13)
            if not found:
                break
            acc, is_open = _op_segment(acc, mx, my, mz, seg, lo, inv_h, F, tg, tdi, tkind, torig, tinv, ktab, etab,
                                       kb, cc, wa, kap, jj, sig, W, has_sig, has_w, emission, t_min, L, Tc)
            active = more and is_open
        _op_finish(acc, L, Tc, bg)
        _step_finish(st, r, out_x)


def _scratch(F, n_channels):
    """Per-thread scratch: the 8 corners of each packed field, the absorber weights, kappa_c, j_c and a ray's
    transmittance (the batched walks' when the caller keeps none, ``out_T`` with 0 rows)."""
    nF = F.shape[3]
    return np.empty((nF, 8)), np.empty(nF - 1), np.empty(n_channels), np.empty(n_channels), np.empty(n_channels)


def _sample(last_cell, cc, wa, px, py, pz, lo, inv_h, F, tg, tdi, tkind, torig, tinv):
    """Temperature, table interval and absorber weights (into ``wa``) at a point
    (:func:`flamespec.transport.medium.coefficients_at`); corners re-read only when the cell changes."""
    nx, ny, nz, nF = F.shape
    i0, j0, k0, fx, fy, fz = lower_cell(px, py, pz, lo, inv_h, nx, ny, nz)
    cell = (i0 * ny + j0) * nz + k0
    if cell != last_cell:
        i1 = upper_node(i0, nx)
        j1 = upper_node(j0, ny)
        k1 = upper_node(k0, nz)
        for q in range(nF):
            cc[q, 0] = F[i0, j0, k0, q]
            cc[q, 1] = F[i1, j0, k0, q]
            cc[q, 2] = F[i0, j1, k0, q]
            cc[q, 3] = F[i1, j1, k0, q]
            cc[q, 4] = F[i0, j0, k1, q]
            cc[q, 5] = F[i1, j0, k1, q]
            cc[q, 6] = F[i0, j1, k1, q]
            cc[q, 7] = F[i1, j1, k1, q]
    T = trilinear(cc[0, 0], cc[0, 1], cc[0, 2], cc[0, 3], cc[0, 4], cc[0, 5], cc[0, 6], cc[0, 7], fx, fy, fz)
    it, ft = table_interval(tg, tdi, tkind, torig, tinv, T)
    for a in range(nF - 1):
        q = a + 1
        wa[a] = trilinear(cc[q, 0], cc[q, 1], cc[q, 2], cc[q, 3], cc[q, 4], cc[q, 5], cc[q, 6], cc[q, 7], fx, fy, fz)
    return cell, it, ft, (i0, j0, k0, fx, fy, fz)


# ----------------------------------------------------------------------------------------------------------
# steppers: how the next segment is found
# ----------------------------------------------------------------------------------------------------------
def _straight_start(r, o, d, t0, t1, u, ds, lo, inv_h, h, inv_hb, inv_hc, kmaj, emaj, ckmaj, cemaj, nvec, skip, block,
                    cblock, keps, jeps):
    """State ``(a0, a1, u, prev, k, t_block_end, skipped, o, d)`` of a straight ray over ``[t0, t1]``."""
    return (t0[r], t1[r], u[r], t0[r], 1, -np.inf, 0.0, o[r, 0], o[r, 1], o[r, 2], d[r, 0], d[r, 1], d[r, 2]), \
        t1[r] > t0[r]


def _straight_next(st, r, o, d, ds, lo, inv_h, h, inv_hb, inv_hc, kmaj, emaj, ckmaj, cemaj, nvec, skip, block, cblock,
                   keps, jeps):
    """The next segment of :func:`flamespec.transport.rte.segment_end`, past skippable majorant blocks."""
    a0, a1, ur, prev, k, t_block_end, skipped, ox, oy, oz, dx, dy, dz = st
    while prev < a1:
        b, mid, px, py, pz = straight_sample(st, prev, k, ds)
        if skip and mid > t_block_end:
            # coarse level first: COARSEN^3 majorant blocks at a time
            empty, t_exit = skip_test(px, py, pz, mid, o[r], d[r], lo, h, inv_hb, inv_hc, kmaj, emaj, ckmaj, cemaj,
                                      nvec, block, cblock, keps, jeps)
            if empty:
                nxt, k = skip_to(t_exit, a0, a1, ur, k, ds)
                skipped += nxt - prev
                prev = nxt
                continue
            # a block that cannot be skipped: no need to look again before the ray leaves it
            # (a sample of a neighbouring block marched by rounding is marched exactly)
            t_block_end = t_exit
        return (a0, a1, ur, b, k + 1, t_block_end, skipped, ox, oy, oz, dx, dy, dz), True, px, py, pz, b - prev, \
            b < a1
    return (a0, a1, ur, prev, k, t_block_end, skipped, ox, oy, oz, dx, dy, dz), False, 0.0, 0.0, 0.0, 0.0, False


def _straight_finish(st, r, out_x):
    out_x[r, 0] = st[6]


# ----------------------------------------------------------------------------------------------------------
# per-segment operations: the RTE update of P&P eq. 3
# ----------------------------------------------------------------------------------------------------------
def _xyz_start(L, Tc):
    return 0.0, 0.0, 0.0, 1.0, 1.0, 1.0, -1


def _xyz_segment(acc, mx, my, mz, seg, lo, inv_h, F, tg, tdi, tkind, torig, tinv, ktab, etab, kb, cc, wa, kap, jj, sig,
                 W, has_sig, has_w, emission, t_min, L, Tc):
    """Three channels in registers: the absorber sum, then the thin-segment update per channel."""
    L0, L1, L2, T0, T1, T2, last = acc
    last, it, ft, cell = _sample(last, cc, wa, mx, my, mz, lo, inv_h, F, tg, tdi, tkind, torig, tinv)
    kx = 0.0
    ky = 0.0
    kz = 0.0
    ex = 0.0
    ey = 0.0
    ez = 0.0
    for a in range(wa.shape[0]):
        w = wa[a]
        if w != 0.0:
            kx = mix(kx, w, ktab[a, it, 0], ktab[a, it + 1, 0], ft)
            ky = mix(ky, w, ktab[a, it, 1], ktab[a, it + 1, 1], ft)
            kz = mix(kz, w, ktab[a, it, 2], ktab[a, it + 1, 2], ft)
            ex = mix(ex, w, etab[a, it, 0], etab[a, it + 1, 0], ft)
            ey = mix(ey, w, etab[a, it, 1], etab[a, it + 1, 1], ft)
            ez = mix(ez, w, etab[a, it, 2], etab[a, it + 1, 2], ft)
    L0, T0 = segment_update_xyz(L0, T0, kx, ex, seg)
    L1, T1 = segment_update_xyz(L1, T1, ky, ey, seg)
    L2, T2 = segment_update_xyz(L2, T2, kz, ez, seg)
    n_open = (T0 >= t_min) + (T1 >= t_min) + (T2 >= t_min)
    return (L0, L1, L2, T0, T1, T2, last), n_open > 0


def _xyz_finish(acc, L, Tc, bg):
    L[0] = add_background(acc[0], acc[3], bg[0])
    L[1] = add_background(acc[1], acc[4], bg[1])
    L[2] = add_background(acc[2], acc[5], bg[2])
    Tc[0] = acc[3]
    Tc[1] = acc[4]
    Tc[2] = acc[5]


def _channels_start(L, Tc):
    for c in range(L.shape[0]):
        L[c] = 0.0
        Tc[c] = 1.0
    return (-1,)


def _channels_segment(acc, mx, my, mz, seg, lo, inv_h, F, tg, tdi, tkind, torig, tinv, ktab, etab, kb, cc, wa, kap, jj,
                      sig, W, has_sig, has_w, emission, t_min, L, Tc):
    """Any number of channels: coefficients (+ ``sigma_s w(x)`` in the attenuation), then the update."""
    last, it, ft, cell = _sample(acc[0], cc, wa, mx, my, mz, lo, inv_h, F, tg, tdi, tkind, torig, tinv)
    ws = 0.0
    if has_sig:
        ws = 1.0
        if has_w:
            i0, j0, k0, fx, fy, fz = cell
            ws = field_value(W, 0, i0, upper_node(i0, W.shape[0]), j0, upper_node(j0, W.shape[1]), k0,
                        upper_node(k0, W.shape[2]), fx, fy, fz)
    n_open = _channels_update(ktab, etab, kb, wa, it, ft, seg, kap, jj, L, Tc, t_min, sig, ws, emission)
    return (last,), n_open > 0


def _channels_update_py(ktab, etab, kb, wa, it, ft, seg, kap, jj, L, Tc, t_min, sig, ws, emission):
    """kappa_c, j_c (sum over absorbers, :func:`flamespec.transport.interp.mix`) and P&P eq. 3 for every channel,
    in loops over the channel axis that LLVM vectorises; returns how many channels have T >= t_min.

    All absorbers but the last are summed into ``kap``/``jj`` (the first one writes them: no zeroing pass);
    the last one's term, the extra extinction ``ws sigma_c`` and the update are one loop, so the coefficients
    of the last absorber (the only one of a soot-only scene) never go through memory.  A zero weight adds
    exactly 0, as the reference's skipped term.  From ``VECTOR_MIN_CHANNELS`` channels on, a sample without
    extra extinction whose optical-depth bound (``kb``, :func:`flamespec.transport.interp.mix_bound`) is thin
    for every channel (:func:`flamespec.transport.rte.is_thin`) takes the exponential-free
    :func:`flamespec.transport.rte.segment_update_optical` (the identity of the three-channel path), the last
    absorber's node weights times the segment length computed once (:func:`flamespec.transport.interp.node_weights`)."""
    nC = kap.shape[0]
    last = wa.shape[0] - 1
    for a in range(last):
        w = wa[a]
        if a == 0:
            for c in range(nC):
                kap[c] = mix(0.0, w, ktab[a, it, c], ktab[a, it + 1, c], ft)
                jj[c] = mix(0.0, w, etab[a, it, c], etab[a, it + 1, c], ft)
        elif w != 0.0:
            for c in range(nC):
                kap[c] = mix(kap[c], w, ktab[a, it, c], ktab[a, it + 1, c], ft)
                jj[c] = mix(jj[c], w, etab[a, it, c], etab[a, it + 1, c], ft)
    w = wa[last]
    n_open = 0
    if nC >= VECTOR_MIN_CHANNELS:
        bound = 0.0
        for a in range(last + 1):
            bound = mix_bound(bound, wa[a], kb[a, it], kb[a, it + 1])
        if ws == 0.0 and is_thin(bound, seg):
            # per-sample node weights times the segment length: the loop gets tau_c and j_c ds directly
            g0, g1 = node_weights(w, ft, seg)
            e0, e1, es = g0, g1, seg
            if not emission:
                e0, e1, es = 0.0, 0.0, 0.0
            if last == 0 and is_short(bound, seg):
                for c in range(nC):  # the 4-term series (exact to rounding there)
                    L[c], Tc[c] = segment_update_short(L[c], Tc[c], node_pair(g0, g1, ktab[0, it, c],
                                                                              ktab[0, it + 1, c]),
                                                       node_pair(e0, e1, etab[0, it, c], etab[0, it + 1, c]))
                    n_open += Tc[c] >= t_min
            elif last == 0:
                for c in range(nC):  # vectorised, no exponential
                    L[c], Tc[c] = segment_update_optical(L[c], Tc[c], node_pair(g0, g1, ktab[0, it, c],
                                                                                ktab[0, it + 1, c]),
                                                         node_pair(e0, e1, etab[0, it, c], etab[0, it + 1, c]))
                    n_open += Tc[c] >= t_min
            else:
                for c in range(nC):
                    L[c], Tc[c] = segment_update_optical(
                        L[c], Tc[c], node_sum(kap[c] * seg, g0, g1, ktab[last, it, c], ktab[last, it + 1, c]),
                        node_sum(jj[c] * es, e0, e1, etab[last, it, c], etab[last, it + 1, c]))
                    n_open += Tc[c] >= t_min
        elif last == 0:
            for c in range(nC):  # vectorised (no libm call)
                L[c], Tc[c] = segment_update_vec(L[c], Tc[c], _channel_kappa(0.0, w, ktab, last, it, c, ft, ws, sig),
                                                 _channel_emission(0.0, w, etab, last, it, c, ft, emission), seg)
                n_open += Tc[c] >= t_min
        else:
            for c in range(nC):
                L[c], Tc[c] = segment_update_vec(L[c], Tc[c], _channel_kappa(kap[c], w, ktab, last, it, c, ft, ws,
                                                                             sig),
                                                 _channel_emission(jj[c], w, etab, last, it, c, ft, emission), seg)
                n_open += Tc[c] >= t_min
    elif last == 0:  # few channels: scalar code, libm's exp has the shorter latency
        for c in range(nC):
            L[c], Tc[c] = segment_update(L[c], Tc[c], _channel_kappa(0.0, w, ktab, last, it, c, ft, ws, sig),
                                         _channel_emission(0.0, w, etab, last, it, c, ft, emission), seg)
            n_open += Tc[c] >= t_min
    else:
        for c in range(nC):
            L[c], Tc[c] = segment_update(L[c], Tc[c], _channel_kappa(kap[c], w, ktab, last, it, c, ft, ws, sig),
                                         _channel_emission(jj[c], w, etab, last, it, c, ft, emission), seg)
            n_open += Tc[c] >= t_min
    return n_open


def _channel_kappa(acc, w, ktab, a, it, c, ft, ws, sig):
    """Extinction of channel ``c``: the absorbers summed so far, absorber ``a``'s term and ``sigma_s,c w(x)``."""
    return mix(acc, w, ktab[a, it, c], ktab[a, it + 1, c], ft) + ws * sig[c]


def _channel_emission(acc, w, etab, a, it, c, ft, emission):
    """Emission of channel ``c`` (the absorbers summed so far and absorber ``a``'s term), 0 when ``emission``
    is off."""
    if emission:
        return mix(acc, w, etab[a, it, c], etab[a, it + 1, c], ft)
    return 0.0


#: the channel loop, its own function with the fastmath flags of the vectorised loop (FMA, reciprocals)
_channels_update = Spec(_channels_update_py, fastmath=FASTMATH, error_model="numpy", _nrt=False)


def _channels_finish(acc, L, Tc, bg):
    for c in range(L.shape[0]):
        L[c] = add_background(L[c], Tc[c], bg[c])


# ----------------------------------------------------------------------------------------------------------
# the kernels
# ----------------------------------------------------------------------------------------------------------
STEPPERS = {"straight": (_straight_start, _straight_next, _straight_finish),
            "bent": (bent_start, bent_next, bent_finish)}
#: The steppers' first segment and fill of a batch in the batched walk (:mod:`flamespec.transport.walk_batch`).
BATCH_STEPS = {"straight": (_straight_next, straight_fill), "bent": (bent_next_batch, bent_fill)}
OPERATIONS = {"xyz": (_xyz_start, _xyz_segment, _xyz_finish),
              "channels": (_channels_start, _channels_segment, _channels_finish)}
#: The walk of a block of rays: one function with the stepper, the operation and the formulas inlined in numba
#: IR, compiled without numba's reference counting (``_nrt=False``: it allocates nothing and every array it
#: touches is borrowed from the caller).  With reference counts, each array an inlined function receives costs
#: an atomic increment and decrement per segment on a cache line the threads share (measured: three-channel
#: march 2.4x slower); as separate functions, the calls with dozens of arguments are not inlined by LLVM
#: (1.5-2x slower).
_BLOCK = dict(inline="never", nogil=True, fastmath=False, error_model="numpy", _nrt=False)


_KERNELS = {}


def walk_kernel(stepper: str, operation: str, parallel: bool, factory=None, batched: bool = True):
    """The compiled walk for a stepper (``"straight"``, ``"bent"``) and an operation (``"xyz"``,
    ``"channels"``), parallel over blocks of rays or serial (``nogil``, for the path tracer's worker threads).

    ``batched``: the block walk of :mod:`flamespec.transport.walk_batch` (samples in vectorised batches, filled
    by the stepper's ``BATCH_STEPS`` entries; for ``channels`` only without extra extinction and with at most
    ``MAX_LANE_ABSORBERS`` absorbers, which the caller checks); False: the generic one.
    ``factory`` (a :class:`flamespec.transport.kernels.Factory`) defaults to the process-wide cached one."""
    f = default_factory() if factory is None else factory
    batched = bool(batched)
    key = (stepper, operation, bool(parallel), id(f), batched)
    kern = _KERNELS.get(key)
    if kern is None or kern[0] is not f:
        start, nxt, finish = STEPPERS[stepper]
        o_start, o_segment, o_finish = OPERATIONS[operation]
        rebind = {"_step_start": start, "_step_next": nxt, "_step_finish": finish, "_op_start": o_start,
                  "_op_segment": o_segment, "_op_finish": o_finish}
        block = _walk_block
        if batched:   # samples in batches, vectorised (walk_batch)
            rebind["_step_next"], rebind["_step_fill"] = BATCH_STEPS[stepper]
            block = walk_xyz_block if operation == "xyz" else walk_channels_block
            rebind["_op_lanes"] = Spec(channel_lanes.fn, rebind={"_op_update": _channels_update_py},
                                       **channel_lanes.options)
        # the batched walks with the one fastmath flag "nnan" (a medium's fields and tables are finite and the slab
        # test gives no NaN): min/max compile to single instructions instead of NaN-checked selects; every value
        # is the same (no contraction, no reassociation)
        rebind["_walk_block"] = Spec(block, rebind=rebind, **(dict(_BLOCK, fastmath={"nnan"}) if batched else _BLOCK))
        kern = (f, f.jit(_walk, rebind=rebind, parallel=bool(parallel), nogil=True, fastmath=False,
                         error_model="numpy"))
        _KERNELS[key] = kern
    return kern[1]
