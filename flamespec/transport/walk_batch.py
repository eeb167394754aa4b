"""The straight three-channel walk with its samples taken ``BATCH`` at a time: the kernel of ``march_numba`` in XYZ.

:func:`flamespec.transport.walk_numba.walk_kernel` binds :func:`walk_xyz_block` in place of the generic block walk
for the ``straight`` stepper with the ``xyz`` operation.  Same segments, same midpoints, same formulas and the
same order of the compositing sums as the generic walk (P&P eq. 3 front to back), so the result agrees with it to
rounding (measured on the 512^2 pool fire: 2.7e-16 relative; the phi series is evaluated without FMA
contraction here) and with the numpy reference to ~1e-15.  What changes is the shape of the work:

1. the straight stepper of :mod:`flamespec.transport.walk_numba` gives the next segment (skipping empty blocks)
   and then :func:`straight_fill` up to ``BATCH - 1`` further segments, across unskippable blocks, up to the first
   skippable one (the stepper functions are bound by name, ``_step_*``, as in the generic walk);
2. three loops over the ``BATCH`` lanes without branches or loop-carried values, which LLVM vectorises (gathers of
   the 8 cell corners, of the table rows and nodes): cell and trilinear ``T`` and weight
   (:mod:`flamespec.transport.interp`), the table interval by :func:`flamespec.transport.interp.table_interval_checked`
   (verified; a lane whose guess is not verified is redone by :func:`flamespec.transport.interp.table_interval`),
   the absorber sums, optical depth and the phi series of :func:`flamespec.transport.rte.segment_update_thin`;
3. a scalar loop that composites the lanes in order (:func:`flamespec.transport.rte.thin_parts` picks the series
   or the closed form per channel, exactly as :func:`~flamespec.transport.rte.segment_update_thin` does) and
   stops at the very sample where the generic walk's early termination stops.

The lanes live in a stack array (:func:`stack_array`): LLVM knows it aliases none of the fields and tables, so it
vectorises the loops without run-time overlap checks (with heap scratch arrays it does not vectorise them).
The fields and tables are read through 1-D views (:func:`flat_view`) at the cell's flat index plus fixed corner
offsets, with unsigned indices: no index multiplications, no wrap-around code in the gathers.
Measured (pool fire 512^2 at 256^3, 31 M samples, XYZ, 1 thread, load ~3): 68 -> 42-45 core-ns per sample
(benchmarks/results/march.md, "Step 11, session 3"); 2 threads, idle: 43.9 -> 29.5 core-ns, 0.733 -> 0.468 s
of wall for the whole march ("Step 11, session 4").  :func:`box_kernel` gives the march's box entry and exit
and its rays' locality order (:func:`flamespec.transport.march_numba.ray_box_numba`).  Nothing here computes physics itself: every formula is
a call of a shared function (``tests/transport/test_one_copy.py`` checks this module's bodies too).
"""

from __future__ import annotations

import numpy as np
from llvmlite import ir as llvm_ir
from numba import types as nbtypes
from numba.core import cgutils
from numba.extending import intrinsic

from flamespec.transport.fastexp import FASTMATH
from flamespec.transport.interp import (axis_cell, mix, table_interval, table_interval_checked, trilinear,
                                       upper_node, voxel_coordinate)
from flamespec.transport.grid import ray_at, slab_axis
from flamespec.transport.kernels import Spec, default_factory
from flamespec.transport.majorant import block_of, skip_test
from flamespec.transport.rte import (add_background, segment_accumulate, segment_end, segment_midpoint, series_holds,
                                    thin_parts, thin_series)

__all__ = ["BATCH", "MAX_LANE_ABSORBERS", "walk_xyz_block", "walk_channels_block", "channel_lanes", "lane_exact",
           "stack_array", "flat_view", "box_kernel", "straight_fill", "straight_sample", "corner_flat", "corner_offsets"]

