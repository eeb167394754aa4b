"""The secondary-ray march step (``PathTracer.shadow_step_fraction``): no scheme error, a quadrature bias only.

A uniform emitting / absorbing cube (kappa S = 1) above a diffuse plane: along any ray the radiance is
(j / kappa)(1 - exp(-kappa l)) exactly for every step (P&P eq. 3 is exact on constant coefficients and the segments
tile the chord), so the plane's radiance L = rho E / pi with E = j int_V exp(-kappa s) cos / d^2 dV (s = the path
inside the cube toward the point) must not depend on the step and must match that closed form (evaluated by a
midpoint volume quadrature with exact chords).  With a hot corner (a non-uniform field) the step's bias is the
midpoint quadrature's: with the same random streams it shrinks with the step.
"""

import dataclasses

import numpy as np
from emitter_cube import J, S, emitter_cube

from flamespec.render.geometry import Scene, quad_mesh
from flamespec.render.pathtrace import PathTracer
from flamespec.transport.grid import GridSpec
from flamespec.transport.medium import Medium, MediumTables

KAPPA = 1.0 / S
H = 0.1                                      # plane this far below the cube [m]
X = np.array([0.0, 0.1, 0.2, 0.4])           # plane points [m]


def _uniform_cube(shape=(8, 8, 8)):
    grid = GridSpec([-S / 2] * 3, [S / 2] * 3, shape)
    tables = MediumTables([250.0, 2500.0], np.full((1, 2, 3), KAPPA), np.tile(J, (1, 2, 1)), ("x",),
                          channel_kind="xyz")
    return Medium(grid, np.full(shape, 1000.0), np.ones(shape), tables)


def _irradiance_per_j(points, n=48):
    """int_V exp(-kappa s(y)) cos / d^2 dV for plane points with normal +z below the cube (midpoint rule, exact s)."""
    c = (np.arange(n) + 0.5) / n * S - S / 2
    Y = np.stack(np.meshgrid(c, c, c, indexing="ij"), -1).reshape(-1, 3)
    out = []
    for x in points:
        v = x[None, :] - Y
        d = np.linalg.norm(v, axis=1)
        u = v / d[:, None]
        with np.errstate(divide="ignore"):
            t = np.where(u > 0, (S / 2 - Y) / u, np.where(u < 0, (-S / 2 - Y) / u, np.inf))
        s = t.min(axis=1)
        out.append(np.sum(np.exp(-KAPPA * s) * np.maximum(-u[:, 2], 0.0) / d ** 2) * (S / n) ** 3)
    return np.array(out)


def _radiance(medium, steps, reps):
    floor = quad_mesh([-1, -1, -S / 2 - H], [2, 0, 0], [0, 2, 0], albedo=0.5)
    base = PathTracer(medium, Scene([floor], 3), light_samples=64, bounces=0)
    pts = np.column_stack([X, np.zeros(X.size), np.full(X.size, -S / 2 - H)])
    nrm = np.tile([0.0, 0.0, 1.0], (X.size, 1))
    rho = np.full((X.size, 3), 0.5)
    out = {}
    for f in steps:
        pt = dataclasses.replace(base, shadow_step_fraction=f)
        out[f] = np.stack([pt.surface_radiance(pts, nrm, rho, np.random.default_rng(k)) for k in range(reps)])
    return pts, out


def test_uniform_cube_irradiance_is_step_independent_and_exact():
    reps = 6
    pts, L = _radiance(_uniform_cube(), [2.0, 1.0, 0.5, 0.125], reps)
    for f in (2.0, 1.0, 0.5):
        np.testing.assert_allclose(L[f], L[0.125], rtol=1e-9)
    expected = 0.5 / np.pi * J[None, :] * _irradiance_per_j(pts)[:, None]
    mean = L[1.0].mean(axis=0)
    err = L[1.0].std(axis=0, ddof=1) / np.sqrt(reps)
    assert np.all(np.abs(mean - expected) <= 4 * err + 1e-3 * expected), mean / expected


def test_hot_corner_bias_shrinks_with_the_step():
    reps = 4
    _, L = _radiance(emitter_cube(KAPPA), [2.0, 1.0, 0.5, 0.0625], reps)
    ref = L[0.0625][..., 1].sum(axis=1)                         # luminance summed over the plane points, per rep
    bias = {f: abs(L[f][..., 1].sum(axis=1).mean() / ref.mean() - 1) for f in (2.0, 1.0, 0.5)}
    assert bias[2.0] > 2 * bias[1.0] > 4 * bias[0.5], bias
    assert bias[0.5] < 2e-3, bias


def test_default_step_follows_the_optical_depth_per_voxel():
    from flamespec.render.nee import THIN_VOXEL_TAU, optical_depth_per_voxel
    from flamespec.transport.scatter import ScatteringSpec

    thick = _uniform_cube()                                   # kappa dx = 1/8 > THIN_VOXEL_TAU: 1/2 voxel
    assert optical_depth_per_voxel(thick) == np.float64(KAPPA * S / 8)
    assert PathTracer(thick).shadow_step == 0.5 * S / 8
    thin = dataclasses.replace(thick, weights=np.full((1, 8, 8, 8), 0.5 * THIN_VOXEL_TAU * 8))
    assert PathTracer(thin).shadow_step == S / 8                 # tau per voxel 0.05: whole-voxel steps
    # scattering is extinction too: it pushes the thin medium back to half-voxel steps
    sc = ScatteringSpec(np.full(3, 2 * THIN_VOXEL_TAU * 8 / S))
    assert PathTracer(thin, scattering=sc).shadow_step == 0.5 * S / 8
    assert PathTracer(thin, shadow_step_fraction=0.25).shadow_step == 0.25 * S / 8   # a stated step is kept
