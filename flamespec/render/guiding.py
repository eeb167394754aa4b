"""Path guiding for the lit scenes: a directional distribution of incident light per region, learned in a pre-pass.

The surface estimator of :mod:`flamespec.render.nee` draws one "BSDF" direction per point that carries the
indirect light (the surface it hits) and, combined with the light samples by the balance heuristic, part of the
direct light.  Drawn cosine-weighted, it rarely finds the small bright patches that light a scene second-hand --
the floor right under a pool fire seen from a wall metres away -- so the indirect light is the noisiest part of a
lit room.  Here that direction is drawn from the defensive mixture

    p_mix(w) = alpha cos(theta) / pi + (1 - alpha) p_G(w | cell(x)),

``p_G`` a piecewise-constant density on the sphere learned per spatial cell (the radiance-weighted histogram of a
pre-pass's sampled directions, after the spatio-directional trees of Mueller, Gross & Novak 2017 and the guided
path tracing of Vorba et al. 2014, here a fixed uniform grid of cells and an equal-area direction grid).  The
estimate stays unbiased whatever was learned: every sample is weighted by the exact ``p_mix`` of its direction
(indirect: ``rho Tr L_in cos / (pi p_mix)``; direct: balance heuristic with ``n_L p_L + p_mix``), and
``alpha > 0`` keeps ``p_mix > 0`` on the whole hemisphere.

Direction bins: ``z = cos(theta)`` in ``n_z`` equal steps times ``phi`` in ``n_phi`` equal steps (world frame):
each bin is a zone of equal solid angle ``4 pi / (n_z n_phi)`` (Archimedes' hat-box theorem), and ``z`` and
``phi`` uniform within it are uniform on it, so ``p_G(w) = P_cell(bin(w)) n_z n_phi / (4 pi)``.

References
----------
Vorba, J., Karlik, O., Sik, M., Ritschel, T., Krivanek, J. (2014), On-line learning of parametric mixture models
for light transport simulation, ACM TOG 33(4); Mueller, T., Gross, M., Novak, J. (2017), Practical path guiding for
efficient light-transport simulation, Computer Graphics Forum 36(4); Veach & Guibas (1995) (balance heuristic).
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from flamespec.errors import ValidationError
from flamespec.render.nee import surface_radiance_mis

__all__ = ["DirectionalGuide", "build_guide", "train_guide", "GUIDE_ALPHA"]

#: Share of cosine-weighted (BSDF) sampling in the mixture where a cell has learned a distribution.
GUIDE_ALPHA = 0.3
#: Share of the uniform sphere inside the learned distribution (no direction left with a tiny density).
UNIFORM_SHARE = 0.05


@dataclass(frozen=True, eq=False)
class DirectionalGuide:
    """Per-cell piecewise-constant direction densities on the sphere.

    Attributes
    ----------
    lo, h : ndarray (3,)
        Corner [m] and edge [m] of the finest cells; points outside are clamped to the nearest cell.
    shape : tuple (3,)
        Finest cells per axis.
    n_z, n_phi : int
        Direction bins.
    prob : ndarray (n_rows, n_z * n_phi)
        Bin probabilities per distribution (rows sum to 1).
    alpha : ndarray (n_rows,)
        Cosine share per distribution (1 where nothing was learned: plain BSDF sampling).
    row_of_cell : ndarray (n_finest_cells,), optional
        The distribution of each finest cell (the finest level of an octree-like hierarchy with enough training
        samples); None: one distribution per cell.
    """

    lo: np.ndarray
    h: np.ndarray
    shape: tuple
    n_z: int
    n_phi: int
    prob: np.ndarray
    alpha: np.ndarray
    row_of_cell: np.ndarray | None = None

    def __post_init__(self):
        cdf = np.cumsum(self.prob, axis=1)
        cdf /= cdf[:, -1:]
        # one increasing table: cell c's bins occupy (c, c + 1]
        object.__setattr__(self, "_flat", (cdf + np.arange(cdf.shape[0])[:, None]).ravel())

    def cells(self, points) -> np.ndarray:
        """The distribution (row) of each point."""
        c = np.floor((np.asarray(points, dtype=float) - self.lo) / self.h).astype(np.int64)
        c = np.clip(c, 0, np.asarray(self.shape) - 1)
        k = np.ravel_multi_index((c[:, 0], c[:, 1], c[:, 2]), self.shape)
        return k if self.row_of_cell is None else self.row_of_cell[k]

    def bins(self, directions) -> np.ndarray:
        d = np.asarray(directions, dtype=float)
        iz = np.clip(np.floor((d[:, 2] + 1.0) * 0.5 * self.n_z).astype(np.int64), 0, self.n_z - 1)
        ph = np.mod(np.arctan2(d[:, 1], d[:, 0]), 2.0 * np.pi)
        ip = np.clip(np.floor(ph / (2.0 * np.pi) * self.n_phi).astype(np.int64), 0, self.n_phi - 1)
        return iz * self.n_phi + ip

    def pdf(self, cells, directions) -> np.ndarray:
        """``p_G(w | cell)`` [sr^-1]."""
        return self.prob[cells, self.bins(directions)] * (self.n_z * self.n_phi / (4.0 * np.pi))

    def sample(self, cells, u_bin, u_z, u_phi) -> np.ndarray:
        """Unit directions drawn from the cells' distributions (three uniforms each)."""
        nb = self.n_z * self.n_phi
        c = np.asarray(cells, dtype=np.int64)
        k = np.searchsorted(self._flat, c + np.asarray(u_bin, dtype=float), side="right")
        b = np.clip(k - c * nb, 0, nb - 1)
        iz, ip = np.divmod(b, self.n_phi)
        z = -1.0 + 2.0 * (iz + u_z) / self.n_z
        ph = 2.0 * np.pi * (ip + u_phi) / self.n_phi
        s = np.sqrt(np.maximum(0.0, 1.0 - z * z))
        return np.column_stack([s * np.cos(ph), s * np.sin(ph), z])

    def mixture_pdf(self, cells, normals, directions) -> np.ndarray:
        """``alpha cos / pi + (1 - alpha) p_G`` [sr^-1] (cos clipped at 0)."""
        cos = np.maximum(np.sum(np.asarray(normals) * np.asarray(directions), axis=1), 0.0)
        a = self.alpha[cells]
        return a * cos / np.pi + (1.0 - a) * self.pdf(cells, directions)


