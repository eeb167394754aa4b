"""Refraction by hot air: the refractive-index field, its gradient, and rays bent through it.

Hot gas is less dense than the air around it, so its refractive index is closer to 1 and light bends
towards the cold air (Pegoraro & Parker 2006, section 3.7 and Fig. 2).  In a medium of slowly varying
index ``n(r)`` a ray obeys the ray equation (eikonal limit of geometrical optics; Born & Wolf, Principles
of Optics, section 3.2, eq. (3.2.2))

    d/ds (n dr/ds) = grad n,

with ``s`` the arc length.  Writing ``P = n dr/ds`` (the optical direction vector, ``|P| = n``) and
changing the parameter to ``t`` with ``dt = ds / n`` turns it into a second-order system with no first
derivative (Sharma, Kumar & Ghatak 1982, eqs. 5-7):

    dr/dt = P,        dP/dt = D(r),       D = n grad n = grad(n^2 / 2).

This is Newton's law with the "force" D, and we integrate it with the velocity-Verlet (leapfrog) scheme,
**second order** in the step (global position error O(h^2)), one evaluation of D per step:

    P_half = P + (h/2) D(r),   r' = r + h P_half,   P' = P_half + (h/2) D(r').

(The first-order scheme of the paper, ``d <- d + grad n ds / n``, is Euler's method for the same
system.)  The step ``h = ds / n(entry)`` makes the chord length ``|r' - r| ~ ds``.  For ``grad n = 0``
the update is ``P' = P`` exactly and the ray is straight.

The radiative transfer along the bent ray uses the same segment update as the straight marcher
(:func:`flamespec.transport.rte.segment_update`, P&P eq. 3 of the paper) on each piece of a chord ``r -> r'``
with the coefficients (:func:`flamespec.transport.medium.coefficients_at`) at the piece's midpoint and its
length as ``ds``.  A chord of ``k h`` (``chord_samples = k``) has ``k`` pieces of ~ds: the RTE samples keep the
step ds while D is looked up once per ``k`` samples, and the path is the Verlet polygon of step ``k h`` (error
O((k h)^2); the default ``k = 4`` was chosen from the error rows of benchmarks/results/refraction_chords.md:
image error <= 2e-5 relative L2 on the candle and the pool fire at resolution 64, three orders below the
step-size error of the default step, exit directions within 6e-5 rad of the ``k = 1`` march).  A ray leaving the grid's box continues in a straight line from its exit point along its
exit direction (``return_exit=True`` hands them to the caller: background, geometry).

Grid quantities
---------------
* ``n`` and ``D`` live at voxel centres and are interpolated trilinearly with the conventions of
  :mod:`flamespec.transport.medium` (clamped to the end centres within half a voxel of the faces).
* ``grad n`` at the nodes: central differences ``(n[i+1] - n[i-1]) / (2 h)`` inside (second order), and the
  second-order one-sided formula ``(-3 n[0] + 4 n[1] - n[2]) / (2 h)`` (mirrored at the far face) at the
  boundary nodes (``numpy.gradient(..., edge_order=2)``); first-order one-sided for an axis of 2 nodes,
  0 on an axis of 1 node.  Both formulas are exact for fields quadratic along the axis.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from flamespec.arrays import readonly
from flamespec.backend import DEFAULT_BACKEND, resolve_backend
from flamespec.errors import ValidationError
from flamespec.transport import grid, interp, rte, verlet
from flamespec.transport.grid import GridSpec
from flamespec.transport.march import validate_rays
from flamespec.transport.march_numpy import resolve_background, resolve_offsets, step_length
from flamespec.transport.medium import Medium
from flamespec.transport.options import DEFAULT_CHORD_SAMPLES, DEFAULT_STEP_FRACTION
from flamespec.transport.walk import RTEUpdate, walk

__all__ = [
    "RefractiveField", "refractive_index_gradient", "refractive_field",
    "interpolate_index", "interpolate_force", "integrate_ray", "march_refractive", "BentSteps",
]


def refractive_index_gradient(n_grid, grid: GridSpec) -> np.ndarray:
    """Gradient of the refractive index at the voxel centres, by finite differences.

    Central differences in the interior (second order) and second-order one-sided differences at the
    boundary nodes (``numpy.gradient(edge_order=2)``); an axis of 2 nodes uses the first-order difference,
    an axis of 1 node gives 0.

    Parameters
    ----------
    n_grid : array_like, shape (nx, ny, nz)
        Refractive index at the voxel centres (dimensionless).
    grid : GridSpec
        The grid (voxel spacing [m]).

    Returns
    -------
    ndarray, shape (nx, ny, nz, 3)
        ``grad n`` [m^-1].

    References
    ----------
    Fornberg, B. (1988). Generation of finite difference formulas on arbitrarily spaced grids. Math. Comp.
    51, 699-706 (the central and one-sided second-order stencils).
    """
    n = np.asarray(n_grid, dtype=np.float64)
    if n.shape != grid.shape:
        raise ValidationError(f"n_grid has shape {n.shape}, grid is {grid.shape}")
    h = grid.spacing
    out = np.zeros(n.shape + (3,))
    for ax in range(3):
        m = n.shape[ax]
        if m >= 3:
            out[..., ax] = np.gradient(n, h[ax], axis=ax, edge_order=2)
        elif m == 2:
            out[..., ax] = np.gradient(n, h[ax], axis=ax, edge_order=1)
    return out


@dataclass(frozen=True)
class RefractiveField:
    """Refractive index on a grid with the "force" ``D = n grad n`` of the ray equation at the nodes.

    Attributes
    ----------
    grid : GridSpec
    n : ndarray, shape (nx, ny, nz)
        Refractive index (dimensionless).
    force : ndarray, shape (nx, ny, nz, 3)
        ``D = n grad n = grad(n^2/2)`` [m^-1] (``grad n`` from :func:`refractive_index_gradient`).
    """

    grid: GridSpec
    n: np.ndarray
    force: np.ndarray

    def __post_init__(self):
        n = readonly(self.n, np.float64)
        D = readonly(self.force, np.float64)
        if n.shape != self.grid.shape or D.shape != self.grid.shape + (3,):
            raise ValidationError(f"RefractiveField shapes {n.shape}, {D.shape} do not match grid {self.grid.shape}")
        if not np.all(np.isfinite(n)) or np.any(n <= 0):
            raise ValidationError("refractive index must be finite and > 0")
        if not np.all(np.isfinite(D)):
            raise ValidationError("refractive force field must be finite")
        object.__setattr__(self, "n", n)
        object.__setattr__(self, "force", D)


def refractive_field(n_grid, grid: GridSpec) -> RefractiveField:
    """Build a :class:`RefractiveField` from the index at the voxel centres (``D = n grad n`` node-wise).

    Parameters
    ----------
    n_grid : array_like, shape (nx, ny, nz)
        Refractive index (dimensionless), e.g. from :func:`flamespec.optics.refractive_index.refractive_index_grid`.
    grid : GridSpec

    Returns
    -------
    RefractiveField

    References
    ----------
    Sharma, A., Kumar, D. V., Ghatak, A. K. (1982). Tracing rays through graded-index media: a new method.
    Appl. Opt. 21, 984-987, eq. 7 (D = n grad n).
    """
    n = np.asarray(n_grid, dtype=np.float64)
    g = refractive_index_gradient(n, grid)
    return RefractiveField(grid=grid, n=n, force=n[..., None] * g)


def interpolate_index(field: RefractiveField, points) -> np.ndarray:
    """Trilinear refractive index at points [m], shape (N,) (clamped to the end centres near the faces)."""
    p = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    return interp.trilinear_field(field.n, *interp.grid_cells(field.grid, p))


def interpolate_force(field: RefractiveField, points) -> np.ndarray:
    """Trilinear ``D = n grad n`` [m^-1] at points [m], shape (N, 3)."""
    p = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    i0, i1, j0, j1, k0, k1, fx, fy, fz = interp.grid_cells(field.grid, p)
    return interp.trilinear_field(field.force, i0, i1, j0, j1, k0, k1, fx[:, None], fy[:, None], fz[:, None])


def integrate_ray(field: RefractiveField, origins, directions, h, n_steps: int):
    """Integrate the ray equation with velocity Verlet for a fixed number of steps (no box clipping).

    Parameters
    ----------
    field : RefractiveField
    origins : array_like, shape (N, 3)
        Start points [m].
    directions : array_like, shape (N, 3)
        Unit start directions.
    h : float
        Step in the parameter ``t`` (``dt = ds / n``) [m].
    n_steps : int
        Number of steps.

    Returns
    -------
    positions : ndarray, shape (n_steps + 1, N, 3)
        ``r(k h)`` [m].
    P : ndarray, shape (N, 3)
        Final optical direction vector ``n dr/ds``.

    References
    ----------
    Sharma, Kumar & Ghatak (1982), Appl. Opt. 21, 984 (the t-parametrised ray equation); Verlet, L. (1967).
    Phys. Rev. 159, 98 (the second-order scheme).
    """
    r = np.array(origins, dtype=np.float64).reshape(-1, 3)
    d = np.asarray(directions, dtype=np.float64).reshape(-1, 3)
    P = verlet.optical_direction(interpolate_index(field, r)[:, None], d)
    D = interpolate_force(field, r)
    out = np.empty((int(n_steps) + 1,) + r.shape)
    out[0] = r
    hh = float(h)
    for k in range(int(n_steps)):
        Ph = verlet.verlet_kick(P, D, hh)
        r = verlet.verlet_drift(r, Ph, hh)
        D = interpolate_force(field, r)
        P = verlet.verlet_kick(Ph, D, hh)
        out[k + 1] = r
    return out, P


# ----------------------------------------------------------------------------------------------------------
# the march
# ----------------------------------------------------------------------------------------------------------
class BentSteps:
    """The stepper of bent rays for :func:`flamespec.transport.walk.walk`: velocity-Verlet chords
    (:mod:`flamespec.transport.verlet`; Verlet 1967) from the box entry, the first of ``u h``, the others of
    ``k h`` (``h = ds / n(entry)``, ``k = chord_samples``), each sampled at ``k`` equal pieces
    (:func:`flamespec.transport.verlet.chord_count`); a chord leaving the box is cut at its face (slab test,
    :func:`flamespec.transport.grid.ray_box_intersection`) and the ray leaves along ``P_half``.  Records exit
    points and directions (``exit_p``, ``exit_d``: the Verlet point and direction of the chord a ray stopped in)."""

    def __init__(self, field, o, d, t0, t1, u, ds, max_steps, chord_samples=1):
        self.field, self.o, self.d, self.t0, self.t1, self.u = field, o, d, t0, t1, u
        self.ds, self.max_steps, self.k = float(ds), int(max_steps), int(chord_samples)
        self.lo, self.hi = field.grid.bounds_min, field.grid.bounds_max
        self.exit_p = o.copy()
        self.exit_d = d.copy()

    def start(self):
        idx = np.flatnonzero(self.t1 > self.t0)
        r = grid.ray_at(self.o[idx], self.d[idx], self.t0[idx, None])
        nr = interpolate_index(self.field, r)
        P = verlet.optical_direction(nr[:, None], self.d[idx])
        hstep = verlet.parameter_step(self.ds, nr)           # per-ray parameter step
        z = np.zeros(idx.size, dtype=np.int64)
        # the first step is u h (may be 0: an empty segment), one piece; then k h in k pieces
        return idx, dict(r=r, P=P, D=interpolate_force(self.field, r), h=hstep, frac=self.u[idx].copy(), steps=z,
                         q=P.copy(), a=r.copy(), c=np.zeros_like(r), piece=np.zeros(idx.size), last=np.zeros(idx.size), j=z.copy(),
                         m=z.copy(), kk=np.ones(idx.size, dtype=np.int64), more=np.ones(idx.size, dtype=bool))

    def _chord(self, s, sel):
        """The next Verlet chord of the rays ``sel`` (state ``s``, updated in place)."""
        r, P, D, kk = s["r"][sel], s["P"][sel], s["D"][sel], s["kk"][sel]
        hh = (s["frac"][sel] * s["h"][sel])[:, None]
        Ph = verlet.verlet_kick(P, D, hh)
        r_new = verlet.verlet_drift(r, Ph, hh)
        outside = np.any((r_new < self.lo) | (r_new > self.hi), axis=1)
        c = r_new - r
        piece = verlet.chord_piece(verlet.norm3(c[:, 0], c[:, 1], c[:, 2]), kk)
        last = piece.copy()
        m = kk.copy()
        tfh = hh.copy()
        if np.any(outside):
            # cut the chord at the box face: parameter in [0, 1] along r -> r_new; the full pieces before the
            # face, then the one cut there
            ro, co, ko = r[outside], c[outside], kk[outside]
            _, tf = grid.ray_box_intersection(self.lo, self.hi, ro, co)
            tf = np.clip(tf, 0.0, 1.0)
            tfh[outside] = tf[:, None] * hh[outside]
            r_new[outside] = grid.ray_at(ro, co, tf[:, None])
            mo = verlet.chord_count(tf, ko).astype(np.int64)
            b = np.where((mo > 1)[:, None], grid.ray_at(ro, co, verlet.chord_fraction(mo - 1, ko)[:, None]), ro)
            e = r_new[outside] - b
            m[outside] = mo
            last[outside] = verlet.norm3(e[:, 0], e[:, 1], e[:, 2])
        D_new = interpolate_force(self.field, r_new)
        P_new = verlet.verlet_kick(Ph, D_new, hh)
        s["steps"][sel] += m
        # the exit direction if the ray stops here; a ray leaving the box leaves with the P of a Verlet step of the
        # cut length (both kicks of that step; the chord itself is the uncut step's, cut at the face)
        P_cut = verlet.verlet_kick(verlet.verlet_kick(P, D, tfh), D_new, tfh)
        s["q"][sel] = np.where(outside[:, None], P_cut, P_new)
        s["more"][sel] = ~outside & (s["steps"][sel] < self.max_steps)
        s["a"][sel], s["c"][sel], s["r"][sel], s["P"][sel], s["D"][sel] = r, c, r_new, P_new, D_new
        s["piece"][sel], s["last"][sel], s["m"][sel], s["j"][sel] = piece, last, m, 0
        s["frac"][sel], s["kk"][sel] = float(self.k), self.k

    def next(self, idx, state):
        s = state
        sel = np.flatnonzero(s["j"] >= s["m"])
        if sel.size:
            self._chord(s, sel)
        j, m, kk, a, c = s["j"], s["m"], s["kk"], s["a"], s["c"]
        b = np.where((j > 0)[:, None], grid.ray_at(a, c, verlet.chord_fraction(j, kk)[:, None]), a)
        inner = j + 1 < m
        e = np.where(inner[:, None], grid.ray_at(a, c, verlet.chord_fraction(j + 1, kk)[:, None]), s["r"])
        s["j"] = j + 1
        return s, rte.segment_midpoint(b, e), np.where(inner, s["piece"], s["last"]), (s["j"] < m) | s["more"]

    @staticmethod
    def keep(state, mask):
        return {key: v[mask] for key, v in state.items()}

    def finish(self, idx, state, mask):
        if np.any(mask):
            r, q = state["r"][mask], state["q"][mask]
            self.exit_p[idx[mask]] = r
            self.exit_d[idx[mask]] = np.stack(verlet.unit3(q[:, 0], q[:, 1], q[:, 2]), axis=1)


def march_refractive(medium: Medium, field, origins, directions, *, step_fraction: float = DEFAULT_STEP_FRACTION,
                     jitter: bool = True, seed=0, offsets=None, background=None,
                     t_min_transmittance: float = 0.0, max_steps: int | None = None, return_exit: bool = True,
                     backend: str = DEFAULT_BACKEND, chord_samples: int = DEFAULT_CHORD_SAMPLES):
    """March rays through an absorbing-emitting medium along paths bent by the refractive index.

    Scheme (module docstring): rays go straight to the grid's box, then velocity-Verlet steps of
    ``k h``, ``h = ds / n(entry)`` with ``ds = step_fraction * min(voxel spacing)``, the first one of
    ``u h`` (per-ray jitter ``u`` in [0, 1), as the straight marcher); each chord is cut into ``k`` pieces (the
    first into one) and on each piece the segment update of P&P eq. 3 with the coefficients at its midpoint; the
    chord that leaves the box is cut at the box face (its pieces up to the face, the last one cut there).

    Parameters
    ----------
    medium : Medium
        Fields and tables (coefficients).
    field : RefractiveField or array_like, shape (nx, ny, nz)
        Refractive index on the medium's grid (an array is turned into a field by :func:`refractive_field`).
    origins : array_like, shape (N, 3)
        Ray origins [m] (outside or inside the box).
    directions : array_like, shape (N, 3)
        Unit ray directions.
    step_fraction, jitter, seed, offsets, background, t_min_transmittance
        As :func:`flamespec.transport.march_numpy.march_numpy`.
    max_steps : int, optional
        Safety cap on samples per ray (default 50 x box diagonal / ds); rays hitting it stop where they are.
    chord_samples : int
        Samples per velocity-Verlet chord, ``k`` >= 1 (the force D looked up once per ``k`` samples; the path is
        the Verlet polygon of step ``k h``, second order in it); default :data:`flamespec.transport.options.DEFAULT_CHORD_SAMPLES`.
    return_exit : bool
        Also return the exit points and directions.
    backend : {"auto", "numpy", "numba"}
        "numpy": the reference (:func:`flamespec.transport.walk.walk` with :class:`BentSteps`); "auto" (default,
        :data:`flamespec.backend.DEFAULT_BACKEND`) / "numba":
        :func:`flamespec.transport.refractive_numba.march_refractive_numba` (the same walk compiled: same chords,
        interpolation and Verlet update, ray by ray; equal to rounding) when numba imports, else numpy.

    Returns
    -------
    radiance : ndarray, shape (N, nC)
        Radiance at the origins [units of emission * m], including ``transmittance * background``.
    transmittance : ndarray, shape (N, nC)
        Transmittance of the medium along the bent path.
    exit_points : ndarray, shape (N, 3)
        Where each ray leaves the box [m] (the origin for rays that miss it).  Only with ``return_exit``.
    exit_directions : ndarray, shape (N, 3)
        Unit direction after the box (the input direction for misses).  Only with ``return_exit``.

    References
    ----------
    Pegoraro & Parker (2006), sections 3.7 and 4, P&P eq. 3; Born, M., Wolf, E., Principles of Optics,
    section 3.2 (ray equation).
    """
    if not isinstance(field, RefractiveField):
        field = refractive_field(field, medium.grid)
    if field.grid.shape != medium.grid.shape or not (
            np.array_equal(field.grid.bounds_min, medium.grid.bounds_min)
            and np.array_equal(field.grid.bounds_max, medium.grid.bounds_max)):
        raise ValidationError("the refractive field must be on the medium's grid")
    o, d = validate_rays(origins, directions)
    n_rays = o.shape[0]
    ds = step_length(medium, step_fraction)
    u = resolve_offsets(n_rays, jitter, seed, offsets)
    bg = resolve_background(background, medium.n_channels)
    t_min = float(t_min_transmittance)
    g = medium.grid
    if max_steps is None:
        max_steps = int(50 * np.linalg.norm(g.extent) / ds) + 10

    k = int(chord_samples)
    if k != chord_samples or k < 1:
        raise ValidationError(f"chord_samples must be an integer >= 1, got {chord_samples}")

    if resolve_backend(backend) == "numba":
        try:
            from flamespec.transport.refractive_numba import march_refractive_numba
        except ImportError:
            march_refractive_numba = None
        if march_refractive_numba is not None:
            L, Tacc, exit_p, exit_d = march_refractive_numba(medium, field, o, d, None, None, u, ds, bg, t_min,
                                                             int(max_steps), chord_samples=k)
            if return_exit:
                return L, Tacc, exit_p, exit_d
            return L, Tacc
    t0, t1 = g.ray_box(o, d)
    stepper = BentSteps(field, o, d, t0, t1, u, ds, max_steps, k)
    op = RTEUpdate(medium, n_rays, t_min)
    walk(stepper, op)
    L = rte.add_background(op.L, op.T, bg)
    if return_exit:
        return L, op.T, stepper.exit_p, stepper.exit_d
    return L, op.T
