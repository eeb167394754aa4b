"""Path guiding of the BSDF ray (issue 11, part 2): a learned direction density keeps the estimator unbiased.

Facts: the guide's bins are equal solid-angle zones, so its density integrates to 1 over the sphere and the mixture
alpha cos/pi + (1 - alpha) p_G too; directions drawn from it fall in each bin with its probability; with the guide
(and with fewer light samples at bounce points) the surface radiance has the mean of the point estimator within
4 sigma, and a closed room still returns a P (1 + a + a^2) after two bounces (energy conservation).
"""

import dataclasses

import numpy as np
import pytest
from emitter_cube import assert_room_flux, closed_room, emitter_cube, floor_and_wall

from flamespec.errors import ValidationError
from flamespec.render.camera import PinholeCamera
from flamespec.render.guiding import build_guide, train_guide
from flamespec.render.pathtrace import PathTracer


def _lobe_guide(levels=1):
    rng = np.random.default_rng(0)
    n = 20000
    pts = rng.uniform(0, 1, (n, 3))
    d = rng.normal(size=(n, 3)) * 0.3 + [0.0, 0.6, 0.8]
    d /= np.linalg.norm(d, axis=1)[:, None]
    return build_guide(pts, d, rng.random(n), [0, 0, 0], [1, 1, 1], cells=(2, 2, 2), levels=levels, min_samples=50)


@pytest.mark.parametrize("levels", [1, 3])
def test_guide_density_normalised_and_sampled_as_stated(levels):
    g = _lobe_guide(levels)
    assert np.all(g.alpha[1:] < 1) and g.alpha[0] == 1.0
    rng = np.random.default_rng(1)
    n = 200_000
    u = rng.normal(size=(n, 3))
    u /= np.linalg.norm(u, axis=1)[:, None]
    cells = g.cells(np.tile([0.3, 0.7, 0.2], (n, 1)))
    nrm = np.tile([0.0, 0.0, 1.0], (n, 1))
    for p in (g.pdf(cells, u), g.mixture_pdf(cells, nrm, u)):
        integral, sigma = 4 * np.pi * p.mean(), 4 * np.pi * p.std() / np.sqrt(n)
        assert abs(integral - 1.0) < 4 * sigma
    # directions drawn from the cell's distribution land in each bin with the bin's probability
    c = int(cells[0])
    w = g.sample(cells, rng.random(n), rng.random(n), rng.random(n))
    np.testing.assert_allclose(np.linalg.norm(w, axis=1), 1.0, rtol=1e-12)
    freq = np.bincount(g.bins(w), minlength=g.prob.shape[1]) / n
    pr = g.prob[c]
    assert np.all(np.abs(freq - pr) <= 5 * np.sqrt(pr * (1 - pr) / n) + 1e-12)


def test_guide_rejects_negative_values():
    with pytest.raises(ValidationError):
        build_guide(np.zeros((2, 3)), np.tile([0, 0, 1.0], (2, 1)), [1.0, -1.0], [0, 0, 0], [1, 1, 1])


def _scene():
    return floor_and_wall()[0]


def test_guided_mis_agrees_with_point_estimator():
    """Floor and wall near a self-absorbing emitter, one bounce: guided MIS (also with 1 light sample at bounce points)
    has the point estimator's mean within 4 sigma."""
    med = emitter_cube(30.0)
    sc, pts, nrm, alb = floor_and_wall()
    cam = PinholeCamera((0.0, -0.6, 0.2), (0.0, 0.1, 0.0), (0, 0, 1), 70.0, 32, 24)
    base = PathTracer(med, sc, light_samples=8, bounces=1)
    guide = train_guide(base, cam, seed=3, scale=1, iterations=2, cells=(2, 2, 2), levels=2)
    assert guide is not None and np.any(guide.alpha < 1)
    runs = {"guided": dataclasses.replace(base, guide=guide),
            "guided, 1 light sample at bounces": dataclasses.replace(base, guide=guide, indirect_light_samples=1),
            "point": PathTracer(med, sc, light_samples=32, bounces=1, estimator="point")}
    stats = {}
    for name, pt in runs.items():
        L = np.stack([pt.surface_radiance(pts, nrm, alb, np.random.default_rng([k, 11])) for k in range(24)])
        stats[name] = (L.mean(axis=0), L.std(axis=0, ddof=1) / np.sqrt(L.shape[0]))
    m0, e0 = stats["point"]
    for name in ("guided", "guided, 1 light sample at bounces"):
        m, e = stats[name]
        assert np.all(np.abs(m - m0) <= 4 * np.hypot(e, e0)), (name, m / m0)
        assert np.all(m > 0)


def test_guided_closed_room_conserves_energy():
    """Emitter in a closed room of albedo a, two bounces, guided: the walls return a P (1 + a + a^2)."""
    med, sc, expected = closed_room()
    base = PathTracer(med, sc, light_samples=2, bounces=2)
    cam = PinholeCamera((0.0, -0.9, 0.3), (0.0, 0.0, 0.0), (0, 0, 1), 100.0, 40, 30)
    pt = dataclasses.replace(base, guide=train_guide(base, cam, seed=1, scale=1, cells=(2, 2, 2), levels=2))
    assert_room_flux(pt, sc, expected)


def test_showcase_guided_tracer_has_a_learned_guide():
    from flamespec.render.showcase import ShowcaseScene

    cam = PinholeCamera((0.0, -0.6, 0.2), (0.0, 0.1, 0.0), (0, 0, 1), 70.0, 16, 12)
    base = PathTracer(emitter_cube(30.0), _scene(), light_samples=2, bounces=1)
    assert ShowcaseScene("plain", None, cam).guided(base) is base
    g = ShowcaseScene("guided", None, cam, guide=True).guided(base, seed=2).guide
    assert g is not None and np.all(np.isclose(g.prob.sum(axis=1), 1.0))