#: Samples per batch (lanes).  Measured on the pool fire (XYZ, 1 thread, CPU per sample): 4 lanes 55.5 ns,
#: 8 lanes 42-47 ns, 16 lanes 46-48 ns, 32 lanes 72 ns (not vectorised), the generic walk 66-71 ns.
BATCH = 8
#: Rows of the lane array: 0-2 midpoint, 3 length, 4-9 kappa/j of the 3 channels, 10-12 tau, 13-15 phi series,
#: 16-18 ``1 - tau phi``, 19 table interval verified, 20 flat index of the cell (21-22 unused), 23-25 cell
#: fractions, 26 interval, 27 table fraction.
ROWS = 28



def straight_sample(st, prev, k, ds):
    """The straight stepper's segment ``k`` after ``prev`` of the ray in state ``st``
    (:func:`flamespec.transport.rte.segment_end`): its end, its midpoint parameter and the midpoint (the one copy
    for :mod:`flamespec.transport.walk_numba`'s ``_straight_next`` and :func:`straight_fill`)."""
    a0, a1, ur, _prev, _k, _t_block_end, _skipped, ox, oy, oz, dx, dy, dz = st
    b = segment_end(a0, a1, ur, k, ds)
    mid = segment_midpoint(prev, b)
    return b, mid, ray_at(ox, dx, mid), ray_at(oy, dy, mid), ray_at(oz, dz, mid)


def straight_fill(st, r, o, d, ds, lo, h, inv_hb, inv_hc, kmaj, emaj, ckmaj, cemaj, nvec, skip, block, cblock, keps,
                  jeps, more, buf, n, width):
    """The straight stepper's segments after the one its ``next`` returned
    (:func:`flamespec.transport.walk_numba`'s ``_straight_next``, whose state ``st`` this takes and returns), into
    the lanes ``n, n+1, ... < width`` (rows 0-2 midpoint, row 3 length), up to the first one whose block may be
    skipped: a sample that leaves the block found unskippable takes the skip test
    (:func:`flamespec.transport.majorant.skip_test`) as ``_straight_next`` would, an unskippable block continues
    the batch (measured: 8.7 % less CPU on the pool fire than ending the batch there), a skippable one ends it
    and the next ``_straight_next`` skips it.  So the segments and the skipping are those of the generic walk.
    Returns the state, the lanes filled and whether another segment follows."""
    a0, a1, ur, prev, k, t_block_end, skipped, ox, oy, oz, dx, dy, dz = st
    while more and n < width:
        b, mid, px, py, pz = straight_sample(st, prev, k, ds)
        if skip and mid > t_block_end:
            empty, t_exit = skip_test(px, py, pz, mid, o[r], d[r], lo, h, inv_hb, inv_hc, kmaj, emaj, ckmaj, cemaj,
                                      nvec, block, cblock, keps, jeps)
            if empty:
                break
            t_block_end = t_exit
        buf[0, n] = px
        buf[1, n] = py
        buf[2, n] = pz
        buf[3, n] = b - prev
        prev = b
        k += 1
        more = b < a1
        n += 1
    return (a0, a1, ur, prev, k, t_block_end, skipped, ox, oy, oz, dx, dy, dz), n, more


def _unbound(*args):
    """Placeholder of a stepper function: :func:`flamespec.transport.walk_numba.walk_kernel` binds the real one."""
    raise NotImplementedError("the batched walk's stepper is bound by walk_kernel()")


_step_start = _step_next = _step_fill = _step_finish = _unbound


@intrinsic
def stack_array(typingctx, rows, cols):
    """A C-contiguous float64 ``(rows, cols)`` array in the calling function's stack frame (literal sizes; not
    zeroed).  Its memory aliases no argument, which lets LLVM vectorise loops that read the fields and write it."""
    if not (isinstance(rows, nbtypes.IntegerLiteral) and isinstance(cols, nbtypes.IntegerLiteral)):
        return None
    n_rows, n_cols = rows.literal_value, cols.literal_value
    aryty = nbtypes.Array(nbtypes.float64, 2, "C")

    def codegen(context, builder, signature, args):
        ptr = cgutils.alloca_once(builder, context.get_value_type(nbtypes.float64),
                                  size=llvm_ir.Constant(llvm_ir.IntType(64), n_rows * n_cols))
        ary = context.make_array(aryty)(context, builder)
        size = context.get_abi_sizeof(context.get_value_type(nbtypes.float64))
        intp = nbtypes.intp
        context.populate_array(ary, data=ptr, shape=[context.get_constant(intp, n_rows),
                                                     context.get_constant(intp, n_cols)],
                               strides=[context.get_constant(intp, n_cols * size), context.get_constant(intp, size)],
                               itemsize=context.get_constant(intp, size), meminfo=None)
        return ary._getvalue()

    return aryty(rows, cols), codegen