def build_guide(points, directions, values, lo, hi, *, cells=(8, 8, 8), n_z: int = 16, n_phi: int = 32,
                min_samples: int = 64, alpha: float = GUIDE_ALPHA, levels: int = 1) -> DirectionalGuide:
    """A guide from samples: ``values`` >= 0 are estimates of ``L_i(w) cos / p(w)`` of direction samples ``w`` taken at
    ``points``; per cell the bins' sums (plus a uniform share) give the distribution; cells with fewer than
    ``min_samples`` samples or no light keep ``alpha = 1``.

    ``levels`` > 1: a hierarchy of ``cells``, 2 ``cells``, ... 2^(levels-1) ``cells`` per axis; each finest cell
    uses the finest level whose cell holds ``min_samples`` samples (an octree refined where the training samples
    are dense, after Mueller et al. 2017's spatial binary tree).
    """
    lo, hi = np.asarray(lo, dtype=float), np.asarray(hi, dtype=float)
    v = np.asarray(values, dtype=float)
    if np.any(~np.isfinite(v)) or np.any(v < 0):
        raise ValidationError("guide training values must be finite and >= 0")
    nb = n_z * n_phi
    base = np.asarray([int(c) for c in cells])
    pts = np.asarray(points, dtype=float)
    finest = tuple(int(c) for c in base * 2 ** (int(levels) - 1))
    hf = np.where(hi > lo, (hi - lo) / np.asarray(finest), 1.0)
    cf = np.clip(np.floor((pts - lo) / hf).astype(np.int64), 0, np.asarray(finest) - 1)
    grid_f = np.stack(np.meshgrid(*[np.arange(n) for n in finest], indexing="ij"), axis=-1).reshape(-1, 3)
    row_of_cell = np.full(grid_f.shape[0], -1, dtype=np.int64)
    b = DirectionalGuide(lo, hf, finest, n_z, n_phi, np.full((1, nb), 1.0 / nb), np.ones(1)).bins(directions)
    probs, alphas = [np.full(nb, 1.0 / nb)], [1.0]                      # row 0: nothing learned
    for lev in range(int(levels)):                                      # finest level first
        f = 2 ** lev                                                    # finest cells per cell of this level
        shape = tuple(int(c) for c in base * 2 ** (int(levels) - 1 - lev))
        c = np.ravel_multi_index(tuple((cf // f).T), shape)
        n_c = int(np.prod(shape))
        hist = np.zeros((n_c, nb))
        np.add.at(hist, (c, b), v)
        count = np.bincount(c, minlength=n_c)
        tot = hist.sum(axis=1)
        ok = np.flatnonzero((count >= min_samples) & (tot > 0))
        rows = len(probs) + np.arange(ok.size)
        probs.extend((1.0 - UNIFORM_SHARE) * hist[ok] / tot[ok, None] + UNIFORM_SHARE / nb)
        alphas.extend([float(alpha)] * ok.size)
        row_here = np.full(n_c, -1, dtype=np.int64)
        row_here[ok] = rows
        mine = row_here[np.ravel_multi_index(tuple((grid_f // f).T), shape)]
        take = (row_of_cell < 0) & (mine >= 0)
        row_of_cell[take] = mine[take]
    row_of_cell[row_of_cell < 0] = 0
    return DirectionalGuide(lo, hf, finest, n_z, n_phi, np.array(probs), np.array(alphas), row_of_cell)


def train_guide(tracer, camera, *, seed: int = 0, scale: int = 2, iterations: int = 2, cells=(8, 8, 8),
                levels: int = 1, n_z: int = 16, n_phi: int = 32) -> DirectionalGuide | None:
    """Learn a guide for ``tracer`` from pre-passes through a ``scale`` times coarser copy of ``camera``.

    Each iteration shades the camera's surface hits once (with the guide so far; the first with cosine
    sampling) and records every guide-able direction sample with its radiance ``Y(L_e + Tr L_in) cos / p_mix``;
    the cells span the recorded points.  Returns None without geometry.
    """
    if not tracer.has_geometry:
        return None
    cam = replace(camera, width=max(8, camera.width // scale), height=max(6, camera.height // scale))
    o, d = cam.generate_rays()
    hit = tracer.scene.intersect(np.ascontiguousarray(o), np.ascontiguousarray(d))
    idx = np.flatnonzero(hit.mask)
    if not idx.size:
        return None
    guide, t = None, tracer
    pts, dirs, vals = [], [], []
    for it in range(int(iterations)):
        rec = []
        surface_radiance_mis(t, hit.position[idx], hit.normal[idx], hit.albedo[idx],
                             np.random.default_rng([int(seed), 0x6D1, it]), record=rec)
        P = np.concatenate([r[0] for r in rec])
        pts.append(P)
        dirs.append(np.concatenate([r[1] for r in rec]))
        vals.append(np.concatenate([r[2] for r in rec]))
        Pall = np.concatenate(pts)
        lo, hi = Pall.min(axis=0), Pall.max(axis=0)
        pad = 1e-6 * max(1.0, float(np.max(hi - lo)))
        guide = build_guide(Pall, np.concatenate(dirs), np.concatenate(vals), lo - pad, hi + pad, cells=cells,
                            levels=levels, n_z=n_z, n_phi=n_phi)
        t = replace(tracer, guide=guide)
    return guide
