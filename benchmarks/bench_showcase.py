"""Lit scenes: noise against time of the path tracer's surface estimators, equal time, on the three showcases.

For each showcase (:data:`flamespec.render.showcase.SHOWCASES`, XYZ mode, numba) at ``W x H`` pixels and each
estimator -- ``default`` (the showcase's settings: NEE + MIS with its light samples, and a learned direction guide
for the BSDF ray where the showcase asks for one, :mod:`flamespec.render.guiding`; the guide's pre-pass counts in
the time), ``mis-4`` (NEE toward emission-sampled points, 4 light samples + one cosine BSDF direction, balance
heuristic, :mod:`flamespec.render.nee`: the estimator of run 3) and ``point`` (the estimator before issue 11:
shadow rays to emission-sampled points, transmittance-only bounce rays) -- one-sample passes with seeds 0, 1, 2, ...
are rendered until the time budget is spent (at least 2 passes).  The noise is estimated without a reference (:mod:`flamespec.render.noise`): the even and
odd passes are two independent half images, and the relative RMS noise of their mean is
``sqrt(mean((a - b)^2) / 4) / mean((a + b) / 2)`` over the lit surface pixels seen directly (not through the
flame's box; luminance >= 10 % of the 90th percentile of such pixels).  Also listed: wall and CPU seconds per pass
(the machine is shared: wall times under load are inflated, CPU seconds less so), the pass count reaching 2 %
(noise ~ 1 / sqrt(passes)) and the wall / CPU seconds that takes (passes x seconds per pass + the guide's pre-pass).

Usage::

    python benchmarks/bench_showcase.py [--quick] [--size WxH] [--seconds S] [--only NAME]
        [--estimators default,mis-4,point,patches,no-patches]

``patches`` / ``no-patches``: the showcase's settings with bright surface patches sampled at bounce origins of depth
< min(bounces, 2) and 1 light sample at bounce points / without patches and with ``light_samples`` at bounce points
(:mod:`flamespec.render.patch_lights`; the pre-pass counts in the time).
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import subprocess
import time
from pathlib import Path

import numpy as np

from flamespec.render.assemble import build_medium
from flamespec.render.noise import lit_surface_mask, relative_rms_noise
from flamespec.render.options import RenderOptions
from flamespec.render.showcase import SHOWCASES

HERE = Path(__file__).resolve().parent
RESULTS = HERE / "results"


def _passes(tracer, camera, budget_s, min_passes=2):
    """Accumulate one-sample passes into two independent half renders until the budget is spent: the even passes
    are passes 0, 1, 2, ... of a render with seed 0, the odd ones of a render with seed 1 (two independent
    rotations of the quasi-random sequences, and independent random streams)."""
    acc = [None, None]
    n, t0, c0 = 0, time.perf_counter(), time.process_time()
    while n < min_passes or time.perf_counter() - t0 < budget_s:
        img = tracer.render(camera, spp=1, seed=n % 2, first_pass=n // 2, progress=False)
        k = n % 2
        acc[k] = img if acc[k] is None else acc[k] + img
        n += 1
        if n % 2 == 0 and time.perf_counter() - t0 >= budget_s:
            break
    return acc[0] / (n - n // 2), acc[1] / (n // 2), n, time.perf_counter() - t0, time.process_time() - c0


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--quick", action="store_true", help="160x120 pixels, 10 s per estimator")
    ap.add_argument("--seconds", type=float, help="time budget per showcase and estimator (default 60)")
    ap.add_argument("--only", choices=list(SHOWCASES), help="one showcase")
    ap.add_argument("--estimators", default="default,mis-4,point", help="comma-separated: default, mis-4, point")
    ap.add_argument("--out", help="write the table here (default: results/showcase-run.md; not with --quick)")
    ap.add_argument("--size", help="WxH pixels (default 640x480, 160x120 with --quick)")
    a = ap.parse_args(argv)
    W, H = (160, 120) if a.quick else (640, 480)
    if a.size:
        W, H = (int(x) for x in a.size.lower().split("x"))
    budget = a.seconds or (10.0 if a.quick else 60.0)
    uptime = subprocess.run(["uptime"], capture_output=True, text=True).stdout.strip()
    lines = [f"# Lit scenes: noise vs time, equal time (benchmarks/bench_showcase.py{' --quick' if a.quick else ''})",
             "", f"{W}x{H} pixels, XYZ mode, numba, {budget:g} s per showcase and estimator (one-sample passes "
             f"until the budget is spent; the guide's pre-pass counts in it). `uptime` before: {uptime}.", "",
             "| showcase | estimator | light samples / bounces / guide, QMC | passes | time [s] | s / pass (wall / CPU) | "
             "rel. RMS noise (lit surfaces) | per pass | pre-pass [s] (wall / CPU) | passes for 2 % | "
             "s for 2 % (wall / CPU) |",
             "|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for name in ([a.only] if a.only else list(SHOWCASES)):
        sc = SHOWCASES[name](width=W, height=H, spp=1)
        medium, _ = build_medium(sc.volume, "xyz", RenderOptions(mode="xyz").spectral)
        base = sc.tracer(medium)
        mask = None
        tiny = sc.camera.__class__(**{**dataclasses.asdict(sc.camera), "width": 8, "height": 6})
        for est in a.estimators.split(","):
            if est in ("default", "patches", "no-patches"):
                t0, c0 = time.perf_counter(), time.process_time()
                s2 = sc if est == "default" else (
                    dataclasses.replace(sc, patches=0, indirect_light_samples=None) if est == "no-patches" else
                    dataclasses.replace(sc, patches=min(sc.bounces, 2), indirect_light_samples=1))
                tracer = s2.guided(base)
                tg, cg = time.perf_counter() - t0, time.process_time() - c0
            else:
                tracer = dataclasses.replace(base, estimator="mis" if est == "mis-4" else "point", light_samples=4,
                                             quasi_random=False)
                tg = cg = 0.0
            tracer.render(tiny, spp=1, progress=False)                      # warm-up: kernels compiled
            ea, eb, n, t, c = _passes(tracer, sc.camera, budget - tg)
            if mask is None:
                mask = lit_surface_mask(sc.camera, tracer.scene, 0.5 * (ea + eb)[..., 1],
                                        box=(sc.volume.bounds_min, sc.volume.bounds_max))
            noise = relative_rms_noise(ea, eb, mask)
            need = int(np.ceil(n * (noise / 0.02) ** 2))
            g = ("guide" if tracer.guide is not None else "-") + (", QMC" if tracer.quasi_random else "") + \
                (", patches" if tracer.patch_lights is not None else "")
            lines.append(f"| {name} | {est} | {tracer.light_samples} / {tracer.bounces} / {g} | {n} | {t + tg:.1f} | "
                         f"{t / n:.2f} / {c / n:.2f} | {noise:.1%} | {noise * np.sqrt(n):.3f} | {tg:.1f} / {cg:.1f} | "
                         f"{need} | {need * t / n + tg:.0f} / "
                         f"{need * c / n + cg:.0f} |")
            print(lines[-1], flush=True)
    lines += ["", f"Load after: {os.getloadavg()[0]:.2f} (2 cores shared by several sessions)."]
    text = "\n".join(lines) + "\n"
    print(text)
    if not a.quick:
        RESULTS.mkdir(exist_ok=True)
        Path(a.out or RESULTS / "showcase-run.md").write_text(text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