@intrinsic
def flat_view(typingctx, a):
    """The C-contiguous array ``a`` as a 1-D array over the same memory (no reference counting, which the block
    walks are compiled without: ``ravel`` needs it); its elements in memory order."""
    if not (isinstance(a, nbtypes.Array) and a.layout == "C"):
        return None
    flat = nbtypes.Array(a.dtype, 1, "C", readonly=not a.mutable)

    def codegen(context, builder, signature, args):
        src = context.make_array(a)(context, builder, value=args[0])
        out = context.make_array(flat)(context, builder)
        context.populate_array(out, data=src.data, shape=[src.nitems], strides=[src.itemsize],
                               itemsize=src.itemsize, meminfo=None)
        return out._getvalue()

    return flat(a), codegen


def _corner(F, q, i0, i1, j0, j1, k0, k1, fx, fy, fz):
    """Trilinear component ``q`` of the packed fields at one lane's cell."""
    return trilinear(F[i0, j0, k0, q], F[i1, j0, k0, q], F[i0, j1, k0, q], F[i1, j1, k0, q],
                     F[i0, j0, k1, q], F[i1, j0, k1, q], F[i0, j1, k1, q], F[i1, j1, k1, q], fx, fy, fz)


def _at(A, i):
    """``A[i]`` of a 1-D array at an index known to be in range and >= 0 (unsigned: no wrap-around code)."""
    return A[np.uint64(i)]


def corner_flat(F1, c, offs, fx, fy, fz):
    """:func:`_corner` on the flattened fields ``F1``: ``c`` is the flat index of the cell's lower corner and
    component, ``offs`` the offsets of the 8 corners (:func:`corner_offsets`); the same values, so the same
    trilinear to the bit."""
    o0, o1, o2, o3, o4, o5, o6, o7 = offs
    return trilinear(_at(F1, c + o0), _at(F1, c + o1), _at(F1, c + o2), _at(F1, c + o3), _at(F1, c + o4),
                     _at(F1, c + o5), _at(F1, c + o6), _at(F1, c + o7), fx, fy, fz)


def corner_offsets(F):
    """Flat offsets of the 8 corners ``(i0|i1, j0|j1, k0|k1)`` of a cell of the packed fields from its lower corner,
    in the order of :func:`flamespec.transport.interp.trilinear`: the upper node is the next one on every axis of
    two or more nodes (:func:`flamespec.transport.interp.upper_node` of a lower node, which is at most ``n - 2``)
    and the same node on an axis of one."""
    nx, ny, nz, nF = F.shape
    dk = upper_node(0, nz) * nF
    dj = upper_node(0, ny) * nz * nF
    di = upper_node(0, nx) * ny * nz * nF
    return 0, di, dj, di + dj, dk, di + dk, dj + dk, di + dj + dk


