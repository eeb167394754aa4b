"""Next-event estimation toward the flame with MIS (issue 11, part 2): unbiased against the point estimator.

Facts: the solid-angle density of emission-sampled directions integrates to 1 over the sphere (dV = t^2 dt dw);
the MIS estimator (light + BSDF, balance heuristic) and the point estimator (shadow rays to emission-sampled
points) estimate the same integral, so their means agree within 4 sigma, also for a self-absorbing emitter and for
surface points right next to it; two independent half renders give the Monte-Carlo noise of their mean.
"""

import numpy as np
import pytest
from emitter_cube import S, emitter_cube

from flamespec.render.geometry import Scene, quad_mesh
from flamespec.render.noise import relative_rms_noise
from flamespec.render.nee_pdf import direction_pdf
from flamespec.render.pathtrace import PathTracer
from flamespec.transport.grid import GridSpec


@pytest.mark.parametrize("backend", ["numpy", "numba"])
def test_direction_pdf_integrates_to_one(backend):
    rng = np.random.default_rng(0)
    g = GridSpec([0, 0, 0], [1, 2, 3], (4, 5, 6))
    q = rng.random((4, 5, 6))
    q /= q.sum() * np.prod(g.spacing)
    n = 100_000 if backend == "numba" else 20_000
    for x in ([0.5, 1.0, 1.5], [2.5, -1.0, 0.2]):
        u = rng.normal(size=(n, 3))
        u /= np.linalg.norm(u, axis=1)[:, None]
        p = direction_pdf(np.tile(x, (n, 1)), u, g, q, backend=backend)
        integral = 4 * np.pi * p.mean()
        sigma = 4 * np.pi * p.std() / np.sqrt(n)
        assert abs(integral - 1.0) < 4 * sigma + 1e-9


def test_direction_pdf_backends_agree():
    rng = np.random.default_rng(1)
    g = GridSpec([-1, 0, 0], [1, 1, 2], (5, 3, 4))
    q = rng.random((5, 3, 4))
    o = rng.uniform(-2, 3, (500, 3))
    d = rng.normal(size=(500, 3))
    d /= np.linalg.norm(d, axis=1)[:, None]
    np.testing.assert_allclose(direction_pdf(o, d, g, q, backend="numba"), direction_pdf(o, d, g, q, backend="numpy"),
                               rtol=1e-10, atol=1e-14)


@pytest.mark.parametrize("kappa", [1e-6, 30.0])
def test_mis_and_point_estimators_agree(kappa):
    med = emitter_cube(kappa)
    floor = quad_mesh([-3, -3, -S / 2 - 0.02], [6, 0, 0], [0, 6, 0], albedo=0.5)
    scene = Scene([floor], 3)
    # points from 2 cm under the cube's corner (near field: 1/r^2 of the point estimator) to 1 m away
    x = np.array([0.03, 0.1, 0.3, 1.0])
    pts = np.column_stack([x, np.zeros(4), np.full(4, -S / 2 - 0.02)])
    nrm = np.tile([0.0, 0.0, 1.0], (4, 1))
    alb = np.full((4, 3), 0.5)
    means, errs = [], []
    for est, n in (("mis", 64), ("point", 256)):
        pt = PathTracer(med, scene, light_samples=n, bounces=0, estimator=est)
        L = np.stack([pt.surface_radiance(pts, nrm, alb, np.random.default_rng([k, 9])) for k in range(16)])
        means.append(L.mean(axis=0))
        errs.append(L.std(axis=0, ddof=1) / np.sqrt(L.shape[0]))
    diff = np.abs(means[0] - means[1])
    assert np.all(diff <= 4 * np.hypot(errs[0], errs[1]) + 1e-9 * means[1]), (means[0] / means[1])
    assert np.all(means[0] > 0)


def test_relative_rms_noise_of_known_variance():
    rng = np.random.default_rng(2)
    truth = np.full((200, 200), 10.0)
    a, b = truth + rng.normal(0, 1.0, truth.shape), truth + rng.normal(0, 1.0, truth.shape)
    # each half has sigma 1, their mean sigma 1/sqrt(2): relative 0.0707
    assert relative_rms_noise(a, b) == pytest.approx(1 / np.sqrt(2) / 10.0, rel=0.02)
    assert relative_rms_noise(truth, truth) == 0.0


