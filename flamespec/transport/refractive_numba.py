"""Fast bent-ray march: :func:`flamespec.transport.refractive.march_refractive`, compiled.

The one traversal of :mod:`flamespec.transport.walk_numba` with the ``bent`` stepper (the compiled form of
:class:`flamespec.transport.refractive.BentSteps`): the same chords and the same formulas, ray by ray (the numpy
reference advances all rays together, step by step; here each ray runs its own loop, parallel over rays):

* start at the box entry ``r = o + t_near d`` with ``P = n(r) d``, ``D = D(r)`` and the parameter step
  ``h = ds / n(r)``; the first step is ``u h`` (per-ray jitter), the others ``k h`` (``k = chord_samples``);
* velocity Verlet (Sharma, Kumar & Ghatak 1982; Verlet 1967; :mod:`flamespec.transport.verlet`);
* a chord ``r -> r'`` leaving the box is cut at the box face (the slab test
  :func:`flamespec.transport.grid.slab_axis`; Williams et al. 2005), and the ray exits along ``P_half``;
* on each of a chord's ``k`` pieces the segment update of P&P eq. 3 with the coefficients at the piece's
  midpoint and its length (the per-segment operations of the straight marcher);
* without early termination the samples go 8 at a time through the vectorised lane loops of
  :mod:`flamespec.transport.walk_batch` (a batch spanning chords), as in the straight march: the same pieces and
  formulas, equal to the generic walk to rounding.

The interface (validation, step, offsets, background, box entry, step cap) stays in
:func:`~flamespec.transport.refractive.march_refractive`, which calls :func:`march_refractive_numba`.
"""

from __future__ import annotations

import numpy as np

from flamespec.transport.march_numba import (medium_arguments, operation_arguments, ray_box_numba, run_walk,
                                            use_parallel)
from flamespec.transport.options import DEFAULT_CHORD_SAMPLES

__all__ = ["march_refractive_numba"]


def march_refractive_numba(medium, field, o, d, t0, t1, u, ds: float, bg, t_min: float, max_steps: int,
                           parallel=None, kernels=None, chord_samples: int = DEFAULT_CHORD_SAMPLES, batched=None):
    """The bent-ray march of :func:`flamespec.transport.refractive.march_refractive` for prepared inputs.

    Parameters
    ----------
    medium : Medium
    field : RefractiveField
        On the medium's grid (checked by the caller).
    o, d : ndarray, shape (N, 3)
        Validated ray origins [m] and unit directions.
    t0, t1 : ndarray, shape (N,), or None
        Box entry and exit parameters of the straight rays [m] (no march where ``t1 <= t0``); None: computed here
        (by the straight march's compiled box test, :func:`flamespec.transport.march_numba.ray_box_numba`, which also
        gives the rays' locality order).
    u : ndarray, shape (N,)
        Jitter offsets in [0, 1).
    ds : float
        Step [m] (chord length ~ ds).
    bg : ndarray, shape (nC,)
        Background radiance.
    t_min : float
        Early-termination threshold (0 = never).
    max_steps : int
        Samples per ray at most.
    chord_samples : int
        Samples per velocity-Verlet chord (:mod:`flamespec.transport.walk_bent`; 1: a chord per sample).
    batched : bool or None
        The block walk of :mod:`flamespec.transport.walk_batch` (samples 8 at a time, a batch spanning chords);
        None (default) or True: batched without early termination (``t_min == 0``), serial and parallel walks
        alike (one kernel per mode); with termination always the generic walk (a ray stopped inside a batch that
        spans chords would record a later chord than the one it stopped in).
    parallel : bool, optional
        Parallel over rays; None = :func:`flamespec.transport.march_numba.use_parallel` decides.
    kernels : flamespec.transport.kernels.Factory, optional
        Build the kernels with this factory; default the cached one.

    Returns
    -------
    radiance, transmittance : ndarray, shape (N, nC)
        Radiance including ``transmittance * background``, and the transmittance of the bent path.
    exit_points, exit_directions : ndarray, shape (N, 3)
        Box exit point [m] and unit direction after the box (origin and input direction for misses).

    References
    ----------
    Pegoraro & Parker (2006), sections 3.7 and 4, P&P eq. 3; Sharma, Kumar & Ghatak (1982), Appl. Opt. 21, 984;
    Verlet (1967), Phys. Rev. 159, 98.
    """
    o = np.ascontiguousarray(o, dtype=np.float64)
    g = medium.grid
    dummy = np.zeros(1)
    step = (g.bounds_max, np.ascontiguousarray(field.n, dtype=np.float64)[..., None],
            np.ascontiguousarray(field.force, dtype=np.float64), dummy, dummy, dummy, dummy, dummy,
            int(max_steps), int(chord_samples), 0, 0.0, 0.0)
    nC = medium.n_channels
    op = operation_arguments(nC, t_min=t_min)
    batched = (batched is None or batched) and t_min == 0.0
    order = None
    if t0 is None or t1 is None:   # the straight march's compiled box test, with its ray order
        t0, t1, order = ray_box_numba(g, o, d, kernels)
    L, T, x = run_walk("bent", o, d, t0, t1, u, ds, bg, medium_arguments(medium), step, op, 6,
                       parallel=use_parallel(o.shape[0], parallel), xyz=nC == 3, kernels=kernels, batched=batched,
                       order=order)
    return L, T, np.ascontiguousarray(x[:, :3]), np.ascontiguousarray(x[:, 3:])