def _lanes_first(buf, lo, inv_h, F, F1, offs, tg, tdi, tkind, torig, tinv, kt1, et1, q1, w1, keep_cell):
    """Every lane: T, its (checked) table interval and the first absorber's kappa_c and j_c; the cell and the
    interval are kept in the lane array when more absorbers follow (``keep_cell``).  ``q1`` is the first
    absorber's field (1) and ``w1`` its weight's factor (1; both 0 for a medium without absorbers, whose
    coefficients are 0).  ``F1``, ``kt1``, ``et1``: the packed fields and the tables flattened (the cell's flat
    index from the float node indices, the corners at the fixed offsets ``offs``: no index multiplications)."""
    nx, ny, nz, nF = F.shape
    for j in range(BATCH):
        ix, fx = axis_cell(voxel_coordinate(buf[0, j], lo[0], inv_h[0]), nx)
        iy, fy = axis_cell(voxel_coordinate(buf[1, j], lo[1], inv_h[1]), ny)
        iz, fz = axis_cell(voxel_coordinate(buf[2, j], lo[2], inv_h[2]), nz)
        c = int(((ix * ny + iy) * nz + iz) * nF)
        it, ft, ok = table_interval_checked(tg, tdi, tkind, torig, tinv, corner_flat(F1, c, offs, fx, fy, fz))
        w = w1 * corner_flat(F1, c + q1, offs, fx, fy, fz)
        r = it * 3
        buf[4, j] = mix(0.0, w, _at(kt1, r), _at(kt1, r + 3), ft)
        buf[5, j] = mix(0.0, w, _at(kt1, r + 1), _at(kt1, r + 4), ft)
        buf[6, j] = mix(0.0, w, _at(kt1, r + 2), _at(kt1, r + 5), ft)
        buf[7, j] = mix(0.0, w, _at(et1, r), _at(et1, r + 3), ft)
        buf[8, j] = mix(0.0, w, _at(et1, r + 1), _at(et1, r + 4), ft)
        buf[9, j] = mix(0.0, w, _at(et1, r + 2), _at(et1, r + 5), ft)
        buf[19, j] = ok * 1.0
        if keep_cell:
            buf[20, j] = c
            buf[23, j] = fx
            buf[24, j] = fy
            buf[25, j] = fz
            buf[26, j] = it
            buf[27, j] = ft


def _lanes_absorber(buf, a, F1, offs, nT, kt1, et1):
    """Every lane: absorber ``a``'s term added to kappa_c and j_c (P&P eq. 4: coefficients add over absorbers;
    a zero weight adds exactly 0, as the generic walk's skipped term); the flattened arrays of
    :func:`_lanes_first`, ``nT`` table rows per absorber."""
    for j in range(BATCH):
        c = int(buf[20, j])
        ft = buf[27, j]
        w = corner_flat(F1, c + a + 1, offs, buf[23, j], buf[24, j], buf[25, j])
        r = (a * nT + int(buf[26, j])) * 3
        buf[4, j] = mix(buf[4, j], w, _at(kt1, r), _at(kt1, r + 3), ft)
        buf[5, j] = mix(buf[5, j], w, _at(kt1, r + 1), _at(kt1, r + 4), ft)
        buf[6, j] = mix(buf[6, j], w, _at(kt1, r + 2), _at(kt1, r + 5), ft)
        buf[7, j] = mix(buf[7, j], w, _at(et1, r), _at(et1, r + 3), ft)
        buf[8, j] = mix(buf[8, j], w, _at(et1, r + 1), _at(et1, r + 4), ft)
        buf[9, j] = mix(buf[9, j], w, _at(et1, r + 2), _at(et1, r + 5), ft)


def _lane_exact(px, py, pz, lo, inv_h, F, tg, tdi, tkind, torig, tinv, ktab, etab):
    """kappa_c and j_c of the three channels at a lane's midpoint with the table interval of
    :func:`flamespec.transport.interp.table_interval` (a lane whose O(1) guess was not verified: a general
    temperature grid, or a guess off by more than one node).  Compiled on its own (:data:`lane_exact`)."""
    nx, ny, nz, nF = F.shape
    ix, fx = axis_cell(voxel_coordinate(px, lo[0], inv_h[0]), nx)
    iy, fy = axis_cell(voxel_coordinate(py, lo[1], inv_h[1]), ny)
    iz, fz = axis_cell(voxel_coordinate(pz, lo[2], inv_h[2]), nz)
    i0, j0, k0 = int(ix), int(iy), int(iz)
    i1 = upper_node(i0, nx)
    j1 = upper_node(j0, ny)
    k1 = upper_node(k0, nz)
    it, ft = table_interval(tg, tdi, tkind, torig, tinv, _corner(F, 0, i0, i1, j0, j1, k0, k1, fx, fy, fz))
    k_0 = k_1 = k_2 = e_0 = e_1 = e_2 = 0.0
    for a in range(nF - 1):
        w = _corner(F, a + 1, i0, i1, j0, j1, k0, k1, fx, fy, fz)
        k_0 = mix(k_0, w, ktab[a, it, 0], ktab[a, it + 1, 0], ft)
        k_1 = mix(k_1, w, ktab[a, it, 1], ktab[a, it + 1, 1], ft)
        k_2 = mix(k_2, w, ktab[a, it, 2], ktab[a, it + 1, 2], ft)
        e_0 = mix(e_0, w, etab[a, it, 0], etab[a, it + 1, 0], ft)
        e_1 = mix(e_1, w, etab[a, it, 1], etab[a, it + 1, 1], ft)
        e_2 = mix(e_2, w, etab[a, it, 2], etab[a, it + 1, 2], ft)
    return k_0, k_1, k_2, e_0, e_1, e_2