def test_radical_inverse_and_pass_stratification():
    from flamespec.render.qmc import PassSequence, radical_inverse

    assert [radical_inverse(k, 2) for k in range(4)] == [0.0, 0.5, 0.25, 0.75]
    assert radical_inverse(5, 3) == pytest.approx(7 / 9)          # 5 = 12 in base 3 -> 0.21 = 2/3 + 1/9
    seq = PassSequence.for_render(0, 50, (2, 3), seed=4)
    u = np.stack([seq.at(k).uniforms(np.arange(50)) for k in range(16)])     # (passes, pixels, cols)
    assert np.all((u >= 0) & (u < 1))
    # 16 = 2^4 passes: each pixel's base-2 column puts one point in each sixteenth of [0, 1)
    strata = np.sort(np.floor(u[:, :, 0] * 16), axis=0)
    assert np.all(strata == np.arange(16)[:, None])


def test_quasi_random_mis_agrees_with_point_estimator():
    """Rotated Halton light strata and cosine directions over 8 passes, 12 independent rotations (seeds): the mean
    is the point estimator's within 4 sigma (self-absorbing emitter, near-field points, one bounce)."""
    from flamespec.render.qmc import PassSequence

    med = emitter_cube(30.0)
    floor = quad_mesh([-3, -3, -S / 2 - 0.02], [6, 0, 0], [0, 6, 0], albedo=0.5)
    wall = quad_mesh([-3, 0.3, -S / 2 - 0.02], [6, 0, 0], [0, 0, 3], albedo=0.5)
    scene = Scene([floor, wall], 3)
    x = np.array([0.03, 0.1, 0.3, 1.0])
    pts = np.column_stack([x, np.zeros(4), np.full(4, -S / 2 - 0.02)])
    nrm = np.tile([0.0, 0.0, 1.0], (4, 1))
    alb = np.full((4, 3), 0.5)
    qmc = PathTracer(med, scene, light_samples=4, bounces=1, quasi_random=True)
    per_seed = []
    for seed in range(12):
        seq = PassSequence.for_render(0, 4, (2,) * 4 + (3, 5), seed)
        per_seed.append(np.mean([qmc.surface_radiance(pts, nrm, alb, np.random.default_rng([seed, k, 5]),
                                                      qmc=(seq.at(k), np.arange(4))) for k in range(8)], axis=0))
    per_seed = np.array(per_seed)
    point = PathTracer(med, scene, light_samples=64, bounces=1, estimator="point")
    Lp = np.stack([point.surface_radiance(pts, nrm, alb, np.random.default_rng([k, 9])) for k in range(16)])
    m, e = per_seed.mean(axis=0), per_seed.std(axis=0, ddof=1) / np.sqrt(per_seed.shape[0])
    m0, e0 = Lp.mean(axis=0), Lp.std(axis=0, ddof=1) / np.sqrt(Lp.shape[0])
    assert np.all(np.abs(m - m0) <= 4 * np.hypot(e, e0)), m / m0


