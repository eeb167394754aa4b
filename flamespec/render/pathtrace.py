"""A path tracer in which the flame is the only light: diffuse meshes lit by the emitting volume.

Radiance along a camera ray (channels as the medium's: spectral bins or XYZ):

    L = L_vol + T_vol * (L_surface at the first hit, or the background),

* ``L_vol``, ``T_vol``: the march through the flame up to the first surface (or through the whole box):
  straight (:func:`flamespec.transport.march.march`, or :func:`~flamespec.transport.scatter.march_interval` when
  a surface cuts the box), bent (:func:`flamespec.transport.refractive.march_refractive`), or with single
  scattering (:func:`flamespec.transport.scatter.march_single_scatter`);
* ``L_surface = (rho / pi) E_direct + rho T L_indirect`` at a Lambertian surface point ``x`` with normal
  ``n`` and reflectance ``rho`` per channel.

Direct irradiance from a volume light (derivation)
--------------------------------------------------
The emission coefficient ``j`` [W m^-3 sr^-1 per channel unit] is a radiance gain per unit length.  The
radiance arriving at ``x`` from direction ``w`` is ``L_i(w) = integral_0^inf j(x + s w) Tr(x, x + s w) ds``
(P&P eq. 2 of Pegoraro & Parker 2006 without a background).  The irradiance is
``E = integral L_i(w) max(0, n.w) dw``; with ``dV = s^2 ds dw`` the double integral becomes a volume integral

    E(x) = integral_V j(y) Tr(x, y) max(0, n.(y - x)/|y - x|) / |y - x|^2 dV(y)     [W m^-2 per channel unit].

(A small source of volume V radiates the intensity ``I = j V`` [W sr^-1] and the power ``P = 4 pi j V``;
optically thin and seen at distance r under incidence angle theta it gives ``E = I cos(theta) / r^2 =
P cos(theta) / (4 pi r^2)``.)  We estimate it with points ``y`` sampled in the volume proportionally to the
emission (:class:`EmissionSampler`, pdf ``q(y)`` [m^-3]): ``E ~ mean(j(y) Tr V_geom cos / (r^2 q(y)))``,
``V_geom`` = 0 where a mesh blocks the segment.  The outgoing radiance of a Lambertian surface is
``L = rho E / pi`` [W m^-2 sr^-1 per channel unit].

Indirect light: up to ``bounces`` further diffuse bounces, each by one cosine-weighted direction
(``pdf = cos / pi``, so the estimator of ``(rho / pi) integral L cos dw`` is ``rho L``); bounce rays carry
only the transmittance of the medium (its emission is already counted by the direct term: no double
counting).  With albedo ``a`` in a closed room this sums the bounce series ``a P (1 + a + ... + a^B)``.

Approximations: shadow and bounce rays are straight (refraction acts on camera rays only); with refraction
on, meshes must lie outside the volume's box (rays are bent inside the box and intersected with geometry
after they leave it); the in-scattering of :mod:`flamespec.transport.scatter` ignores geometry shadowing.

Parallelism: the camera-ray march of each pass runs on the whole pass at once (the numba back end is
parallel itself); the surface shading is split into tiles run by a thread pool (numpy and the ``nogil``
numba intersector release the GIL), with a tqdm progress bar.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from flamespec.backend import DEFAULT_BACKEND, check_backend
from flamespec.errors import ValidationError
from flamespec.render.geometry import Scene
from flamespec.render.nee import active_box, light_density, mis_light, shadow_step_fraction, surface_radiance_mis
from flamespec.render.qmc import PassSequence
from flamespec.transport.march import march
from flamespec.transport.march_numpy import resolve_background, step_length
from flamespec.transport.medium import Medium, coefficients_at
from flamespec.transport.options import DEFAULT_CHORD_SAMPLES, DEFAULT_STEP_FRACTION
from flamespec.transport.phase import orthonormal_basis
from flamespec.transport.refractive import (
    RefractiveField,
    march_refractive,
    refractive_field,
)
from flamespec.transport.scatter import (
    ScatteringSpec,
    march_interval,
    march_single_scatter,
    transmittance_between,
)

__all__ = ["EmissionSampler", "direct_irradiance", "sample_cosine_hemisphere", "PathTracer", "ESTIMATORS"]

#: Surface estimators: "mis" (light cone + BSDF, multiple importance sampling, :mod:`flamespec.render.nee`) and
#: "point" (emission-proportional points in the volume, indirect light by BSDF rays carrying transmittance only).
ESTIMATORS = ("mis", "point")


class EmissionSampler:
    """Sample points of the flame with probability density proportional to (a bound of) its emission.

    Voxel weights: the channel-summed emission averaged over 8 points of the voxel (at +-1/4 of its edges), mixed
    with 5 % of the centre emission ``J_v = sum_c j_c(centre_v)`` max-filtered over the 3x3x3 neighbourhood.  The
    max-filtered part makes the density positive wherever the trilinear emission field can be positive (the
    interpolation at a point uses only the centres of its voxel's neighbourhood), so the estimator is unbiased;
    the sub-voxel average follows the emission, which is steep in T (a centre value misjudges a voxel).  Within a
    voxel points are uniform.

    Parameters
    ----------
    medium : Medium

    Attributes
    ----------
    total_intensity : ndarray (nC,)
        ``sum_v j_c(centre_v) V_voxel`` [W sr^-1 per channel unit]: the flame's intensity by the midpoint rule
        (power = 4 pi times this, optically thin).
    """

    def __init__(self, medium: Medium):
        from scipy.ndimage import maximum_filter

        g = medium.grid
        shape = g.shape
        cx, cy, cz = (g.voxel_centres(i) for i in range(3))
        X, Y, Z = np.meshgrid(cx, cy, cz, indexing="ij")
        pts = np.column_stack([X.ravel(), Y.ravel(), Z.ravel()])
        _, j = coefficients_at(medium, pts)
        self.voxel_volume = float(np.prod(g.spacing))
        self.total_intensity = j.sum(axis=0) * self.voxel_volume
        # the emission averaged over 8 sub-voxel points (j is steep in T: the centre alone misjudges a voxel), mixed
        # with 5 % of its 3x3x3 max filter, positive wherever the trilinear field can emit (unbiased)
        J = j.sum(axis=1).reshape(shape)
        sub = np.zeros(J.size)
        for off in np.array(np.meshgrid([-0.25, 0.25], [-0.25, 0.25], [-0.25, 0.25], indexing="ij")).reshape(3, -1).T:
            _, js = coefficients_at(medium, np.clip(pts + off * np.asarray(g.spacing), g.bounds_min, g.bounds_max))
            sub += js.sum(axis=1) / 8.0
        guard = maximum_filter(J, size=3, mode="nearest").ravel()
        w = (0.95 * sub / sub.sum() if sub.sum() > 0 else 0.0) + (0.05 * guard / guard.sum() if guard.sum() > 0 else 0.0)
        tot = w.sum()
        self.empty = not tot > 0
        self.grid = g
        self.prob = w / tot if tot > 0 else w
        self.cdf = np.cumsum(self.prob)
        self.shape = shape

    def sample(self, n: int, rng, u=None):
        """``n`` points [m] and their density ``q`` [m^-3] (``u``: the uniforms in [0, 1) that pick the voxels,
        e.g. stratified; drawn from ``rng`` when None)."""
        if self.empty:
            raise ValidationError("the medium does not emit anywhere: nothing lights the scene")
        u = (rng.random(n) if u is None else np.asarray(u, dtype=float).reshape(n)) * self.cdf[-1]
        v = np.minimum(np.searchsorted(self.cdf, u, side="right"), self.cdf.size - 1)
        ijk = np.stack(np.unravel_index(v, self.shape), axis=1)
        p = self.grid.bounds_min + (ijk + rng.random((n, 3))) * self.grid.spacing
        return p, self.prob[v] / self.voxel_volume


def sample_cosine_hemisphere(normals, u1, u2):
    """Cosine-weighted directions about unit normals (Malley's method: uniform disk projected up).

    Returns unit directions (N, 3) with pdf ``cos(theta) / pi`` [sr^-1].

    References
    ----------
    Pharr, Jakob & Humphreys, Physically Based Rendering (4th ed.), section A.5.3.
    """
    r = np.sqrt(u1)
    ph = 2.0 * np.pi * u2
    x, y = r * np.cos(ph), r * np.sin(ph)
    z = np.sqrt(np.maximum(0.0, 1.0 - u1))
    t, b = orthonormal_basis(normals)
    d = x[:, None] * t + y[:, None] * b + z[:, None] * np.asarray(normals)
    return d / np.linalg.norm(d, axis=1, keepdims=True)


def direct_irradiance(medium: Medium, sampler: EmissionSampler, points, normals, rng, *, n_samples: int = 4,
                      ds: float, scene: Scene | None = None, eps: float = 1e-7, extra_extinction=None,
                      backend: str = DEFAULT_BACKEND):
    """Monte-Carlo irradiance from the emitting volume at surface points (see the module docstring).

    Parameters
    ----------
    medium : Medium
    sampler : EmissionSampler
    points : ndarray (N, 3)
        Surface points [m].
    normals : ndarray (N, 3)
        Unit normals of the lit side.
    rng : numpy.random.Generator
    n_samples : int
        Light samples per point.
    ds : float
        March step of the shadow rays [m].
    scene : Scene, optional
        Occluders.
    eps : float
        Offset of shadow-ray origins along the normal [m].
    extra_extinction : callable or ScatteringSpec, optional
        Added extinction (scattering) on the shadow rays.
    backend : {"auto", "numpy", "numba"}
        Back end of the shadow-ray march (:func:`flamespec.transport.scatter.transmittance_between`; default
        :data:`flamespec.backend.DEFAULT_BACKEND`).

    Returns
    -------
    ndarray (N, nC)
        Irradiance [W m^-2 per channel unit].

    References
    ----------
    Pegoraro & Parker (2006), P&P eq. 2 (radiance from the emitting volume); the change of variables
    dV = s^2 ds dw of the volume-light integral (e.g. PBR 4th ed., section 14.1, eq. 14.4).
    """
    x = np.repeat(np.asarray(points, dtype=np.float64), n_samples, axis=0)
    nrm = np.repeat(np.asarray(normals, dtype=np.float64), n_samples, axis=0)
    m = x.shape[0]
    nC = medium.n_channels
    out = np.zeros((m, nC))
    if m:
        y, q = sampler.sample(m, rng)
        v = y - x
        r2 = np.sum(v * v, axis=1)
        r = np.sqrt(r2)
        w = v / np.where(r > 0, r, 1.0)[:, None]
        cos = np.sum(nrm * w, axis=1)
        ok = (cos > 0) & (r > 0)
        if scene is not None and scene.n_triangles:
            idx = np.flatnonzero(ok)
            occ = scene.occluded(x[idx] + eps * nrm[idx], w[idx], r[idx] - 2 * eps)
            ok[idx[occ]] = False
        idx = np.flatnonzero(ok)
        if idx.size:
            _, j = coefficients_at(medium, y[idx])
            Tr = transmittance_between(medium, x[idx], y[idx], ds=ds, offsets=rng.random(idx.size),
                                       extra_extinction=extra_extinction, backend=backend)
            out[idx] = j * Tr * (cos[idx] / (r2[idx] * q[idx]))[:, None]
    return out.reshape(-1, n_samples, nC).mean(axis=1)


@dataclass(frozen=True, eq=False)
class PathTracer:
    """Render meshes lit by a flame, and the flame itself, through a camera.

    Parameters
    ----------
    medium : Medium
    scene : Scene, optional
        Geometry (None: the volume alone).
    refraction : RefractiveField or ndarray (nx, ny, nz), optional
        Refractive index on the medium's grid; None = straight rays (``chord_samples``: RTE samples per Verlet chord,
        :data:`flamespec.transport.options.DEFAULT_CHORD_SAMPLES`; 1 = a force lookup per sample).
    scattering : ScatteringSpec, optional
        None or sigma_s = 0: no scattering (not evaluated).
    background : array_like (nC,), optional
        Radiance of everything else [radiance units]; None = black.
    light_samples : int
        Emission samples per surface hit (next-event estimation).
    bounces : int
        Indirect diffuse bounces (0 = direct light only).
    step_fraction : float
        March step of camera rays, fraction of the smallest voxel edge.
    shadow_step_fraction : float, optional
        March step of shadow and bounce rays (None: :func:`~flamespec.render.nee.shadow_step_fraction`, 1/2 voxel, or
        1 where the medium is thin per voxel; the lit-surface mean's midpoint-quadrature bias, O(ds^2), is 0.6 % on
        the pool-fire floor at 1/2 against 2.5 % at 1 voxel, <= 0.01 % on the brick wall; bench_shadow_step.py).
    backend : {"auto", "numpy", "numba"}
        Back end of every march: straight and bent camera rays, rays cut by a surface, shadow and bounce rays
        ("numpy": the reference implementations throughout).
    scatter_samples : int
        Scattering samples per camera ray.
    estimator : {"mis", "point"}
        Surface light: "mis" (default) -- ``light_samples`` directions in the cone toward the flame and one BSDF
        direction, combined by the balance heuristic, each ray integrating the emission it sees; the BSDF ray also
        carries the indirect light (:mod:`flamespec.render.nee`).  "point" -- ``light_samples`` emission-proportional
        points with shadow rays, and a transmittance-only bounce ray (the estimator before issue 11).
    """

    medium: Medium
    scene: Scene | None = None
    refraction: object = None
    scattering: ScatteringSpec | None = None
    background: object = None
    light_samples: int = 4
    bounces: int = 1
    step_fraction: float = DEFAULT_STEP_FRACTION
    shadow_step_fraction: float | None = None
    backend: str = DEFAULT_BACKEND
    scatter_samples: int = 1
    estimator: str = "mis"
    indirect_light_samples: int | None = None
    guide: object = None
    quasi_random: bool = False
    patch_lights: object = None     # bright patches sampled at bounce origins (:mod:`flamespec.render.patch_lights`)
    chord_samples: int = DEFAULT_CHORD_SAMPLES

    def __post_init__(self):
        object.__setattr__(self, "_bg", resolve_background(self.background, self.medium.n_channels))
        if self.refraction is not None and not isinstance(self.refraction, RefractiveField):
            object.__setattr__(self, "refraction", refractive_field(self.refraction, self.medium.grid))
        if self.scene is not None and self.scene.n_channels != self.medium.n_channels:
            raise ValidationError(f"scene has {self.scene.n_channels} channels, the medium {self.medium.n_channels}")
        if self.refraction is not None and self.scattering is not None and self.scattering.active:
            raise ValidationError("refraction and scattering together are not implemented")
        if self.refraction is not None and self.scene is not None and self.scene.meshes:
            lo, hi = self.medium.grid.bounds_min, self.medium.grid.bounds_max
            for msh in self.scene.meshes:
                b = msh.bounds
                if np.all(b[1] > lo) and np.all(b[0] < hi):
                    raise ValidationError(f"with refraction, mesh {msh.name!r} must lie outside the volume's box")
        nLi = self.indirect_light_samples
        if self.light_samples < 1 or self.bounces < 0 or (nLi is not None and nLi < 1):
            raise ValidationError("light_samples must be >= 1 and bounces >= 0")
        if self.estimator not in ESTIMATORS:
            raise ValidationError(f"unknown estimator {self.estimator!r}; expected one of {', '.join(ESTIMATORS)}")

        object.__setattr__(self, "_ds", step_length(self.medium, self.step_fraction))
        object.__setattr__(self, "_sampler", None)

        check_backend(self.backend)
        # the scattering spec itself is the extra extinction (compiled by the numba interval marcher)
        ext = self.scattering if self.scattering is not None and self.scattering.active else None
        object.__setattr__(self, "_ext", ext)
        f = shadow_step_fraction(self.medium, ext) if self.shadow_step_fraction is None else self.shadow_step_fraction
        object.__setattr__(self, "_ds_shadow", step_length(self.medium, f))
        scale = np.linalg.norm(self.medium.grid.extent)
        if self.scene is not None and self.scene.meshes:
            b = self.scene.bounds
            scale = max(scale, float(np.linalg.norm(b[1] - b[0])))
        object.__setattr__(self, "_eps", 1e-7 * scale)

    @property
    def sampler(self) -> EmissionSampler:
        if self._sampler is None:
            object.__setattr__(self, "_sampler", EmissionSampler(self.medium))
        return self._sampler

    @property
    def light_density(self) -> np.ndarray:
        """The light sampler's density per voxel [m^-3] (for the direction pdf of :mod:`~flamespec.render.nee`)."""
        if getattr(self, "_q", None) is None:
            object.__setattr__(self, "_q", light_density(self.sampler))
        return self._q

    @property
    def mis_light(self):
        """The light strategy of :mod:`~flamespec.render.nee` (the sampler on its bright voxels, :class:`~flamespec.
        render.nee.MisLight`)."""
        if getattr(self, "_mis", None) is None:
            object.__setattr__(self, "_mis", mis_light(self.sampler, self.scene if self.has_geometry else None))
        return self._mis

    @property
    def active_box(self):
        """(lo, hi) of the part of the volume that absorbs or emits (secondary rays of :mod:`~flamespec.render.nee`)."""
        if getattr(self, "_active", None) is None:
            object.__setattr__(self, "_active", active_box(self.medium))
        return self._active

    @property
    def eps(self) -> float:
        """Offset of secondary-ray origins along the normal [m]."""
        return self._eps

    @property
    def shadow_step(self) -> float:
        """March step of shadow and bounce rays [m]."""
        return self._ds_shadow

    @property
    def extinction(self):
        """Extra extinction (scattering) on secondary rays, or None."""
        return self._ext

    @property
    def background_radiance(self) -> np.ndarray:
        """Radiance of everything else, per channel."""
        return self._bg

    @property
    def has_geometry(self) -> bool:
        return self.scene is not None and self.scene.n_triangles > 0

    # ------------------------------------------------------------------------------------------ camera rays
    def primary(self, origins, directions, offsets, rng):
        """March camera rays to their first surface.

        Returns ``(L_vol (N, nC), T_vol (N, nC), hit)`` with ``hit`` a :class:`~flamespec.render.geometry.Hit`
        (or None without geometry).  Rays that hit nothing get ``T_vol * background`` added to ``L_vol``.
        """
        o = np.ascontiguousarray(origins, dtype=np.float64)
        d = np.ascontiguousarray(directions, dtype=np.float64)
        n = o.shape[0]
        med = self.medium
        nC = med.n_channels
        L = np.zeros((n, nC))
        T = np.ones((n, nC))
        hit = None
        scat = self.scattering is not None and self.scattering.active
        if self.refraction is None:
            t0, t1 = med.grid.ray_box(o, d)
            if self.has_geometry:
                hit = self.scene.intersect(o, d)
                cut = hit.mask & (t1 > t0) & (hit.t < t1)
            else:
                cut = np.zeros(n, dtype=bool)
            free = np.flatnonzero(~cut)
            if free.size:
                if scat:
                    Lf, Tf = march_single_scatter(med, self.scattering, o[free], d[free],
                                                  step_fraction=self.step_fraction, offsets=offsets[free],
                                                  seed=int(rng.integers(2**31)), n_samples=self.scatter_samples,
                                                  return_transmittance=True, backend=self.backend)
                else:
                    Lf, Tf = march(med, o[free], d[free], backend=self.backend, step_fraction=self.step_fraction,
                                   offsets=offsets[free], return_transmittance=True)
                L[free], T[free] = Lf, Tf
            ci = np.flatnonzero(cut)
            if ci.size:
                Lc, Tc = march_interval(med, o[ci], d[ci], 0.0, hit.t[ci], ds=self._ds, offsets=offsets[ci],
                                        extra_extinction=self._ext, backend=self.backend)
                L[ci], T[ci] = Lc, Tc
        else:
            t0, t1 = med.grid.ray_box(o, d)
            inbox = t1 > t0
            rest = np.arange(n)
            if self.has_geometry:
                pre = self.scene.intersect(o, d, np.where(inbox, t0, np.inf))
                rest = np.flatnonzero(~pre.mask)
            Lr, Tr, xp, xd = march_refractive(med, self.refraction, o[rest], d[rest],
                                              step_fraction=self.step_fraction, offsets=offsets[rest],
                                              backend=self.backend, chord_samples=self.chord_samples)
            L[rest], T[rest] = Lr, Tr
            if self.has_geometry:
                post = self.scene.intersect(xp, xd)
                t = pre.t.copy()
                tri, u, v = pre.tri.copy(), pre.u.copy(), pre.v.copy()
                oo, dd = o.copy(), d.copy()
                oo[rest], dd[rest] = xp, xd
                t[rest], tri[rest], u[rest], v[rest] = post.t, post.tri, post.u, post.v
                hit = self.scene.shading(oo, dd, t, tri, u, v)
        miss = np.ones(n, dtype=bool) if hit is None else ~hit.mask
        L[miss] += T[miss] * self._bg
        return L, T, hit

    # ------------------------------------------------------------------------------------------ surfaces
    def surface_radiance(self, points, normals, albedo, rng, depth: int = 0, qmc=None):
        """Outgoing radiance of Lambertian surface points (direct + ``bounces - depth`` indirect bounces).

        Parameters
        ----------
        points : ndarray (N, 3) [m]
        normals : ndarray (N, 3)
            Unit normals of the side seen (the side the light is gathered on).
        albedo : ndarray (N, nC)
            Reflectance per channel.
        rng : numpy.random.Generator
        depth : int
            Bounces already taken.

        Returns
        -------
        ndarray (N, nC)
            Radiance [W m^-2 sr^-1 per channel unit].
        """
        if self.estimator == "mis":
            return surface_radiance_mis(self, points, normals, albedo, rng, depth, qmc=qmc)
        p = np.asarray(points, dtype=np.float64).reshape(-1, 3)
        nrm = np.asarray(normals, dtype=np.float64).reshape(-1, 3)
        alb = np.asarray(albedo, dtype=np.float64)
        E = direct_irradiance(self.medium, self.sampler, p, nrm, rng, n_samples=self.light_samples,
                              ds=self._ds_shadow, scene=self.scene, eps=self._eps, extra_extinction=self._ext,
                              backend=self.backend)
        Lo = alb / np.pi * E
        if depth < self.bounces and p.shape[0]:
            live = np.flatnonzero(np.any(alb > 0, axis=1))
            if live.size:
                w = sample_cosine_hemisphere(nrm[live], rng.random(live.size), rng.random(live.size))
                o2 = p[live] + self._eps * nrm[live]
                Lin = np.broadcast_to(self._bg, (live.size, self.medium.n_channels)).copy()
                t_end = np.inf
                if self.has_geometry:
                    h = self.scene.intersect(o2, w)
                    t_end = h.t
                    hm = np.flatnonzero(h.mask)
                    if hm.size:
                        Lin[hm] = self.surface_radiance(h.position[hm], h.normal[hm], h.albedo[hm], rng, depth + 1)
                _, Tb = march_interval(self.medium, o2, w, 0.0, t_end, ds=self._ds_shadow,
                                       offsets=rng.random(live.size), emission=False, extra_extinction=self._ext,
                                       backend=self.backend)
                Lo[live] += alb[live] * Tb * Lin
        return Lo

    def render(self, camera, *, spp: int = 4, seed: int = 0, tile_size: int = 2048, threads: int | None = None,
               progress: bool = True, pixel_offsets=None, first_pass: int = 0) -> np.ndarray:
        """Render an image (H, W, nC): ``spp`` jittered passes; surface shading in threaded tiles.

        Parameters
        ----------
        camera : PinholeCamera or OrthographicCamera
        spp : int
            Samples (passes) per pixel, >= 1; pixels are jittered when spp > 1.
        seed : int
            Seed of everything random (deterministic for a given tile size).
        tile_size : int
            Surface points per thread-pool task.
        threads : int, optional
            Worker threads (default: CPU count).
        progress : bool
            tqdm progress bar over passes x tiles.
        pixel_offsets : array_like (spp, H*W, 2), optional
            Sub-pixel sample positions of each pass (:func:`flamespec.render.pixel_filter.pixel_sample_offsets`);
            default: uniform random points in the pixels (the centres when spp = 1).
        first_pass : int
            Number of the first pass (its random stream and quasi-random point): ``spp`` = 1 calls with
            ``first_pass`` = 0, 1, ... continue one render.

        Returns
        -------
        ndarray (H, W, nC)
            Radiance [W m^-2 sr^-1 per channel unit].
        """
        import os
        from concurrent.futures import ThreadPoolExecutor

        spp = int(spp)
        if spp < 1:
            raise ValidationError("spp must be >= 1")
        threads = threads or os.cpu_count() or 1
        nC = self.medium.n_channels
        acc = np.zeros((camera.height * camera.width, nC))
        bar = None
        if progress:
            from tqdm.auto import tqdm

            bar = tqdm(total=spp, unit="pass", desc="path trace", leave=False)
        try:
            seq = None
            if self.quasi_random and self.estimator == "mis":
                seq = PassSequence.for_render(0, camera.height * camera.width, (2,) * self.light_samples + (3, 5), seed)
            with ThreadPoolExecutor(max_workers=threads) as pool:
                for s in range(first_pass, first_pass + spp):
                    rng = np.random.default_rng([int(seed), s])
                    if pixel_offsets is not None:
                        o, d = camera.generate_rays(rng=rng, offsets=pixel_offsets[s - first_pass])
                    else:
                        o, d = camera.generate_rays(jitter=spp > 1, rng=rng)
                    L, T, hit = self.primary(o, d, rng.random(o.shape[0]), rng)
                    if hit is not None and np.any(hit.mask):
                        h = np.flatnonzero(hit.mask)
                        chunks = [h[i:i + tile_size] for i in range(0, h.size, tile_size)]

                        def work(args, hit=hit, T=T, s=s):
                            k, idx = args
                            r = np.random.default_rng([int(seed), s, k + 1])
                            q = None if seq is None else (seq.at(s), idx)
                            return idx, T[idx] * self.surface_radiance(hit.position[idx], hit.normal[idx],
                                                                        hit.albedo[idx], r, qmc=q)
                        for idx, Ls in pool.map(work, enumerate(chunks)):
                            L[idx] += Ls
                    acc += L
                    if bar is not None:
                        bar.update(1)
        finally:
            if bar is not None:
                bar.close()
        return (acc / spp).reshape(camera.height, camera.width, nC)
