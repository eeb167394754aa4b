"""Direct light from the flame with multiple importance sampling: emission-sampled directions and the BSDF.

The radiance leaving a Lambertian point ``x`` (normal ``n``, reflectance ``rho``) lit by the volume is
``L_o = (rho / pi) integral L_e(w) cos(theta) dw`` with ``L_e(w) = integral_0^{t_hit} j(x + t w) Tr(x, x + t w) dt``
the flame's emission seen along ``w`` up to the first surface (P&P eq. 2 without a background), which the
marcher computes per ray, self-absorption included.  Two strategies sample ``w``:

* **light (next-event estimation toward the flame)**: ``n_L`` points ``y`` drawn with the emission-proportional
  voxel density ``q`` of :class:`~flamespec.render.pathtrace.EmissionSampler`, ``w = (y - x) / |y - x|``, whose
  solid-angle density ``p_L(w) = int q(x + t w) t^2 dt`` is computed exactly (:func:`flamespec.render.nee_pdf.
  direction_pdf`); the density is restricted to the bright voxels and, for points on a plane of the scene,
  weighted by the irradiance kernel ``cos / d^2`` seen from the point's ring about the flame (:class:`MisLight`);
* **BSDF**: one cosine-weighted direction, ``p_B = cos(theta) / pi``; the same ray carries the indirect light
  (the surface it hits, or the background).

Balance heuristic in the multi-sample model (Veach & Guibas 1995): every sample ``w_i`` of either strategy adds
``f L_e(w_i) cos / (n_L p_L(w_i) + p_B(w_i))``, ``f = rho / pi``; the weights sum to 1 in every direction, so the
estimator is unbiased wherever either pdf is positive.  Against the point estimator (``j Tr cos / (r^2 q)`` per
shadow ray) nothing is left to chance along the ray: the variance of the transmittance through a sooty flame and
of the emission within a voxel is gone, and the ``1 / r^2`` blow-up near the flame is tamed by the BSDF samples.

References
----------
Veach, E., Guibas, L. J. (1995), Optimally combining sampling techniques for Monte Carlo rendering, SIGGRAPH 95
(balance heuristic, multi-sample model); Pharr, Jakob & Humphreys (2023), PBR 4th ed., §2.2.2 (MIS), §A.5.3
(cosine-weighted hemisphere); Pegoraro & Parker (2006), P&P eq. 2.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from flamespec.render.nee_pdf import direction_pdf, ray_box_span
from flamespec.transport.grid import GridSpec
from flamespec.transport.medium import coefficients_at
from flamespec.transport.phase import orthonormal_basis
from flamespec.transport.scatter import march_interval

__all__ = ["THIN_VOXEL_TAU", "optical_depth_per_voxel", "shadow_step_fraction", "cosine_directions", "surface_radiance_mis", "light_density", "active_box", "MisLight", "mis_light",
           "triangle_arrays", "T_MIN", "ACTIVE_RELATIVE", "LIGHT_RELATIVE", "PLANE_MIX"]

#: Secondary rays are marched only through the box of voxels whose absorption or emission exceeds this fraction of
#: the medium's largest (plus one voxel): outside it a ray's radiance changes by at most ACTIVE_RELATIVE x (j_max +
#: kappa_max L_max) per metre of skipped path, i.e. ~1e-4 of a ray through the flame (the bound of the camera
#: march's empty-space skipping, transport.march.SKIP_RELATIVE, there 1e-9).
ACTIVE_RELATIVE = 1e-4

#: Secondary rays stop once the transmittance is below this (inside a sooty core): what lies behind changes their
#: radiance by at most T_MIN times the largest source function, and their transmittance by at most T_MIN.
T_MIN = 1e-3


#: Optical depth per voxel (an upper bound over the medium) at or below which shadow and bounce rays march 1 voxel
#: steps; above it 1/2 voxel (benchmarks/results/showcase.md, "Shadow step": the brick wall's candle, bound 0.007,
#: is within 0.01 % at every step from 2 voxels down; the pool fire, bound 0.98, is 2.5 % high at 1 voxel, 0.6 % at 1/2).
THIN_VOXEL_TAU = 0.1


def optical_depth_per_voxel(medium, extinction=None) -> float:
    """Upper bound of the optical depth across one voxel (smallest edge) anywhere in ``medium``, any channel [-].

    sum_a max_x w_a(x) max_{T, c} kappa_a(T, c) x min(dx), plus the largest scattering coefficient of ``extinction``
    (a :class:`~flamespec.transport.scatter.ScatteringSpec`) times its largest spatial weight.
    """
    W, km = medium.weights, medium.tables.kappa_node_max
    tau = sum(float(W[a].max()) * float(km[a].max()) for a in range(W.shape[0]) if W[a].size)
    if extinction is not None:
        wmax = 1.0 if extinction.weight is None else float(np.max(extinction.weight))
        tau += float(np.max(extinction.sigma_s)) * wmax
    return tau * float(np.min(medium.grid.spacing))


def shadow_step_fraction(medium, extinction=None) -> float:
    """The default march step of shadow and bounce rays [fraction of the smallest voxel edge]: 1 where the medium is
    thin per voxel (:data:`THIN_VOXEL_TAU`), else 1/2 (the camera march's step).

    The secondary march is a jittered midpoint rule whose estimate of exp(-tau) is biased high (exp is convex), by
    O(ds^2) and growing with the optical depth per step; a uniform medium has no bias at any step
    (tests/render/test_shadow_step.py).
    """
    return 1.0 if optical_depth_per_voxel(medium, extinction) <= THIN_VOXEL_TAU else 0.5


def cosine_directions(normals, u1, u2):
    """Cosine-weighted directions about unit normals (pdf cos / pi; PBR 4th ed. §A.5.3, Malley's method)."""
    r = np.sqrt(u1)
    ph = 2.0 * np.pi * u2
    z = np.sqrt(np.maximum(0.0, 1.0 - u1))
    t, b = orthonormal_basis(normals)
    d = (r * np.cos(ph))[:, None] * t + (r * np.sin(ph))[:, None] * b + z[:, None] * normals
    return d / np.linalg.norm(d, axis=1, keepdims=True)


def active_box(medium, relative: float = ACTIVE_RELATIVE):
    """(lo, hi) [m] of the voxels that absorb or emit above ``relative`` of the medium's largest, one voxel wider."""
    g = medium.grid
    cx, cy, cz = (g.voxel_centres(i) for i in range(3))
    X, Y, Z = np.meshgrid(cx, cy, cz, indexing="ij")
    k, j = coefficients_at(medium, np.column_stack([X.ravel(), Y.ravel(), Z.ravel()]))
    k, j = k.max(axis=1), j.max(axis=1)
    on = ((k > relative * k.max(initial=0.0)) | (j > relative * j.max(initial=0.0))).reshape(g.shape)
    lo, hi, h = np.asarray(g.bounds_min, float), np.asarray(g.bounds_max, float), np.asarray(g.spacing, float)
    if not on.any():
        return lo, lo
    idx = np.argwhere(on)
    return (np.maximum(lo, lo + (idx.min(axis=0) - 1) * h), np.minimum(hi, lo + (idx.max(axis=0) + 2) * h))


def light_density(sampler) -> np.ndarray:
    """The sampler's volume density q per voxel [m^-3], shape of the grid."""
    return (sampler.prob / (sampler.cdf[-1] * sampler.voxel_volume)).reshape(sampler.shape)


#: The light strategy of the MIS estimator draws only voxels whose density exceeds this fraction of the largest
#: (pool fire: 99.9997 % of the density in a 9 x 9 x 25 box of its 33 x 33 x 48 voxels): the direction pdf's voxel
#: walk then spans that box alone.  Unbiased: the cosine BSDF strategy covers every direction (the balance
#: heuristic's weights still sum to 1 wherever the integrand is positive).
LIGHT_RELATIVE = 1e-6
#: Share of the plain emission density in each plane's densities.
PLANE_MIX = 0.2
#: Oriented planes with their own light densities, at most (the largest by area, both sides).
MAX_PLANES = 16
#: At most this many density values (rows x bright voxels, 64 MB): a large bright box gets fewer planes (or none).
MAX_DENSITY_VALUES = 2 ** 23
#: Ring edges (in units of the flame's RMS radius ``sigma`` about its emission centroid) of the lateral distance of a
#: point from the centroid's foot on its plane; ring b's densities use the distance ``RING_AT[b] sigma``.
RING_EDGES = (1.0, 2.0, 4.0, 8.0, 16.0)
RING_AT = (0.5, 1.5, 3.0, 6.0, 12.0, 24.0)


def triangle_arrays(scene):
    """``(v0, e1, e2)`` (F, 3) of the scene's triangles in :class:`~flamespec.render.geometry.Scene`'s order."""
    tris = [m.vertices[m.faces] for m in scene.meshes]
    t = np.concatenate(tris) if tris else np.zeros((0, 3, 3))
    return t[:, 0], t[:, 1] - t[:, 0], t[:, 2] - t[:, 0]


@dataclass(frozen=True, eq=False)
class MisLight:
    """The MIS light strategy: densities ``q_r`` [m^-3] on the box ``grid`` of the bright voxels (``density`` (R, nx,
    ny, nz)).  Row 0 is the emission sampler's ``q_0``; a point on the oriented plane ``n_k . x = off_k`` of the scene
    at lateral distance ``rho`` (ring b) from the emission centroid ``c`` uses row ``1 + k B + b``:
    ``(1 - PLANE_MIX) q_0 g / sum(q_0 g) + PLANE_MIX q_0`` with ``g = h / (h^2 + rho_b^2)^(3/2)``, ``h = max(0, n_k .
    c_v - off_k)`` the voxel's height above the plane -- ``cos / d^2`` of the irradiance kernel seen from a point
    ``rho_b`` beside the flame's axis, so that the light samples follow ``j cos / d^2`` (a floor point metres away
    rarely draws the flame base it sees at grazing incidence; a wall right behind the flame favours the voxels next
    to it).  Any density is unbiased here: every direction's pdf is evaluated exactly
    (:func:`~flamespec.render.nee_pdf.direction_pdf`).
    """

    grid: GridSpec
    density: np.ndarray
    normals: np.ndarray
    offsets: np.ndarray
    tolerance: float = 0.0
    centroid: tuple = (0.0, 0.0, 0.0)
    sigma: float = 1.0

    def __post_init__(self):
        w = self.density.reshape(self.density.shape[0], -1)
        cdf = np.cumsum(w, axis=1)
        cdf /= cdf[:, -1:]
        object.__setattr__(self, "_flat", (cdf + np.arange(cdf.shape[0])[:, None]).ravel())

    def classes(self, points, normals) -> np.ndarray:
        """The density row of each surface point: its oriented plane's and ring's, or 0."""
        rows = np.zeros(points.shape[0], dtype=np.int64)
        if self.normals.shape[0]:
            on = (normals @ self.normals.T > 1.0 - 1e-9) & \
                (np.abs(points @ self.normals.T - self.offsets) <= self.tolerance)
            hit = np.flatnonzero(on.any(axis=1))
            k = np.argmax(on[hit], axis=1)
            v = points[hit] - np.asarray(self.centroid)
            lat = v - np.sum(v * self.normals[k], axis=1)[:, None] * self.normals[k]
            b = np.searchsorted(np.asarray(RING_EDGES) * self.sigma, np.linalg.norm(lat, axis=1))
            rows[hit] = 1 + k * len(RING_AT) + b
        return rows

    def sample(self, rows, u, rng):
        """Points [m] drawn from the rows' densities (``u`` in [0, 1) picks the voxel, stratified by the caller)."""
        nv = int(np.prod(self.density.shape[1:]))
        k = np.searchsorted(self._flat, rows + u, side="right")
        v = np.clip(k - rows * nv, 0, nv - 1)
        ijk = np.stack(np.unravel_index(v, self.density.shape[1:]), axis=1)
        return np.asarray(self.grid.bounds_min) + (ijk + rng.random((v.size, 3))) * np.asarray(self.grid.spacing)


def mis_light(sampler, scene=None, relative: float = LIGHT_RELATIVE, planes: bool = True) -> MisLight:
    """The MIS light strategy of an :class:`~flamespec.render.pathtrace.EmissionSampler`: voxels below ``relative``
    of the largest probability dropped, the rest renormalised, on the box of the voxels kept; with a ``scene`` (and
    ``planes``) densities per oriented plane of its triangles and ring (:class:`MisLight`)."""
    g = sampler.grid
    lo, h = np.asarray(g.bounds_min, dtype=float), np.asarray(g.spacing, dtype=float)
    keep = sampler.prob > relative * sampler.prob.max(initial=0.0)
    if not keep.any():
        keep = np.ones_like(keep)
    idx = np.argwhere(keep.reshape(sampler.shape))
    i0, i1 = idx.min(axis=0), idx.max(axis=0) + 1
    sub = GridSpec(lo + i0 * h, lo + i1 * h, tuple(int(k) for k in i1 - i0))
    p = np.where(keep, sampler.prob, 0.0).reshape(sampler.shape)[i0[0]:i1[0], i0[1]:i1[1], i0[2]:i1[2]]
    p = p / p.sum()
    vol = float(np.prod(h))
    C = np.stack(np.meshgrid(*[sub.voxel_centres(i) for i in range(3)], indexing="ij"), axis=-1)
    c = np.tensordot(p, C, axes=3)
    sigma = float(np.sqrt(np.sum(p * np.sum((C - c) ** 2, axis=-1)))) or float(np.max(h))
    rows, nrm, off, tol = [p / vol], np.zeros((0, 3)), np.zeros(0), 0.0
    if scene is not None and planes and scene.meshes:
        v0, e1, e2 = triangle_arrays(scene)
        cr = np.cross(e1, e2)
        area = 0.5 * np.linalg.norm(cr, axis=1)
        ok = np.flatnonzero(area > 0)
        n = cr[ok] / (2 * area[ok, None])
        b = scene.bounds
        tol = 1e-7 * max(1.0, float(np.linalg.norm(b[1] - b[0])))
        o = np.sum(n * v0[ok], axis=1)
        _, first, inv = np.unique(np.round(np.column_stack([n, o / (1e3 * tol)]), 6), axis=0, return_index=True,
                                  return_inverse=True)
        fit = (MAX_DENSITY_VALUES // p.size - 1) // (2 * len(RING_AT))
        top = np.argsort(-np.bincount(inv.ravel(), weights=area[ok]))[:max(0, min(MAX_PLANES // 2, fit))]
        nn, oo = n[first[top]], o[first[top]]
        nrm, off = np.concatenate([nn, -nn]), np.concatenate([oo, -oo])
        for k in range(nrm.shape[0]):
            hk = np.maximum(C @ nrm[k] - off[k], 0.0)
            for rb in RING_AT:
                gk = p * hk / (hk * hk + (rb * sigma) ** 2) ** 1.5
                mix = PLANE_MIX * p + (1.0 - PLANE_MIX) * (gk / gk.sum() if gk.sum() > 0 else p)
                rows.append(mix / vol)
    return MisLight(sub, np.ascontiguousarray(np.stack(rows)), nrm, off, tol, c, sigma)


def surface_radiance_mis(tracer, points, normals, albedo, rng, depth: int = 0, record=None, qmc=None) -> np.ndarray:
    """Outgoing radiance (N, nC) of Lambertian points: direct light by light + BSDF MIS, indirect by the BSDF ray.

    ``tracer`` is a :class:`~flamespec.render.pathtrace.PathTracer` (its medium, scene, sampler, light_samples,
    indirect_light_samples, bounces, steps, back end, guide); ``depth`` the bounces already taken.  With a guide
    (:mod:`flamespec.render.guiding`) the BSDF direction is drawn from its mixture ``p_mix`` and weighted by it.
    ``record``: a list that receives ``(points, directions, Y(L_e + Tr L_in) cos / p_mix)`` of the BSDF rays
    (guide training; trained on ``Tr L_in`` alone the guide measured worse on the pool-fire floor, 0.64 vs 0.48
    relative std per pass).  ``qmc``: ``(PassSequence, pixel of each point)`` (:mod:`flamespec.render.qmc`) -- the
    light strata's offsets (base 2) and the cosine direction (bases 3, 5) of the first hit are taken from each pixel's
    rotated Halton sequence over the passes instead of ``rng``.  With ``tracer.patch_lights``
    (:mod:`flamespec.render.patch_lights`) bounce origins also sample bright surface patches, balance-weighted
    against the BSDF ray.
    """
    p = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    nrm = np.asarray(normals, dtype=np.float64).reshape(-1, 3)
    alb = np.asarray(albedo, dtype=np.float64)
    nL = int(tracer.light_samples)
    if depth > 0 and tracer.indirect_light_samples is not None:
        nL = int(tracer.indirect_light_samples)
    n, nC = p.shape[0], tracer.medium.n_channels
    Lo = np.zeros((n, nC))
    live = np.flatnonzero(np.any(alb > 0, axis=1))
    if live.size == 0:
        return Lo
    p, nrm, a = p[live], nrm[live], alb[live]
    m = live.size
    guide = tracer.guide
    lights = getattr(tracer, "patch_lights", None)
    if lights is not None and not (depth < tracer.bounces and depth < lights.depth and tracer.has_geometry):
        lights = None
    U = None
    if qmc is not None and depth == 0:
        seq, pix = qmc
        U = seq.uniforms(np.asarray(pix)[live])                        # (m, nL + 2)
    # the n_L voxel picks of a point are stratified in [0, 1): one per 1/n_L of the emission
    r = rng.random((nL, m)) if U is None else U[:, :nL].T
    u = ((np.arange(nL)[:, None] + r) / nL).ravel()
    light = tracer.mis_light
    cls = light.classes(p, nrm)
    rows = np.concatenate([np.tile(cls, nL), cls])
    y = light.sample(rows[:nL * m], u, rng)
    P = np.concatenate([np.tile(p, (nL, 1)), p])
    N = np.concatenate([np.tile(nrm, (nL, 1)), nrm])
    v = y - P[:nL * m]
    dL = v / np.maximum(np.sqrt(np.einsum("ij,ij->i", v, v)), 1e-300)[:, None]
    dB = (cosine_directions(nrm, rng.random(m), rng.random(m)) if U is None
          else cosine_directions(nrm, U[:, nL], U[:, nL + 1]))
    if guide is not None:
        cells = guide.cells(p)
        ug = rng.random((4, m))
        pick = ug[0] >= guide.alpha[cells]
        if pick.any():
            dB[pick] = guide.sample(cells[pick], ug[1, pick], ug[2, pick], ug[3, pick])
    D = np.concatenate([dL, dB])
    owner = np.concatenate([np.tile(np.arange(m), nL), np.arange(m)])
    cos = np.sum(N * D, axis=1)
    if guide is None:
        pB = np.maximum(cos, 0.0) / np.pi
    else:
        pB = guide.mixture_pdf(cells[owner], N, D)
    pL = direction_pdf(P, D, light.grid, light.density, backend=tracer.backend, rows=rows)
    go = np.flatnonzero(cos > 0)
    o2 = P[go] + tracer.eps * N[go]
    t_end = np.full(go.size, np.inf)
    hit = None
    if tracer.has_geometry:
        hit = tracer.scene.intersect(o2, D[go])
        t_end = hit.t
    ta, tb = ray_box_span(o2, D[go], *tracer.active_box, backend=tracer.backend)
    Le, Tr = march_interval(tracer.medium, o2, D[go], ta, np.minimum(t_end, tb), ds=tracer.shadow_step,
                            offsets=rng.random(go.size),
                            emission=True, extra_extinction=tracer.extinction, backend=tracer.backend,
                            t_min_transmittance=T_MIN)
    wgt = (cos[go] / np.pi) / (nL * pL[go] + pB[go])
    contrib = np.zeros((nL + 1, m, nC))                                 # row r belongs to point r % m
    contrib.reshape(-1, nC)[go] = Le * wgt[:, None]
    direct = contrib.sum(axis=0)
    out = a * direct
    # indirect light along the BSDF ray (rho * Tr * L_in * cos / (pi p_B)): the surface it hits, or the background
    b_rows = np.flatnonzero(go >= nL * m)
    if b_rows.size and (depth < tracer.bounces or record is not None):
        own = owner[go[b_rows]]
        Lin = np.broadcast_to(tracer.background_radiance, (b_rows.size, nC)).copy()
        if hit is not None and depth < tracer.bounces:
            hm = np.flatnonzero(hit.mask[b_rows])
            if hm.size:
                r = b_rows[hm]
                Lin[hm] = surface_radiance_mis(tracer, hit.position[r], hit.normal[r], hit.albedo[r], rng, depth + 1,
                                               record)
        gb = go[b_rows]
        f = (cos[gb] / np.pi) / pB[gb]
        if depth < tracer.bounces:
            fi = f
            if lights is not None and hit is not None:                  # balance heuristic with the patch samples
                hm = np.flatnonzero(hit.mask[b_rows])
                fi = f.copy()
                r = b_rows[hm]
                pp = lights.solid_angle_pdf(hit.tri[r], hit.u[r], hit.v[r], o2[r], hit.position[r])
                fi[hm] = (cos[gb[hm]] / np.pi) / (pB[gb[hm]] + lights.samples * pp)
            out[own] += a[own] * (Tr[b_rows] * Lin) * fi[:, None]
        if record is not None:
            rad = Le[b_rows] + Tr[b_rows] * Lin
            lum = rad[:, 1] if tracer.medium.tables.channel_kind == "xyz" else rad.sum(axis=1)
            record.append((P[gb], D[gb], np.maximum(lum, 0.0) * np.pi * f))
    if lights is not None:
        def bsdf_pdf(rows, d):
            c = np.maximum(np.sum(nrm[rows] * d, axis=1), 0.0)
            return c / np.pi if guide is None else guide.mixture_pdf(cells[rows], nrm[rows], d)
        out += lights.indirect(tracer, p, nrm, a, rng, depth, bsdf_pdf)
    Lo[live] = out
    return Lo