#: The rare lane of :func:`_lane_exact` as a function of its own (not inlined: the batched walk's compile is
#: shorter; it never runs on a uniform temperature grid, the default).
lane_exact = Spec(_lane_exact, inline="never", nogil=True, fastmath=False, error_model="numpy", _nrt=False)


def _lane_series(buf, j):
    """Lane ``j``'s optical depths ``tau_c = kappa_c ds`` and the thin-segment parts of
    :func:`flamespec.transport.rte.segment_update_thin` (phi series, ``1 - tau phi``)."""
    s = buf[3, j]
    for c in range(3):
        tau = buf[4 + c, j] * s
        buf[10 + c, j] = tau
        buf[13 + c, j], buf[16 + c, j] = thin_series(tau)


def _lanes_series(buf, n):
    """Every lane's optical depths and series parts (:func:`_lane_series`, written out so the loop vectorises).
    Returns how many channel-samples of the lanes ``0 .. n-1`` are too thick for the series
    (:func:`flamespec.transport.rte.series_holds`)."""
    thick = 0
    for j in range(BATCH):
        s = buf[3, j]
        t0 = buf[4, j] * s
        t1 = buf[5, j] * s
        t2 = buf[6, j] * s
        buf[10, j] = t0
        buf[11, j] = t1
        buf[12, j] = t2
        buf[13, j], buf[16, j] = thin_series(t0)
        buf[14, j], buf[17, j] = thin_series(t1)
        buf[15, j], buf[18, j] = thin_series(t2)
        thick += (j < n) & ((not series_holds(t0)) | (not series_holds(t1)) | (not series_holds(t2)))
    return thick


def _composite(buf, n, thick, L0, L1, L2, T0, T1, T2, t_min):
    """Lanes ``0 .. n-1`` composited front to back (P&P eq. 3); stops after the lane that leaves every channel's
    transmittance below ``t_min`` (the generic walk's termination).  Returns the sums and whether the ray is open.
    Without ``thick`` lanes every channel takes the series parts (what :func:`flamespec.transport.rte.thin_parts`
    picks there), in a loop without its branches."""
    if thick == 0:
        for j in range(n):
            s = buf[3, j]
            L0, T0 = segment_accumulate(L0, T0, buf[7, j], s, buf[13, j], buf[16, j])
            L1, T1 = segment_accumulate(L1, T1, buf[8, j], s, buf[14, j], buf[17, j])
            L2, T2 = segment_accumulate(L2, T2, buf[9, j], s, buf[15, j], buf[18, j])
            if (T0 >= t_min) + (T1 >= t_min) + (T2 >= t_min) == 0:
                return L0, L1, L2, T0, T1, T2, False
        return L0, L1, L2, T0, T1, T2, True
    for j in range(n):
        s = buf[3, j]
        p, e = thin_parts(buf[10, j], buf[13, j], buf[16, j])
        L0, T0 = segment_accumulate(L0, T0, buf[7, j], s, p, e)
        p, e = thin_parts(buf[11, j], buf[14, j], buf[17, j])
        L1, T1 = segment_accumulate(L1, T1, buf[8, j], s, p, e)
        p, e = thin_parts(buf[12, j], buf[15, j], buf[18, j])
        L2, T2 = segment_accumulate(L2, T2, buf[9, j], s, p, e)
        if (T0 >= t_min) + (T1 >= t_min) + (T2 >= t_min) == 0:
            return L0, L1, L2, T0, T1, T2, False
    return L0, L1, L2, T0, T1, T2, True


