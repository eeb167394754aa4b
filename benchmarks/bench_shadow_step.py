"""Shadow / secondary-ray march step: error against time of the path tracer's ``shadow_step_fraction``.

Every secondary ray of the lit-scene estimator (NEE light and BSDF rays, patch shadow rays) integrates the flame's
emission and transmittance with the midpoint scheme of :func:`flamespec.transport.scatter.march_interval` at a step
``shadow_step_fraction x`` the smallest voxel edge.  For each step in ``--steps`` the same random streams are used
(same seeds, same passes: the draws of the estimator do not depend on the step), so the differences between steps
are the step's bias, not noise.

* ``cube``: a uniform emitting / absorbing cube (edge S = 0.1 m, kappa S = 1, 8^3 voxels) 0.1 m above a plane.
  Closed form: E(x) = j int_V exp(-kappa s(y)) cos / d^2 dV (s = the path inside the cube from y toward x),
  computed by a 96^3 midpoint volume quadrature with the chord s exact (a ray-box slab test); L = rho E / pi.
  The uniform field is constant under trilinear interpolation and P&P eq. 3 is exact per segment for constant
  coefficients, so any step dependence here is a scheme error (an offset, a missing half step), not quadrature.
* ``hot-cube``: the test cube with a hot corner (tests/render/emitter_cube.py, 6^3, kappa S = 1), reference the
  finest step.
* showcases (``--scenes``): the lit-surface mean (luminance Y over the lit surface pixels seen directly, mask of
  :func:`flamespec.render.noise.lit_surface_mask` from the reference) and the image (relative RMS difference over
  that mask) of ``--passes`` one-sample passes, against the finest step; the noise of each difference is the
  standard error of the per-pass differences (same streams), the noise of the mean itself that of the per-pass means.

Usage::

    python benchmarks/bench_shadow_step.py [--size 160x120] [--passes 16] [--steps 2,1,0.5,0.25,0.125]
        [--scenes pool-fire-floor,brick-wall-behind-flame] [--no-cube]
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import subprocess
import time

import numpy as np

from flamespec.render.assemble import build_medium
from flamespec.render.geometry import Scene, quad_mesh
from flamespec.render.noise import lit_surface_mask
from flamespec.render.options import RenderOptions
from flamespec.render.pathtrace import PathTracer
from flamespec.render.showcase import SHOWCASES
from flamespec.transport.grid import GridSpec
from flamespec.transport.medium import Medium, MediumTables

S = 0.1
J = np.array([1.0, 2.0, 3.0])


def _uniform_cube(kappa, shape=(8, 8, 8)):
    grid = GridSpec([-S / 2] * 3, [S / 2] * 3, shape)
    tables = MediumTables([250.0, 2500.0], np.full((1, 2, 3), kappa), np.tile(J, (1, 2, 1)), ("x",),
                          channel_kind="xyz")
    return Medium(grid, np.full(shape, 1000.0), np.ones(shape), tables)


def hot_cube(kappa, shape=(6, 6, 6)):
    """The cube of tests/render/emitter_cube.py: j = J where T = 2000 K (one corner), 0.05 J elsewhere."""
    grid = GridSpec([-S / 2] * 3, [S / 2] * 3, shape)
    tables = MediumTables([300.0, 2000.0], np.full((1, 2, 3), kappa), np.array([[0.05 * J, J]]), ("x",),
                          channel_kind="xyz")
    T = np.full(shape, 300.0)
    T[3:, 3:, 2:] = 2000.0
    return Medium(grid, T, np.ones(shape), tables)


def _chord_to(y, x):
    """Length inside the cube [-S/2, S/2]^3 of the segment from the points y (inside) to the point x (outside)."""
    v = x[None, :] - y
    d = np.linalg.norm(v, axis=1)
    u = v / d[:, None]
    with np.errstate(divide="ignore"):
        t = np.where(u > 0, (S / 2 - y) / u, np.where(u < 0, (-S / 2 - y) / u, np.inf))
    return np.minimum(t.min(axis=1), d), d, u


def cube_exact(x, kappa, n=96):
    """E(x) / j for the uniform cube and a plane point x with normal +z (volume midpoint quadrature)."""
    c = (np.arange(n) + 0.5) / n * S - S / 2
    Y = np.stack(np.meshgrid(c, c, c, indexing="ij"), -1).reshape(-1, 3)
    out = []
    for xi in x:
        s, d, u = _chord_to(Y, xi)
        cos = np.maximum(-u[:, 2], 0.0)
        out.append(np.sum(np.exp(-kappa * s) * cos / d ** 2) * (S / n) ** 3)
    return np.array(out)


def _cube_rows(name, med, steps, ref_values, h=0.1, reps=6, nL=64):
    floor = quad_mesh([-1, -1, -S / 2 - h], [2, 0, 0], [0, 2, 0], albedo=0.5)
    base = PathTracer(med, Scene([floor], 3), light_samples=nL, bounces=0)
    x = np.array([0.0, 0.1, 0.2, 0.4])
    pts = np.column_stack([x, np.zeros(4), np.full(4, -S / 2 - h)])
    nrm = np.tile([0.0, 0.0, 1.0], (4, 1))
    rho = np.full((4, 3), 0.5)
    res = {}
    for f in steps:
        pt = dataclasses.replace(base, shadow_step_fraction=f)
        c0 = time.process_time()
        Ls = np.stack([pt.surface_radiance(pts, nrm, rho, np.random.default_rng(k))[:, 1] for k in range(reps)])
        res[f] = (Ls, (time.process_time() - c0) / reps)
    ref = ref_values if ref_values is not None else res[min(steps)][0].mean(axis=0)
    lines = []
    for f in steps:
        Ls, c = res[f]
        rel = Ls.mean(axis=0) / ref - 1
        if ref_values is None:
            dif = Ls / res[min(steps)][0] - 1
            se = dif.std(axis=0, ddof=1) / np.sqrt(reps)
        else:
            se = Ls.std(axis=0, ddof=1) / np.sqrt(reps) / ref
        lines.append(f"| {name} | {f:g} | " + " | ".join(f"{r:+.2%} +- {e:.2%}" for r, e in zip(rel, se)) +
                     f" | {c:.3f} |")
        print(lines[-1], flush=True)
    return lines


def _scene_rows(name, steps, W, H, passes):
    sc = SHOWCASES[name](width=W, height=H, spp=1)
    medium, _ = build_medium(sc.volume, "xyz", RenderOptions(mode="xyz").spectral)
    base = sc.guided(sc.tracer(medium))
    base.render(sc.camera, spp=1, seed=99, progress=False)     # warm-up: every kernel compiled (parallel ones too)
    imgs, cpu, wall = {}, {}, {}
    for f in steps:
        pt = dataclasses.replace(base, shadow_step_fraction=f)
        c0, t0 = time.process_time(), time.perf_counter()
        imgs[f] = np.stack([pt.render(sc.camera, spp=1, seed=0, first_pass=k, progress=False)[..., 1]
                            for k in range(passes)])
        cpu[f], wall[f] = (time.process_time() - c0) / passes, (time.perf_counter() - t0) / passes
        print(f"  {name} step {f:g}: {cpu[f]:.2f} s CPU / {wall[f]:.2f} s wall per pass", flush=True)
    fr = min(steps)
    mask = lit_surface_mask(sc.camera, base.scene, imgs[fr].mean(axis=0),
                            box=(sc.volume.bounds_min, sc.volume.bounds_max))
    m_ref = imgs[fr][:, mask].mean(axis=1)                        # per pass
    noise_mean = m_ref.std(ddof=1) / np.sqrt(passes) / m_ref.mean()
    lines = []
    for f in steps:
        m = imgs[f][:, mask].mean(axis=1)
        rel = m.mean() / m_ref.mean() - 1
        se = (m - m_ref).std(ddof=1) / np.sqrt(passes) / m_ref.mean()
        a, b = imgs[f].mean(axis=0)[mask], imgs[fr].mean(axis=0)[mask]
        img_rms = np.sqrt(np.mean((a - b) ** 2)) / b.mean()
        lines.append(f"| {name} | {f:g} | {rel:+.2%} +- {se:.2%} | {img_rms:.2%} | {noise_mean:.2%} | "
                     f"{cpu[f]:.2f} / {wall[f]:.2f} | {cpu[f] / cpu[1.0] if 1.0 in cpu else np.nan:.2f} |")
        print(lines[-1], flush=True)
    return lines


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--size", default="160x120")
    ap.add_argument("--passes", type=int, default=16)
    ap.add_argument("--steps", default="2,1,0.5,0.25,0.125")
    ap.add_argument("--scenes", default="pool-fire-floor,brick-wall-behind-flame")
    ap.add_argument("--no-cube", action="store_true")
    a = ap.parse_args(argv)
    W, H = (int(v) for v in a.size.lower().split("x"))
    steps = [float(v) for v in a.steps.split(",")]
    up = subprocess.run(["uptime"], capture_output=True, text=True).stdout.strip()
    out = [f"`uptime` before: {up}", ""]
    if not a.no_cube:
        kappa = 1.0 / S
        x = np.array([0.0, 0.1, 0.2, 0.4])
        pts = np.column_stack([x, np.zeros(4), np.full(4, -S / 2 - 0.1)])
        ref = 0.5 / np.pi * J[1] * cube_exact(pts, kappa)
        out += ["| case | shadow step [voxel] | x = 0 | x = 0.1 m | x = 0.2 m | x = 0.4 m | CPU s / call |",
                "|---|---:|---:|---:|---:|---:|---:|"]
        out += _cube_rows("uniform cube vs closed form", _uniform_cube(kappa), steps, ref)
        out += _cube_rows("hot-corner cube vs finest step", hot_cube(kappa), steps + [0.0625], None)
        out.append("")
    out += [f"{W}x{H}, {a.passes} one-sample passes (seed 0, passes 0..{a.passes - 1}) per step, XYZ, numba, the "
            "showcase's default estimator (its patch pre-pass built once, shared by all steps).", "",
            "| showcase | shadow step [voxel] | lit-surface mean vs finest (+- noise of the difference) | "
            "image rel. RMS diff | noise of the mean | CPU / wall s per pass | CPU vs step 1 |",
            "|---|---:|---:|---:|---:|---:|---:|"]
    for name in [s for s in a.scenes.split(",") if s]:
        out += _scene_rows(name, steps, W, H, a.passes)
    out += ["", f"Load after: {os.getloadavg()[0]:.2f}."]
    print("\n".join(out))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
