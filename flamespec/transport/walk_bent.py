"""The ``bent`` stepper of the one traversal (:mod:`flamespec.transport.walk_numba`): velocity-Verlet chords.

The compiled form of :class:`flamespec.transport.refractive.BentSteps` (same chords, same formulas, ray by ray):
a ray enters the box at ``o + t0 d`` with ``P = n d``, ``D = D(r)`` and the parameter step ``h = ds / n``; the first
chord is ``u h`` (per-ray jitter), the others ``k h`` (``k`` = ``chord_samples``,
:data:`flamespec.transport.options.DEFAULT_CHORD_SAMPLES`), each advanced by velocity Verlet
(:mod:`flamespec.transport.verlet`; Verlet 1967, Sharma, Kumar & Ghatak 1982) with one trilinear lookup of the force
``D = n grad n`` at its end.  The RTE samples a chord of ``k h`` at ``k`` equal pieces, each at its midpoint: the
samples keep the spacing ``~ds`` while the force is looked up once per ``k`` of them (``k = 1``: one chord per
sample).  A chord leaving the box is cut at the face (slab test, :func:`flamespec.transport.grid.slab_axis`): its
full pieces before the face, then one cut there (:func:`flamespec.transport.verlet.chord_count`, as the straight
march cuts its last segment at the box exit); the ray leaves with the ``P`` of the Verlet step of the cut length
(both kicks of ``tf h``; second order in the chord, as the path).

The state of a ray is its Verlet point ``r`` (the end of the current chord), ``P``, ``D``, ``h``, the step's
factor, the samples taken, the exit direction ``q``, the chord's start ``a`` and (uncut) vector ``c``, the piece
length and that of the last piece, the next piece ``j`` of ``m``, the pieces of a full chord, whether another chord
follows, and the arrays the chord needs (so :func:`bent_fill` can step on).  The generic walk takes a piece per
:func:`bent_next`; the batched walk (:mod:`flamespec.transport.walk_batch`) takes lane 0 by :func:`bent_next_batch`
and the other lanes by :func:`bent_fill`, across chords (only without early termination).  A ray stopped by the
operation (early termination, generic walk) records ``r`` and ``q`` of the chord it stopped in.

Also the point-cell helpers of the walks (:func:`lower_cell`, :func:`point_cell`, :func:`field_value`).  Nothing
here computes physics itself (``tests/transport/test_one_copy.py`` checks the bodies).
"""

from __future__ import annotations

from flamespec.transport.grid import ray_at, slab_axis
from flamespec.transport.interp import axis_cell, trilinear, upper_node, voxel_coordinate
from flamespec.transport.rte import segment_midpoint
from flamespec.transport.walk_batch import corner_flat, corner_offsets, flat_view
from flamespec.transport.verlet import (chord_count, chord_fraction, chord_piece, norm3, optical_direction,
                                        parameter_step, unit3, verlet_drift, verlet_kick)

__all__ = ["lower_cell", "point_cell", "field_value", "bent_start", "bent_next", "bent_next_batch", "bent_fill",
           "bent_finish"]


def lower_cell(px, py, pz, lo, inv_h, nx, ny, nz):
    """Lower nodes and fractions of the interpolation cell of a point (:func:`flamespec.transport.interp.grid_cells`
    for one point, without the upper nodes)."""
    ix, fx = axis_cell(voxel_coordinate(px, lo[0], inv_h[0]), nx)
    iy, fy = axis_cell(voxel_coordinate(py, lo[1], inv_h[1]), ny)
    iz, fz = axis_cell(voxel_coordinate(pz, lo[2], inv_h[2]), nz)
    return int(ix), int(iy), int(iz), fx, fy, fz


def point_cell(px, py, pz, lo, inv_h, nx, ny, nz):
    """Interpolation cell of a point (:func:`flamespec.transport.interp.grid_cells` for one point)."""
    i0, j0, k0, fx, fy, fz = lower_cell(px, py, pz, lo, inv_h, nx, ny, nz)
    return i0, upper_node(i0, nx), j0, upper_node(j0, ny), k0, upper_node(k0, nz), fx, fy, fz


def field_value(A, q, i0, i1, j0, j1, k0, k1, fx, fy, fz):
    """Trilinear component ``q`` of a (nx, ny, nz, nq) field (:func:`flamespec.transport.interp.trilinear_field`)."""
    return trilinear(A[i0, j0, k0, q], A[i1, j0, k0, q], A[i0, j1, k0, q], A[i1, j1, k0, q],
                     A[i0, j0, k1, q], A[i1, j0, k1, q], A[i0, j1, k1, q], A[i1, j1, k1, q], fx, fy, fz)