def walk_xyz_block(rb, o, d, t0, t1, u, ds, bg, med, step, op, ray_block, order, out_L, out_T, out_x, cc, wa, kap,
                   jj, tt):
    """The rays ``order[rb ray_block : (rb + 1) ray_block]`` with the straight stepper and three channels, in
    batches of ``BATCH`` samples (the signature of :func:`flamespec.transport.walk_numba`'s block walk; the
    thread's scratch arrays ``cc, wa, kap, jj, tt`` are not used; ``out_T`` with 0 rows: no transmittance kept)."""
    n_rays = order.shape[0]
    lo, inv_h, F, tg, tdi, tkind, torig, tinv, ktab, etab, kb = med
    s1, s2, s3, s4, s5, s6, s7, s8, s9, s10, s11, s12, s13 = step
    t_min = op[5]
    n_absorbers = F.shape[3] - 1
    q1 = min(n_absorbers, 1)
    w1 = q1 * 1.0
    # flat views (three channels: rows of 3 in the tables) and the corner offsets, once per block of rays
    F1 = flat_view(F)
    kt1 = flat_view(ktab)
    et1 = flat_view(etab)
    offs = corner_offsets(F)
    nT = ktab.shape[1]
    buf = stack_array(ROWS, BATCH)
    for r in range(ROWS):
        for j in range(BATCH):
            buf[r, j] = 0.0
    for q in range(rb * ray_block, min((rb + 1) * ray_block, n_rays)):
        r = order[q]
        L0 = 0.0
        L1 = 0.0
        L2 = 0.0
        T0 = 1.0
        T1 = 1.0
        T2 = 1.0
        st, active = _step_start(r, o, d, t0, t1, u, ds, lo, inv_h,
                                 s1, s2, s3, s4, s5, s6, s7, s8, s9, s10, s11, s12, s13)
        while active:
            st, found, mx, my, mz, seg, more = _step_next(st, r, o, d, ds, lo, inv_h,
                                                          s1, s2, s3, s4, s5, s6, s7, s8, s9, s10, s11, s12, s13)
            if not found:
                break
            buf[0, 0] = mx
            buf[1, 0] = my
            buf[2, 0] = mz
            buf[3, 0] = seg
            st, n, more = _step_fill(st, r, o, d, ds, lo, s1, s2, s3, s4, s5, s6, s7, s8, s9, s10, s11, s12, s13,
                                     more, buf, 1, BATCH)
            _lanes_first(buf, lo, inv_h, F, F1, offs, tg, tdi, tkind, torig, tinv, kt1, et1, q1, w1, n_absorbers > 1)
            for a in range(1, n_absorbers):
                _lanes_absorber(buf, a, F1, offs, nT, kt1, et1)
            thick = _lanes_series(buf, n)
            for j in range(n):
                if buf[19, j] == 0.0:
                    buf[4, j], buf[5, j], buf[6, j], buf[7, j], buf[8, j], buf[9, j] = lane_exact(
                        buf[0, j], buf[1, j], buf[2, j], lo, inv_h, F, tg, tdi, tkind, torig, tinv, ktab, etab)
                    _lane_series(buf, j)
                    thick += 1
            L0, L1, L2, T0, T1, T2, is_open = _composite(buf, n, thick, L0, L1, L2, T0, T1, T2, t_min)
            active = more and is_open
        L = out_L[r]
        L[0] = add_background(L0, T0, bg[0])
        L[1] = add_background(L1, T1, bg[1])
        L[2] = add_background(L2, T2, bg[2])
        if out_T.shape[0] > 0:
            Tc = out_T[r]
            Tc[0] = T0
            Tc[1] = T1
            Tc[2] = T2
        _step_finish(st, r, out_x)


# ----------------------------------------------------------------------------------------------------------
# many channels: the per-sample part in lanes, the channel loops of walk_numba per lane
# ----------------------------------------------------------------------------------------------------------
#: Absorbers the many-channel lanes hold (rows 28...); a medium with more takes the generic walk.
MAX_LANE_ABSORBERS = 8
#: Rows of the many-channel lane array: 0-3 as above, 4 T, 19-27 as above, 28... the absorber weights.
CHANNEL_ROWS = 28 + MAX_LANE_ABSORBERS

