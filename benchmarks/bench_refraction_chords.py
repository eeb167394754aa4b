"""Bent rays: samples per velocity-Verlet chord (``chord_samples``) -- error against time, and the factor
bent / default straight march.

The bent march (:func:`flamespec.transport.refractive.march_refractive`, numba) looks the force ``D = n grad n`` up
once per chord; with ``chord_samples = k`` a chord of ``k h`` is sampled at ``k`` pieces of ~ds, so the force is
looked up once per ``k`` samples and the path is the Verlet polygon of step ``k h`` (second order in it).

Error rows (per flame, mode XYZ, n - 1 exaggerated x1 and x30): against the ds-chord reference (k = 1, the march
before this option), the exit direction error [rad] (max and rms over the rays that cross the box; beside it the
largest deflection itself), the exit point error [voxel], and the image (radiance) error: relative L2 over the
three channels and max abs / peak.  For scale: the exit direction and point against a fine reference (k = 1 at
step_fraction 1/16; its RTE samples differ, so its image is not compared), and the image change that refraction
itself makes (bent k = 1 against the straight march).

Timing: ``candle`` / ``pool-fire`` at resolution 64, 128^2 rays, XYZ and 40 bins, 2 threads; the default straight
march (``march_numba`` defaults: batched, skipping, termination at 1e-6) and the bent march at k = 1, 2, 4, 8 (and
the previous tree's bent march with ``--before-pkg DIR``, a copy of an earlier tree renamed ``flamespec_old``),
alternated in one process, best CPU and wall time of ``--repeat`` rounds; ``uptime`` before and after.

    python benchmarks/bench_refraction_chords.py [--before-pkg DIR] [--repeat 5] [--out FILE]
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import time
from pathlib import Path

import numba
import numpy as np

from flamespec.optics import tables
from flamespec.optics.refractive_index import refractive_index_grid
from flamespec.render import assemble
from flamespec.render.camera import auto_camera
from flamespec.render.flames import EXAMPLES
from flamespec.transport.march_numba import march_numba
from flamespec.transport.refractive import march_refractive, refractive_field

KS = (1, 2, 4, 8, 16)


def uptime() -> str:
    return subprocess.run(["uptime"], capture_output=True, text=True).stdout.strip()


def scene(name, mode, exaggerate=1.0, resolution=64, size=128):
    vol = EXAMPLES[name](resolution)
    med = assemble.build_medium(vol, mode, tables.SpectralOptions(bins=40))[0].with_majorant()
    n = refractive_index_grid(vol, exaggerate=exaggerate)
    o, d = auto_camera(vol, size, size).generate_rays()
    u = np.random.default_rng(0).random(o.shape[0])
    return med, n, o, d, u


def _angle(a, b):
    """Angle between unit vectors (rows), accurate for small angles."""
    return 2.0 * np.arcsin(np.clip(0.5 * np.linalg.norm(a - b, axis=1), 0.0, 1.0))


def error_rows(name, exaggerate):
    med, n, o, d, u = scene(name, "xyz", exaggerate)
    f = refractive_field(n, med.grid)
    voxel = float(med.grid.spacing.min())
    t0, t1 = med.grid.ray_box(o, d)
    hit = t1 > t0
    straight = march_numba(med, o, d, offsets=u, t_min_transmittance=0.0, skip_empty=False)
    fine = march_refractive(med, f, o, d, offsets=u, step_fraction=1.0 / 16.0, chord_samples=1)
    runs = {}
    for k in KS:
        t = time.process_time()
        runs[k] = march_refractive(med, f, o, d, offsets=u, chord_samples=k)
        runs[k] = runs[k] + (time.process_time() - t,)
    ref = runs[1]
    peak = float(ref[0].max())
    deflection = float(_angle(ref[3][hit], d[hit]).max())
    rows = []
    for k in KS:
        L, _, xp, xd, cpu = runs[k]
        ang = _angle(xd[hit], ref[3][hit])
        ang_f = _angle(xd[hit], fine[3][hit])
        pos = np.linalg.norm(xp[hit] - ref[2][hit], axis=1) / voxel
        pos_f = np.linalg.norm(xp[hit] - fine[2][hit], axis=1) / voxel
        rel_l2 = float(np.linalg.norm(L - ref[0]) / np.linalg.norm(ref[0]))
        rows.append((k, float(ang.max()), float(np.sqrt(np.mean(ang ** 2))), float(pos.max()), float(ang_f.max()),
                     float(pos_f.max()), rel_l2, float(np.abs(L - ref[0]).max() / peak), cpu))
    refr = (float(np.linalg.norm(ref[0] - straight) / np.linalg.norm(straight)),
            float(np.abs(ref[0] - straight).max() / peak))
    return rows, deflection, refr


def timing(repeat, before_pkg):
    old = None
    if before_pkg:
        sys.path.insert(0, before_pkg)
        import flamespec_old.transport.grid as ogrid
        import flamespec_old.transport.medium as omed
        import flamespec_old.transport.refractive as oref
        old = (ogrid, omed, oref)
    out = []
    for name in ("candle", "pool-fire"):
        for mode in ("xyz", "spectral"):
            med, n, o, d, u = scene(name, mode)
            f = refractive_field(n, med.grid)
            fns = {"straight": lambda: march_numba(med, o, d, offsets=u)}
            if old is not None:
                ogrid, omed, oref = old
                g, t = med.grid, med.tables
                om = omed.Medium(ogrid.GridSpec(g.bounds_min, g.bounds_max, g.shape), med.temperature, med.weights,
                                 omed.MediumTables(t.temperature, t.kappa, t.emission, t.names, t.channel_kind))
                of = oref.refractive_field(n, om.grid)
                fns["old bent"] = lambda: oref.march_refractive(om, of, o, d, offsets=u, backend="numba")
            for k in KS[:4]:
                fns[f"bent k={k}"] = lambda k=k: march_refractive(med, f, o, d, offsets=u, chord_samples=k)
            for fn in fns.values():
                fn()
            cpu = {k: np.inf for k in fns}
            wall = {k: np.inf for k in fns}
            for _ in range(repeat):
                for key, fn in fns.items():
                    w, c = time.perf_counter(), time.process_time()
                    fn()
                    wall[key] = min(wall[key], time.perf_counter() - w)
                    cpu[key] = min(cpu[key], time.process_time() - c)
            out.append((name, mode, med.n_channels, cpu, wall))
            print(name, mode, {k: round(v, 4) for k, v in cpu.items()}, flush=True)
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--before-pkg", default=None)
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--no-errors", action="store_true")
    ap.add_argument("--out", default=str(Path(__file__).parent / "results" / "refraction_chords.md"))
    args = ap.parse_args(argv)
    numba.set_num_threads(args.threads)
    lines = ["# Bent rays: samples per Verlet chord (error against time) and the factor bent / straight", ""]
    if not args.no_errors:
        lines += [f"Error rows, `uptime` {uptime()}: XYZ, resolution 64, 128^2 rays, step 1/2 voxel; reference the "
                  "ds-chord march (chord_samples 1); 'fine' = chord_samples 1 at step 1/16 voxel (exit only).", "",
                  "| flame | n-1 x | chord_samples | exit dir err max [rad] | rms [rad] | exit point err max [voxel] | "
                  "exit dir err vs fine [rad] | exit point err vs fine [voxel] | image rel L2 | image max abs / peak | "
                  "CPU [s] |", "|---|---|---|---|---|---|---|---|---|---|---|"]
        notes = []
        for name in ("candle", "pool-fire"):
            for ex in (1.0, 30.0):
                rows, defl, refr = error_rows(name, ex)
                for k, a_max, a_rms, p_max, a_f, p_f, l2, mx, cpu in rows:
                    lines.append(f"| {name} | x{ex:g} | {k} | {a_max:.2e} | {a_rms:.2e} | {p_max:.2e} | {a_f:.2e} | "
                                 f"{p_f:.2e} | {l2:.2e} | {mx:.2e} | {cpu:.3f} |")
                    print(lines[-1], flush=True)
                notes.append(f"{name} x{ex:g}: largest deflection {defl:.2e} rad; refraction's own image change "
                             f"(bent k=1 vs straight) rel L2 {refr[0]:.2e}, max abs / peak {refr[1]:.2e}.")
        lines += [""] + [f"* {n}" for n in notes] + [""]
    before = uptime()
    res = timing(args.repeat, args.before_pkg)
    lines += [f"Timing, {args.threads} threads, best of {args.repeat} alternated rounds, `uptime` before: {before}, "
              f"after: {uptime()}. Factor = bent CPU / default straight CPU (wall in brackets).", ""]
    keys = list(res[0][3])
    lines += ["| flame | mode | straight CPU [s] | " + " | ".join(k for k in keys if k != "straight") + " |",
              "|---|---|---|" + "---|" * (len(keys) - 1)]
    for name, mode, nC, cpu, wall in res:
        cells = [f"x{cpu[k] / cpu['straight']:.2f} (x{wall[k] / wall['straight']:.2f})" for k in keys if k != "straight"]
        lines.append(f"| {name} | {mode} ({nC} ch) | {cpu['straight']:.4f} | " + " | ".join(cells) + " |")
    Path(args.out).write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