def bent_start(r, o, d, t0, t1, u, ds, lo, inv_h, hi, nfield, force, _a4, _a5, _a6, _a7, _a8, max_steps, k, _i3,
               _f1, _f2):
    """State of a bent ray entering the box at ``o + t0 d`` (module docstring; ``k`` samples per chord)."""
    nx, ny, nz = nfield.shape[0], nfield.shape[1], nfield.shape[2]
    env = (lo, hi, force, inv_h, max_steps, k, flat_view(force), corner_offsets(force))
    if t1[r] > t0[r]:
        rx = ray_at(o[r, 0], d[r, 0], t0[r])
        ry = ray_at(o[r, 1], d[r, 1], t0[r])
        rz = ray_at(o[r, 2], d[r, 2], t0[r])
        i0, i1, j0, j1, k0, k1, fx, fy, fz = point_cell(rx, ry, rz, lo, inv_h, nx, ny, nz)
        nr = field_value(nfield, 0, i0, i1, j0, j1, k0, k1, fx, fy, fz)
        Px = optical_direction(nr, d[r, 0])
        Py = optical_direction(nr, d[r, 1])
        Pz = optical_direction(nr, d[r, 2])
        return (rx, ry, rz, Px, Py, Pz, field_value(force, 0, i0, i1, j0, j1, k0, k1, fx, fy, fz),
                field_value(force, 1, i0, i1, j0, j1, k0, k1, fx, fy, fz),
                field_value(force, 2, i0, i1, j0, j1, k0, k1, fx, fy, fz), parameter_step(ds, nr), u[r], 0,
                Px, Py, Pz, rx, ry, rz, 0.0, 0.0, 0.0, 0.0, 0.0, 0, 0, 1, True, env), True
    return (o[r, 0], o[r, 1], o[r, 2], d[r, 0], d[r, 1], d[r, 2], 0.0, 0.0, 0.0, 0.0, 0.0, 0,
            d[r, 0], d[r, 1], d[r, 2], o[r, 0], o[r, 1], o[r, 2], 0.0, 0.0, 0.0, 0.0, 0.0, 0, 0, 1, False, env), False


def _chord(st):
    """The next velocity-Verlet chord from the state's Verlet point (factor ``frac`` of ``h``), cut at the box face
    when it leaves the box; its pieces start at 0."""
    rx, ry, rz, Px, Py, Pz, Dx, Dy, Dz, hstep, frac, steps, qx, qy, qz, ax, ay, az, cx, cy, cz, piece, last, j, m, \
        kk, cmore, env = st
    lo, hi, force, inv_h, max_steps, k, force1, offs = env
    nx, ny, nz = force.shape[0], force.shape[1], force.shape[2]
    hh = frac * hstep
    Phx = verlet_kick(Px, Dx, hh)
    Phy = verlet_kick(Py, Dy, hh)
    Phz = verlet_kick(Pz, Dz, hh)
    ex = verlet_drift(rx, Phx, hh)
    ey = verlet_drift(ry, Phy, hh)
    ez = verlet_drift(rz, Phz, hh)
    outside = ex < lo[0] or ex > hi[0] or ey < lo[1] or ey > hi[1] or ez < lo[2] or ez > hi[2]
    P0x, P0y, P0z, D0x, D0y, D0z = Px, Py, Pz, Dx, Dy, Dz
    tf = 1.0
    cx = ex - rx
    cy = ey - ry
    cz = ez - rz
    piece = chord_piece(norm3(cx, cy, cz), kk)
    last = piece
    m = kk
    if outside:
        tx = slab_axis(rx, cx, lo[0], hi[0])[1]
        ty = slab_axis(ry, cy, lo[1], hi[1])[1]
        tz = slab_axis(rz, cz, lo[2], hi[2])[1]
        tf = min(max(min(min(tx, ty), tz), 0.0), 1.0)
        ex = ray_at(rx, cx, tf)
        ey = ray_at(ry, cy, tf)
        ez = ray_at(rz, cz, tf)
        # the full pieces of the uncut chord up to the face, then the piece cut there (as the straight march's
        # last segment is cut at t1)
        m = int(chord_count(tf, kk))
        bx, by, bz = rx, ry, rz
        if m > 1:
            f = chord_fraction(m - 1, kk)
            bx = ray_at(rx, cx, f)
            by = ray_at(ry, cy, f)
            bz = ray_at(rz, cz, f)
        last = norm3(ex - bx, ey - by, ez - bz)
    # the force at the chord's end: the cell's flat index and the corners at fixed offsets (walk_batch's lanes)
    i0, j0, k0, fx, fy, fz = lower_cell(ex, ey, ez, lo, inv_h, nx, ny, nz)
    c = ((i0 * ny + j0) * nz + k0) * 3
    Dx = corner_flat(force1, c, offs, fx, fy, fz)
    Dy = corner_flat(force1, c + 1, offs, fx, fy, fz)
    Dz = corner_flat(force1, c + 2, offs, fx, fy, fz)
    Px = verlet_kick(Phx, Dx, hh)
    Py = verlet_kick(Phy, Dy, hh)
    Pz = verlet_kick(Phz, Dz, hh)
    steps += m
    if outside:
        # the ray leaves with the P of a Verlet step of the cut length tf hh (both kicks of that step; the chord
        # itself is the uncut step's, cut at the face)
        qx = verlet_kick(verlet_kick(P0x, D0x, tf * hh), Dx, tf * hh)
        qy = verlet_kick(verlet_kick(P0y, D0y, tf * hh), Dy, tf * hh)
        qz = verlet_kick(verlet_kick(P0z, D0z, tf * hh), Dz, tf * hh)
    else:
        qx, qy, qz = Px, Py, Pz
    return (ex, ey, ez, Px, Py, Pz, Dx, Dy, Dz, hstep, k * 1.0, steps, qx, qy, qz, rx, ry, rz, cx, cy, cz, piece,
            last, 0, m, k, (not outside) and steps < max_steps, env)


