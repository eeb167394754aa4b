"""Bright surfaces as secondary lights (issue 11, part 2): the patch distribution is a normalised pdf, sampled as
stated, and the patch + BSDF balance-heuristic estimator has the mean of the plain estimators (within 4 sigma) and
conserves energy in a closed room."""

import dataclasses

import numpy as np
from emitter_cube import S, assert_room_flux, closed_room, emitter_cube, floor_and_wall

from flamespec.render.patch_lights import build_patch_lights, with_patch_lights
from flamespec.render.pathtrace import PathTracer


def _scene():
    return floor_and_wall()[0]


def test_patch_pdf_integrates_to_one_and_is_sampled_as_stated():
    tracer = PathTracer(emitter_cube(30.0), _scene(), light_samples=2, bounces=1)
    lights = build_patch_lights(tracer, patches=400, seed=1)
    area = lights.slot_area
    assert np.isclose(area.sum(), 6.0)                                   # 2 m x 2 m floor, 2 m x 1 m wall
    assert np.isclose(lights.prob.sum(), 1.0) and np.all(lights.prob[area == 0] == 0)
    assert np.all(lights.prob[area > 0] >= 0.2 * area[area > 0] / area.sum() * (1 - 1e-12))   # defensive share
    # the area pdf integrates to 1 over the surfaces: mean of p_A over uniform points times the total area
    rng = np.random.default_rng(5)
    v0, e1, e2 = lights.v0, lights.e1, lights.e2
    n = 200_000
    ta = 0.5 * np.linalg.norm(np.cross(e1, e2), axis=1)
    tri = np.minimum(np.searchsorted(np.cumsum(ta), rng.random(n) * ta.sum(), side="right"), ta.size - 1)
    s = np.sqrt(rng.random(n))
    r = rng.random(n)
    u, v = s * (1 - r), s * r
    pa = lights.area_pdf(tri, u, v)
    integral, sigma = ta.sum() * pa.mean(), ta.sum() * pa.std() / np.sqrt(n)
    assert abs(integral - 1.0) < 4 * sigma
    # sampled as stated: every sample lies in its triangle and its slot's frequency matches the probability
    tri, u, v, pa, y = lights.sample(n, rng)
    assert np.all((u >= 0) & (v >= 0) & (u + v <= 1 + 1e-12))
    np.testing.assert_allclose(y, v0[tri] + u[:, None] * e1[tri] + v[:, None] * e2[tri])
    slots = lights.slot_of(tri, u, v)
    np.testing.assert_allclose(pa, lights.prob[slots] / area[slots], rtol=1e-12)
    freq = np.bincount(slots, minlength=area.size) / n
    big = lights.prob > 0
    assert np.all(np.abs(freq[big] - lights.prob[big]) <= 5 * np.sqrt(lights.prob[big] / n) + 1.0 / n)
    # uniform within a slot: the mean point of the most probable slot is its centroid
    k = int(np.argmax(lights.prob))
    sel = slots == k
    assert sel.sum() > 500
    t0, uu, vv = tri[sel][0], u[sel], v[sel]
    tri_k, i, j, dn, _ = lights._slots([k])
    nk = lights.n_sub[t0]
    corners = (np.array([[i[0], j[0]], [i[0] + 1, j[0]], [i[0], j[0] + 1]]) if dn[0] == 0 else
               np.array([[i[0] + 1, j[0]], [i[0], j[0] + 1], [i[0] + 1, j[0] + 1]])) / nk
    c = corners.mean(axis=0)
    assert np.all(np.abs([uu.mean() - c[0], vv.mean() - c[1]]) < 5 * np.array([uu.std(), vv.std()]) / np.sqrt(sel.sum()))


def test_patch_mis_agrees_with_plain_estimators():
    """Floor and wall near a self-absorbing emitting cube, one bounce: MIS with patch samples (1 and 2 per point)
    has the mean of plain MIS and of the point estimator within 4 sigma."""
    med = emitter_cube(30.0)
    sc, pts, nrm, alb = floor_and_wall()
    base = PathTracer(med, sc, light_samples=8, bounces=1)
    lights = build_patch_lights(base, patches=2000, seed=3)
    runs = {"patches": dataclasses.replace(base, patch_lights=lights),
            "2 patch samples, 1 light sample at bounces": dataclasses.replace(
                base, patch_lights=dataclasses.replace(lights, samples=2), indirect_light_samples=1),
            "mis": base,
            "point": PathTracer(med, sc, light_samples=32, bounces=1, estimator="point")}
    stats = {}
    for name, pt in runs.items():
        L = np.stack([pt.surface_radiance(pts, nrm, alb, np.random.default_rng([k, 13])) for k in range(24)])
        stats[name] = (L.mean(axis=0), L.std(axis=0, ddof=1) / np.sqrt(L.shape[0]))
    for ref in ("mis", "point"):
        m0, e0 = stats[ref]
        for name in ("patches", "2 patch samples, 1 light sample at bounces"):
            m, e = stats[name]
            assert np.all(np.abs(m - m0) <= 4 * np.hypot(e, e0)), (name, ref, m / m0)
            assert np.all(m > 0)
    # the wall points' indirect light (from the floor under the cube) is what the patches sample: less noise there
    assert np.all(stats["patches"][1][2:] < stats["mis"][1][2:])


def test_patch_lights_closed_room_conserves_energy():
    """Emitter in a closed room of albedo a, two bounces, patch samples at the first: the walls return a P (1 + a + a^2)."""
    med, sc, expected = closed_room()
    base = PathTracer(med, sc, light_samples=2, bounces=2)
    pt = dataclasses.replace(base, patch_lights=build_patch_lights(base, patches=600, seed=2))
    assert_room_flux(pt, sc, expected)


def test_with_patch_lights_is_the_showcase_default_and_unbiased():
    """Scene-file renders (pipeline) get the showcases' default: patches at bounce origins of depth < min(bounces, 2),
    1 light sample at bounce points; nothing without geometry or bounces; the mean of plain MIS within 4 sigma."""
    med = emitter_cube(30.0)
    assert with_patch_lights(PathTracer(med)).patch_lights is None
    assert with_patch_lights(PathTracer(med, _scene(), bounces=0)).patch_lights is None
    assert with_patch_lights(PathTracer(med, _scene(), bounces=3)).patch_lights.depth == 2
    base = PathTracer(med, _scene(), light_samples=8, bounces=1)
    pt = with_patch_lights(base, seed=2)
    assert pt.patch_lights.depth == 1 and pt.indirect_light_samples == 1 and base.patch_lights is None
    z = -S / 2 - 0.02
    pts = np.array([[0.2, -0.1, z], [0.1, 0.15 - 1e-9, 0.2]])
    nrm = np.array([[0, 0, 1.0], [0, -1.0, 0]])
    alb = np.full((2, 3), 0.6)
    st = []
    for t in (pt, base):
        L = np.stack([t.surface_radiance(pts, nrm, alb, np.random.default_rng([k, 29])) for k in range(16)])
        st.append((L.mean(axis=0), L.std(axis=0, ddof=1) / np.sqrt(L.shape[0])))
    assert np.all(np.abs(st[0][0] - st[1][0]) <= 4 * np.hypot(st[0][1], st[1][1])), st[0][0] / st[1][0]
