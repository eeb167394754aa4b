"""Bright surfaces as secondary lights: area sampling of lit patches for the first bounce, combined with the BSDF ray.

The indirect light at a Lambertian point ``x`` (normal ``n``, reflectance ``rho``) is, in area form over the scene's
surfaces ``A`` (``y`` with normal ``n_y``, ``d = |y - x|``, ``V`` visibility, ``Tr`` the medium's transmittance),

    L_ind(x) = (rho / pi) integral_A L_o(y) Tr(x, y) V(x, y) cos(theta_x) cos(theta_y) / d^2 dA(y),

``L_o(y)`` the radiance leaving ``y`` toward ``x`` (its own direct light from the flame, and further bounces).  The
cosine-weighted BSDF ray of :mod:`flamespec.render.nee` samples it with the solid-angle density ``p_B(w) = cos / pi``;
when a small patch of floor under a pool fire outshines the rest of a room, the few BSDF rays that find it make
heavy-tailed noise.  Here a second strategy draws points on the surfaces with an area density ``p_A(y)``
proportional to an estimate of each patch's outgoing power (a pre-pass: ``L_o`` at one point of each patch, NEE to
the flame, times the patch's area), mixed with the uniform area density (defensive sampling, Hesterberg 1995); the
solid-angle density of the direction toward ``y`` is ``p_P(w) = p_A(y) d^2 / |cos(theta_y)|`` (the change of
variables ``dw = |cos(theta_y)| dA / d^2``, e.g. Shirley et al. 1996; PBR 4th ed. §4.2.3).  Both strategies are
combined by the balance heuristic in the multi-sample model (Veach & Guibas 1995): with ``n_P`` patch samples per
point, every sample -- the BSDF ray that hits ``y`` and each visible patch point -- adds

    rho Tr(x, y) L_o(y) (cos(theta_x) / pi) / (p_B(w) + n_P p_P(w)),

the weights summing to 1 at every ``y`` with a positive integrand; a patch point hidden from ``x`` (shadow ray to it
blocked) adds 0, which is its integrand's value (``V = 0``), and a BSDF ray that leaves the scene keeps its weight 1
(``p_P = 0`` there).  The pre-pass only shapes a pdf: its noise costs variance, never bias.  ``L_o(y)`` is the
existing estimator at ``y`` one bounce deeper (:func:`~flamespec.render.nee.surface_radiance_mis`), the segment
``x -> y`` marched for the transmittance only (the medium's emission on it belongs to the direct light).

Patches: each triangle ``v0 + u e1 + v e2`` is cut into ``n^2`` congruent sub-triangles of area ``A / n^2`` in its
barycentric ``(u, v)`` (rows ``i = floor(u n)``, ``j = floor(v n)``, "up" or "down" by ``frac(u n) + frac(v n)``),
``n`` chosen per triangle for patches of about equal area; a point uniform in a sub-triangle's ``(u, v)`` is uniform
in its area (the map is affine).  Slots ``2 n^2`` per triangle (half of them outside the triangle, probability 0).

References
----------
Veach, E., Guibas, L. J. (1995), Optimally combining sampling techniques for Monte Carlo rendering, SIGGRAPH 95;
Shirley, P., Wang, C., Zimmerman, K. (1996), Monte Carlo techniques for direct lighting calculations, ACM TOG 15(1)
(area sampling of luminaires, the d^2 / cos conversion); Hesterberg, T. (1995), Weighted average importance
sampling and defensive mixture distributions, Technometrics 37(2); Pharr, Jakob & Humphreys (2023), PBR 4th ed.,
§4.2.3, §A.5 (uniform triangle sampling).
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from flamespec.errors import ValidationError
from flamespec.render.nee import T_MIN, surface_radiance_mis, triangle_arrays
from flamespec.render.nee_pdf import ray_box_span
from flamespec.transport.scatter import march_interval

__all__ = ["PatchLights", "build_patch_lights", "with_patch_lights", "triangle_arrays", "PATCHES", "DEFENSIVE"]

#: Patches over the whole scene (about equal area each).
PATCHES = 32768
#: Share of the uniform area density in the patch distribution (defensive mixture).
DEFENSIVE = 0.2


@dataclass(frozen=True, eq=False)
class PatchLights:
    """A discrete distribution over the patches of a scene's triangles, sampled by area within each patch.

    Attributes
    ----------
    v0, e1, e2 : ndarray (F, 3)
        The triangles [m].
    n_sub : ndarray (F,) int
        Subdivisions per edge (``n^2`` patches of area ``A_f / n^2``).
    first : ndarray (F,) int
        First slot of each triangle (``2 n^2`` slots each: row ``i``, column ``j``, up/down).
    prob : ndarray (n_slots,)
        Probability of each slot (sums to 1; 0 for slots outside their triangle).
    samples : int
        Patch samples per bounce origin (``n_P``).
    depth : int
        Patch sampling at bounce origins of depth < ``depth`` (1: the surfaces seen by the camera).
    """

    v0: np.ndarray
    e1: np.ndarray
    e2: np.ndarray
    n_sub: np.ndarray
    first: np.ndarray
    prob: np.ndarray
    samples: int = 1
    depth: int = 1

    def __post_init__(self):
        if self.samples < 1 or self.depth < 1:
            raise ValidationError("patch samples and depth must be >= 1")
        cr = np.cross(self.e1, self.e2)
        ln = np.linalg.norm(cr, axis=1)
        object.__setattr__(self, "_normal", cr / np.where(ln > 0, ln, 1.0)[:, None])
        area = np.zeros(self.prob.size)
        tri, _, _, _, ok = self._slots()
        area[ok] = (0.5 * ln / self.n_sub.astype(float) ** 2)[tri[ok]]
        object.__setattr__(self, "_area", area)
        if np.any(self.prob[area == 0] != 0) or not np.isclose(self.prob.sum(), 1.0):
            raise ValidationError("patch probabilities must sum to 1 and vanish outside the triangles")
        object.__setattr__(self, "_cdf", np.cumsum(self.prob))

    def _slots(self, slots=None):
        """``(tri, i, j, down, inside)`` of slots (all when None)."""
        s = np.arange(self.prob.size) if slots is None else np.asarray(slots, dtype=np.int64)
        tri = np.searchsorted(self.first, s, side="right") - 1
        n = self.n_sub[tri]
        loc = s - self.first[tri]
        down, ij = loc % 2, loc // 2
        i, j = ij // n, ij % n
        return tri, i, j, down, (i + j + down) <= n - 1

    @property
    def slot_area(self) -> np.ndarray:
        """Area of each slot [m^2] (0 outside the triangles)."""
        return self._area

    @property
    def face_normal(self) -> np.ndarray:
        return self._normal

    def slot_of(self, tri, u, v) -> np.ndarray:
        """The slot holding the points of barycentrics ``(u, v)`` on triangles ``tri``."""
        tri = np.asarray(tri, dtype=np.int64)
        n = self.n_sub[tri]
        a, b = np.asarray(u, dtype=float) * n, np.asarray(v, dtype=float) * n
        i = np.clip(np.floor(a).astype(np.int64), 0, n - 1)
        j = np.clip(np.floor(b).astype(np.int64), 0, n - 1)
        j = np.minimum(j, n - 1 - i)                                   # rounding at the far edge
        down = ((a - i) + (b - j) > 1.0) & (i + j <= n - 2)
        return self.first[tri] + (i * n + j) * 2 + down

    def area_pdf(self, tri, u, v) -> np.ndarray:
        """``p_A`` [m^-2] at surface points (triangle, barycentrics)."""
        s = self.slot_of(tri, u, v)
        return self.prob[s] / np.where(self._area[s] > 0, self._area[s], np.inf)

    def sample(self, n: int, rng):
        """``n`` points: ``(tri, u, v, p_A [m^-2], points [m])`` -- a slot by its probability, uniform within it."""
        s = np.minimum(np.searchsorted(self._cdf, rng.random(n) * self._cdf[-1], side="right"), self.prob.size - 1)
        tri, i, j, down, _ = self._slots(s)
        r1, r2 = rng.random(n), rng.random(n)
        sq = np.sqrt(r1)
        a, b = sq * (1.0 - r2), sq * r2                                # uniform in the unit right triangle
        a = np.where(down == 1, 1.0 - a, a)
        b = np.where(down == 1, 1.0 - b, b)
        nf = self.n_sub[tri].astype(float)
        u, v = (i + a) / nf, (j + b) / nf
        y = self.v0[tri] + u[:, None] * self.e1[tri] + v[:, None] * self.e2[tri]
        return tri, u, v, self.prob[s] / self._area[s], y

    def solid_angle_pdf(self, tri, u, v, origins, points) -> np.ndarray:
        """``p_P(w) = p_A(y) d^2 / |cos(theta_y)|`` [sr^-1] of the directions from ``origins`` to surface ``points``."""
        w = np.asarray(points) - np.asarray(origins)
        d2 = np.sum(w * w, axis=1)
        cy = np.abs(np.sum(self._normal[tri] * w, axis=1)) / np.sqrt(np.maximum(d2, 1e-300))
        pa = self.area_pdf(tri, u, v)
        return np.where(cy > 0, pa * d2 / np.where(cy > 0, cy, 1.0), 0.0)

    def indirect(self, tracer, points, normals, albedo, rng, depth: int, bsdf_pdf) -> np.ndarray:
        """The patch samples' share of the indirect light (m, nC) at bounce origins (rho applied).

        ``bsdf_pdf(rows, directions)``: the BSDF strategy's solid-angle density at the points ``rows``.
        """
        m, k = points.shape[0], int(self.samples)
        nC = tracer.medium.n_channels
        out = np.zeros((m, nC))
        rows = np.tile(np.arange(m), k)
        tri, u, v, pa, y = self.sample(m * k, rng)
        o = points[rows] + tracer.eps * normals[rows]
        w = y - o
        d = np.sqrt(np.sum(w * w, axis=1))
        w /= np.maximum(d, 1e-300)[:, None]
        cx = np.sum(normals[rows] * w, axis=1)
        cy = np.abs(np.sum(self._normal[tri] * w, axis=1))
        go = np.flatnonzero((cx > 0) & (cy > 0) & (d > 2 * tracer.eps))
        if go.size and tracer.has_geometry:
            go = go[~tracer.scene.occluded(o[go], w[go], d[go] - 2 * tracer.eps)]
        if not go.size:
            return out
        ta, tb = ray_box_span(o[go], w[go], *tracer.active_box, backend=tracer.backend)
        _, Tr = march_interval(tracer.medium, o[go], w[go], ta, np.minimum(d[go], tb), ds=tracer.shadow_step,
                               offsets=rng.random(go.size), emission=False, extra_extinction=tracer.extinction,
                               backend=tracer.backend, t_min_transmittance=T_MIN)
        lit = np.flatnonzero(np.any(Tr > 0, axis=1))
        go, Tr = go[lit], Tr[lit]
        if not go.size:
            return out
        h = tracer.scene.shading(o[go], w[go], d[go], tri[go], u[go], v[go])     # normal turned toward x
        Lo = surface_radiance_mis(tracer, h.position, h.normal, h.albedo, rng, depth + 1)
        pp = pa[go] * d[go] ** 2 / cy[go]
        wgt = (cx[go] / np.pi) / (bsdf_pdf(rows[go], w[go]) + k * pp)
        val = albedo[rows[go]] * Tr * Lo * wgt[:, None]
        for c in range(nC):
            out[:, c] = np.bincount(rows[go], weights=val[:, c], minlength=m)
        return out


def _pre_pass_variant(tracer, **kw):
    """``tracer`` with fields replaced, keeping its cached light sampler (no rebuild)."""
    t = replace(tracer, **kw)
    sampler = tracer.sampler
    object.__setattr__(t, "_sampler", sampler)
    return t


def build_patch_lights(tracer, *, patches: int = PATCHES, light_samples: int = 4, defensive: float = DEFENSIVE,
                       samples: int = 1, depth: int = 1, seed: int = 0, max_sub: int = 512) -> PatchLights | None:
    """Patch lights of ``tracer``'s scene from a pre-pass: at one random point of every patch (its normal turned
    toward the flame's emission centroid) the direct light by NEE + MIS (``light_samples``, no bounce); the slot
    weights ``max(Y, 0) x area`` normalised, mixed with ``defensive`` of the area distribution.  None without
    geometry or light."""
    if not tracer.has_geometry or not 0.0 < defensive <= 1.0:
        if tracer.has_geometry:
            raise ValidationError("defensive share must be in (0, 1]")
        return None
    v0, e1, e2 = triangle_arrays(tracer.scene)
    area_t = 0.5 * np.linalg.norm(np.cross(e1, e2), axis=1)
    tot = area_t.sum()
    n_sub = np.clip(np.ceil(np.sqrt(patches * area_t / tot)), 1, max_sub).astype(np.int64)
    first = np.concatenate([[0], np.cumsum(2 * n_sub ** 2)[:-1]])
    nslot = int(2 * np.sum(n_sub ** 2))
    area0 = np.zeros(nslot)
    tri_s = np.repeat(np.arange(n_sub.size), 2 * n_sub ** 2)
    loc = np.arange(nslot) - first[tri_s]
    n = n_sub[tri_s]
    down, ij = loc % 2, loc // 2
    inside = (ij // n + ij % n + down) <= n - 1
    area0[inside] = (area_t / n_sub.astype(float) ** 2)[tri_s[inside]]
    uniform = PatchLights(v0, e1, e2, n_sub, first, area0 / area0.sum(), samples, depth)
    sampler = tracer.sampler
    cells = np.stack(np.unravel_index(np.arange(sampler.prob.size), sampler.shape), axis=1)
    centroid = sampler.grid.bounds_min + (sampler.prob @ (cells + 0.5)) * np.asarray(sampler.grid.spacing)
    rng = np.random.default_rng([int(seed), 0x9A7C])
    # one point per patch: draw from the uniform-area distribution restricted to each slot, slot by slot
    s = np.flatnonzero(inside)
    tri, i, j, dn, _ = uniform._slots(s)
    r1, r2 = rng.random(s.size), rng.random(s.size)
    sq = np.sqrt(r1)
    a, b = sq * (1.0 - r2), sq * r2
    a, b = np.where(dn == 1, 1.0 - a, a), np.where(dn == 1, 1.0 - b, b)
    nf = n_sub[tri].astype(float)
    u, v = (i + a) / nf, (j + b) / nf
    y = v0[tri] + u[:, None] * e1[tri] + v[:, None] * e2[tri]
    away = y - centroid
    h = tracer.scene.shading(y, away, np.zeros(s.size), tri, u, v)            # normal turned toward the flame
    pre = _pre_pass_variant(tracer, bounces=0, guide=None, patch_lights=None, quasi_random=False,
                            light_samples=int(light_samples))
    Lo = np.zeros((s.size, tracer.medium.n_channels))
    for c0 in range(0, s.size, 8192):
        sl = slice(c0, c0 + 8192)
        Lo[sl] = surface_radiance_mis(pre, h.position[sl], h.normal[sl], h.albedo[sl], rng)
    Y = Lo[:, 1] if tracer.medium.tables.channel_kind == "xyz" else Lo.sum(axis=1)
    wgt = np.zeros(nslot)
    wgt[s] = np.maximum(Y, 0.0) * area0[s]
    if not wgt.sum() > 0:
        return uniform
    prob = (1.0 - defensive) * wgt / wgt.sum() + defensive * area0 / area0.sum()
    return PatchLights(v0, e1, e2, n_sub, first, prob / prob.sum(), samples, depth)


def with_patch_lights(tracer, *, seed: int = 0, depth: int | None = None):
    """``tracer`` with the lit-scene default of the showcases: bright patches sampled at bounce origins of depth <
    ``depth`` (None: min(bounces, 2)) and 1 light sample at bounce points (``indirect_light_samples``, unless set);
    unchanged without geometry or bounces (:func:`build_patch_lights`, its pre-pass seeded by ``seed``)."""
    depth = min(tracer.bounces, 2) if depth is None else int(depth)
    if depth < 1 or tracer.bounces < 1 or not tracer.has_geometry:
        return tracer
    lights = build_patch_lights(tracer, seed=seed, depth=depth)
    nLi = 1 if tracer.indirect_light_samples is None else tracer.indirect_light_samples
    return _pre_pass_variant(tracer, patch_lights=lights, indirect_light_samples=nLi)