def _piece(st):
    """Midpoint and length of the current chord's next piece (its ends at the fractions ``j / k`` of the chord
    ``a + f c``, the last one at the Verlet point itself, where a cut chord ends); the state with the piece taken
    and whether another piece follows."""
    rx, ry, rz, Px, Py, Pz, Dx, Dy, Dz, hstep, frac, steps, qx, qy, qz, ax, ay, az, cx, cy, cz, piece, last, j, m, \
        kk, cmore, env = st
    bx, by, bz = ax, ay, az
    if j > 0:
        f = chord_fraction(j, kk)
        bx = ray_at(ax, cx, f)
        by = ray_at(ay, cy, f)
        bz = ray_at(az, cz, f)
    ex, ey, ez = rx, ry, rz
    length = last
    if j + 1 < m:
        f = chord_fraction(j + 1, kk)
        ex = ray_at(ax, cx, f)
        ey = ray_at(ay, cy, f)
        ez = ray_at(az, cz, f)
        length = piece
    j += 1
    return (rx, ry, rz, Px, Py, Pz, Dx, Dy, Dz, hstep, frac, steps, qx, qy, qz, ax, ay, az, cx, cy, cz, piece, last,
            j, m, kk, cmore, env), segment_midpoint(bx, ex), segment_midpoint(by, ey), segment_midpoint(bz, ez), \
        length, j < m or cmore


def bent_next(st, r, o, d, ds, lo, inv_h, hi, nfield, force, _a4, _a5, _a6, _a7, _a8, max_steps, k, _i3, _f1, _f2):
    """The next piece: of the current chord, or of a new velocity-Verlet chord when the current one is used up."""
    if st[23] >= st[24]:
        st = _chord(st)
    st, mx, my, mz, length, more = _piece(st)
    return st, True, mx, my, mz, length, more


def bent_next_batch(st, r, o, d, ds, lo, inv_h, hi, nfield, force, _a4, _a5, _a6, _a7, _a8, max_steps, k, _i3,
                    _f1, _f2):
    """Lane 0 of a batch of the batched walk: the piece :func:`bent_fill` left pending, or at the box entry (no
    chord yet) a piece of length 0 at the entry point, which changes nothing (the segment update of a length-0
    segment keeps L and T exactly); the chord is then computed in :func:`bent_fill`, its only call in the batched
    kernel (inlined once: the kernel compiles faster)."""
    if st[23] >= st[24]:
        return st, True, st[0], st[1], st[2], 0.0, True
    st, mx, my, mz, length, more = _piece(st)
    return st, True, mx, my, mz, length, more


def bent_fill(st, _r, _o, _d, ds, _lo, _s1, _s2, _s3, _s4, _s5, _s6, _s7, _s8, _s9, _s10, _s11, _s12, _s13, more, buf,
              n, width):
    """Further pieces into the lanes ``n, n+1, ... < width`` of the batched walk (:mod:`flamespec.transport.walk_batch`:
    rows 0-2 midpoint, row 3 length), across chords; a chord used up is followed at once by the next one, so the
    next batch's lane 0 (:func:`bent_next_batch`) finds a piece pending.  Only without early termination: a batch
    spans chords, so a ray stopped inside it would record a later chord than the one it stopped in.  Returns the
    state, the lanes filled and whether another piece follows.  The signature of
    :func:`flamespec.transport.walk_batch.straight_fill` (the batched walk calls either); the ray and the stepper's
    arrays are not needed here."""
    while more:
        if st[23] >= st[24]:
            st = _chord(st)
        if n >= width:
            break
        st, mx, my, mz, length, more = _piece(st)
        buf[0, n] = mx
        buf[1, n] = my
        buf[2, n] = mz
        buf[3, n] = length
        n += 1
    return st, n, more


def bent_finish(st, r, out_x):
    """Exit point and unit exit direction (the origin and input direction of a ray that missed the box)."""
    out_x[r, 0] = st[0]
    out_x[r, 1] = st[1]
    out_x[r, 2] = st[2]
    qx, qy, qz = st[12], st[13], st[14]
    if st[11] > 0:
        qx, qy, qz = unit3(qx, qy, qz)
    out_x[r, 3] = qx
    out_x[r, 4] = qy
    out_x[r, 5] = qz