def test_mis_light_on_its_bright_box_is_exact_and_unbiased():
    """The MIS light strategy restricted to its bright voxels, with one density per oriented plane of the scene: each
    row's pdf on the sub-box equals the full grid's pdf of that density embedded in it and integrates to 1 over the
    sphere; with the cold voxels dropped (relative 0.5) the estimate keeps the point estimator's mean within 4 sigma
    (the BSDF strategy covers what the light strategy no longer samples)."""
    from flamespec.render.nee import mis_light

    med = emitter_cube(30.0)
    floor = quad_mesh([-3, -3, -S / 2 - 0.02], [6, 0, 0], [0, 6, 0], albedo=0.5)
    scene = Scene([floor], 3)
    pt = PathTracer(med, scene, light_samples=16, bounces=0)
    light = mis_light(pt.sampler, scene, relative=0.5)
    assert light.density.shape == (13, 3, 3, 4) and np.all(light.density > 0)    # the hot corner T[3:, 3:, 2:]
    np.testing.assert_allclose(light.density.sum(axis=(1, 2, 3)) * np.prod(light.grid.spacing), 1.0)
    rng = np.random.default_rng(7)
    o = rng.uniform(-0.3, 0.3, (2000, 3))
    d = rng.uniform(-0.02, S / 2, (2000, 3)) - o                  # toward the hot corner and around it
    d /= np.linalg.norm(d, axis=1)[:, None]
    i0 = np.rint((np.asarray(light.grid.bounds_min) - med.grid.bounds_min) / np.asarray(med.grid.spacing)).astype(int)
    for k in (0, 1, 6, 12):
        emb = np.zeros(med.grid.shape)
        emb[i0[0]:i0[0] + 3, i0[1]:i0[1] + 3, i0[2]:i0[2] + 4] = light.density[k]
        full = direction_pdf(o, d, med.grid, emb)
        assert np.count_nonzero(full) > 100
        rows = np.full(o.shape[0], k)
        for backend in ("numba", "numpy"):
            np.testing.assert_allclose(direction_pdf(o, d, light.grid, light.density, backend=backend, rows=rows),
                                       full, rtol=1e-9, atol=1e-12)
        u = rng.normal(size=(100_000, 3))
        u /= np.linalg.norm(u, axis=1)[:, None]
        pk = direction_pdf(np.tile([0.2, 0.1, -0.07], (u.shape[0], 1)), u, light.grid, light.density,
                           rows=np.full(u.shape[0], k))
        assert abs(4 * np.pi * pk.mean() - 1.0) < 4 * 4 * np.pi * pk.std() / np.sqrt(u.shape[0])
    # points on the floor use the floor's (upward) densities, others the plain one
    x = np.array([0.0, 0.03, 0.06, 0.1])
    pts = np.column_stack([x, np.zeros(4), np.full(4, -S / 2 - 0.02)])
    nrm = np.tile([0.0, 0.0, 1.0], (4, 1))
    cls = light.classes(pts, nrm)
    assert np.all(cls > 0) and np.all((cls - 1) // 6 == (cls[0] - 1) // 6)       # one plane, rings by distance
    assert np.all(light.classes(pts + 0.01, nrm) == 0)
    object.__setattr__(pt, "_mis", light)
    # near the cube, where the BSDF rays see the dropped (cold) voxels often enough to measure their light
    alb = np.full((4, 3), 0.5)
    point = PathTracer(med, scene, light_samples=256, bounces=0, estimator="point")
    stats = []
    for tracer in (pt, point):
        L = np.stack([tracer.surface_radiance(pts, nrm, alb, np.random.default_rng([k, 17])) for k in range(32)])
        stats.append((L.mean(axis=0), L.std(axis=0, ddof=1) / np.sqrt(L.shape[0])))
    (m, e), (m0, e0) = stats
    assert np.all(np.abs(m - m0) <= 4 * np.hypot(e, e0)), m / m0


def test_ray_box_span_backends_agree():
    from flamespec.render.nee_pdf import ray_box_span

    rng = np.random.default_rng(3)
    o = rng.uniform(-2, 2, (3000, 3))
    d = rng.normal(size=(3000, 3))
    d[:300, 0] = 0.0                                   # rays parallel to a slab
    d[300:400, 1:] = 0.0
    d /= np.linalg.norm(d, axis=1)[:, None]
    lo, hi = np.array([-0.5, -0.2, 0.0]), np.array([0.7, 0.4, 1.1])
    a0, a1 = ray_box_span(o, d, lo, hi, backend="numpy")
    b0, b1 = ray_box_span(o, d, lo, hi, backend="numba")
    hit = a1 > a0
    assert hit.sum() > 100 and hit[:400].sum() > 5 and np.array_equal(hit, b1 > b0)
    np.testing.assert_allclose(b0[hit], a0[hit], rtol=1e-12)
    np.testing.assert_allclose(b1[hit], a1[hit], rtol=1e-12)


def test_mis_light_plane_rows_fit_the_memory_cap(monkeypatch):
    import flamespec.render.nee as nee

    med = emitter_cube(1e-6)
    scene = Scene([quad_mesh([-3, -3, -S / 2 - 0.02], [6, 0, 0], [0, 6, 0], albedo=0.5)], 3)
    sampler = PathTracer(med, scene).sampler
    assert nee.mis_light(sampler, scene).density.shape[0] == 1 + 2 * len(nee.RING_AT)
    monkeypatch.setattr(nee, "MAX_DENSITY_VALUES", 6 ** 3 * 5)                      # room for the plain row only
    light = nee.mis_light(sampler, scene)
    assert light.density.shape[0] == 1 and light.normals.shape == (0, 3)
    assert np.all(light.classes(np.zeros((3, 3)), np.tile([0.0, 0, 1], (3, 1))) == 0)