_op_start = _op_finish = _op_update = _op_lanes = _unbound


def _lanes_cell(buf, lo, inv_h, F, F1, offs, tg, tdi, tkind, torig, tinv):
    """Every lane: cell, T, its (checked) table interval and the first absorber's weight, into the lane array
    (the flat fields and corner offsets of :func:`_lanes_first`; row 20 the cell's flat index)."""
    nx, ny, nz, nF = F.shape
    for j in range(BATCH):
        ix, fx = axis_cell(voxel_coordinate(buf[0, j], lo[0], inv_h[0]), nx)
        iy, fy = axis_cell(voxel_coordinate(buf[1, j], lo[1], inv_h[1]), ny)
        iz, fz = axis_cell(voxel_coordinate(buf[2, j], lo[2], inv_h[2]), nz)
        c = int(((ix * ny + iy) * nz + iz) * nF)
        T = corner_flat(F1, c, offs, fx, fy, fz)
        it, ft, ok = table_interval_checked(tg, tdi, tkind, torig, tinv, T)
        buf[4, j] = T
        buf[19, j] = ok * 1.0
        buf[20, j] = c
        buf[23, j] = fx
        buf[24, j] = fy
        buf[25, j] = fz
        buf[26, j] = it
        buf[27, j] = ft
        buf[28, j] = corner_flat(F1, c + 1, offs, fx, fy, fz)


def _lanes_weight(buf, a, F1, offs):
    """Every lane: absorber ``a``'s weight (trilinear at the lane's cell), into row ``28 + a``."""
    for j in range(BATCH):
        buf[28 + a, j] = corner_flat(F1, int(buf[20, j]) + a + 1, offs, buf[23, j], buf[24, j], buf[25, j])


def _channel_lanes(buf, n, n_absorbers, ktab, etab, kb, wa, kap, jj, L, Tc, t_min, sig, emission, tg, tdi, tkind,
                   torig, tinv):
    """Lanes ``0 .. n-1`` through the channel loops of the generic walk in order (P&P eqs. 3-4; a lane whose
    table interval was not verified takes :func:`flamespec.transport.interp.table_interval`); stops after the
    lane that leaves every channel's transmittance below ``t_min``.  Returns whether the ray is still open."""
    for j in range(n):
        for a in range(n_absorbers):
            wa[a] = buf[28 + a, j]
        it = int(buf[26, j])
        ft = buf[27, j]
        if buf[19, j] == 0.0:
            it, ft = table_interval(tg, tdi, tkind, torig, tinv, buf[4, j])
        if _op_update(ktab, etab, kb, wa, it, ft, buf[3, j], kap, jj, L, Tc, t_min, sig, 0.0, emission) == 0:
            return False
    return True


def walk_channels_block(rb, o, d, t0, t1, u, ds, bg, med, step, op, ray_block, order, out_L, out_T, out_x, cc, wa,
                        kap, jj, tt):
    """The rays ``order[rb ray_block : (rb + 1) ray_block]`` with the straight stepper and any number of channels
    (at most ``MAX_LANE_ABSORBERS`` absorbers, no extra extinction), in batches of ``BATCH`` samples: cell, T,
    table interval and weights in vectorised lane loops, then the generic walk's channel loops lane by lane
    (one call per batch).  The signature of the generic block walk; ``cc`` is not used; with ``out_T`` of 0 rows
    (no transmittance kept) each ray's transmittance lives in the thread's scratch row ``tt``."""
    n_rays = order.shape[0]
    lo, inv_h, F, tg, tdi, tkind, torig, tinv, ktab, etab, kb = med
    s1, s2, s3, s4, s5, s6, s7, s8, s9, s10, s11, s12, s13 = step
    sig, W, has_sig, has_w, emission, t_min = op
    n_absorbers = F.shape[3] - 1
    F1 = flat_view(F)
    offs = corner_offsets(F)
    buf = stack_array(CHANNEL_ROWS, BATCH)
    for r in range(CHANNEL_ROWS):
        for j in range(BATCH):
            buf[r, j] = 0.0
    for q in range(rb * ray_block, min((rb + 1) * ray_block, n_rays)):
        r = order[q]
        L = out_L[r]
        Tc = out_T[r] if out_T.shape[0] > 0 else tt
        acc = _op_start(L, Tc)
        st, active = _step_start(r, o, d, t0, t1, u, ds, lo, inv_h,
                                 s1, s2, s3, s4, s5, s6, s7, s8, s9, s10, s11, s12, s13)
        while active:
            st, found, mx, my, mz, seg, more = _step_next(st, r, o, d, ds, lo, inv_h,
                                                          s1, s2, s3, s4, s5, s6, s7, s8, s9, s10, s11, s12, s13)
            if not found:
                break
            buf[0, 0] = mx
            buf[1, 0] = my
            buf[2, 0] = mz
            buf[3, 0] = seg
            st, n, more = _step_fill(st, r, o, d, ds, lo, s1, s2, s3, s4, s5, s6, s7, s8, s9, s10, s11, s12, s13,
                                     more, buf, 1, BATCH)
            if n_absorbers > 0:
                _lanes_cell(buf, lo, inv_h, F, F1, offs, tg, tdi, tkind, torig, tinv)
                for a in range(1, n_absorbers):
                    _lanes_weight(buf, a, F1, offs)
            is_open = _op_lanes(buf, n, n_absorbers, ktab, etab, kb, wa, kap, jj, L, Tc, t_min, sig, emission, tg,
                                tdi, tkind, torig, tinv)
            active = more and is_open
        _op_finish(acc, L, Tc, bg)
        _step_finish(st, r, out_x)


#: The lanes' channel loops, compiled with the fastmath flags of the generic walk's channel loop (FMA, reciprocals),
#: one call per batch; :func:`flamespec.transport.walk_numba.walk_kernel` binds ``_op_update`` (the channel loop).
channel_lanes = Spec(_channel_lanes, fastmath=FASTMATH, error_model="numpy", _nrt=False)


# ----------------------------------------------------------------------------------------------------------
# the straight rays' box entry and exit, before the walk
# ----------------------------------------------------------------------------------------------------------

def _box_rays(o, d, lo, hi, inv_h, shape, t_near, t_far, key):
    """Entry and exit parameters of every ray through the box ``[lo, hi]``: the slab test of
    :func:`flamespec.transport.grid.ray_box_intersection` ray by ray (the same :func:`~flamespec.transport.grid.slab_axis`
    per axis, the entry the largest of the three and 0, the exit the smallest: the same values); and the sort key of
    :func:`flamespec.transport.ray_order.locality_order`, the linear index of the entry voxel (its clamped
    :func:`flamespec.transport.majorant.block_of` with blocks of one voxel), -1 for a ray that misses the box."""
    for r in range(o.shape[0]):
        n0, f0 = slab_axis(o[r, 0], d[r, 0], lo[0], hi[0])
        n1, f1 = slab_axis(o[r, 1], d[r, 1], lo[1], hi[1])
        n2, f2 = slab_axis(o[r, 2], d[r, 2], lo[2], hi[2])
        a = max(max(max(n0, n1), n2), 0.0)
        b = min(min(f0, f1), f2)
        t_near[r] = a
        t_far[r] = b
        k = -1
        if b > a:
            i = block_of(ray_at(o[r, 0], d[r, 0], a), lo[0], inv_h[0], shape[0])
            j = block_of(ray_at(o[r, 1], d[r, 1], a), lo[1], inv_h[1], shape[1])
            k = (i * shape[1] + j) * shape[2] + block_of(ray_at(o[r, 2], d[r, 2], a), lo[2], inv_h[2], shape[2])
        key[r] = k


_BOX = {}


def box_kernel(factory=None):
    """The compiled :func:`_box_rays` (serial, ``nogil``): the box intersections and locality keys of a march's rays
    without the dozens of full-size temporaries of the numpy forms (on the 512^2 pool fire ~40 ms and ~15 ms of one
    core before the walk; the kernel ~7 ms)."""
    f = default_factory() if factory is None else factory
    kern = _BOX.get(id(f))
    if kern is None or kern[0] is not f:
        kern = (f, f.jit(_box_rays, nogil=True, fastmath=False, error_model="numpy", _nrt=False))
        _BOX[id(f)] = kern
    return kern[1]
