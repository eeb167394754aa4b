"""Time the render set-up (volume -> tables -> medium -> majorant) stage by stage; write benchmarks/results/setup.md.

Scenes: the built-in pool fire at ``--resolutions`` (default 128 and 256: 87x87x128 and 174x174x256), soot-only
(XYZ mode and 80 spectral bins) and "with lines": the same pool fire seeded with sodium (peak 1e18 m^-3 of Na,
distributed like the combustion products, as a salt-contaminated fuel would carry it), 80 bins refined around the
Na D lines.  ``--noise-resolution 64``: the turbulence synthesised on the resolution-64 grid and sampled by its
trigonometric interpolant, as the registry's "pool-fire" example does at every resolution (default: the volume's
own grid, :func:`pool_fire`'s default).  Stages (each timed wall and process-CPU, best of ``--repeat``):

* ``noise``: :func:`fractal_noise` alone (part of ``volume``);
* ``volume``: :func:`pool_fire` (noise, fields, the Volume's checks);
* ``volume checks``: a Volume rebuilt from the pool fire's own fields (part of ``volume``: copies and checks);
* ``seed Na``: the Na field added (a new Volume; lines scenes only);
* ``absorber fields``, ``tables`` (:func:`scene_spectra`): parts of ``medium``;
* ``medium``: :func:`build_medium` (drop_empty, absorber fields, tables, channel projection, Medium);
* ``majorant``: ``Medium.with_majorant(8)`` as the march builds it;
* ``set-up`` = volume (+ seed) + medium + majorant.

``--before-pkg DIR``: a directory holding an earlier flamespec tree renamed ``flamespec_old`` (``git archive <rev>
flamespec | tar -x -C DIR``, the directory renamed and its imports rewritten ``flamespec.`` -> ``flamespec_old.``);
old and new are timed alternately in one process, and every array of the two set-ups (temperature, weights,
tables, majorant) is compared (max relative difference).  The first-call cost of a fresh process (imports, the
colour-science import, catalogue files) is measured in subprocesses at resolution 64.

The fresh-process rows run each set-up in a new process (``--child``), so they include the first touch of the
set-up's memory (on this VM ~2.5 ms of system time per MB: a 256^3 field is 62 MB), which in-process repeats hide.

Usage::

    python benchmarks/bench_setup.py [--before-pkg DIR] [--resolutions 128 256] [--repeat 2] [--fresh-only]
        [--noise-resolution 64] [--out FILE]
"""

from __future__ import annotations

import argparse
import importlib
import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

NA_PEAK = 1e18   # [m^-3]


def uptime() -> str:
    return subprocess.run(["uptime"], capture_output=True, text=True).stdout.strip()


class Version:
    """One flamespec tree (``pkg``: "flamespec" or "flamespec_old") and its set-up stages."""

    def __init__(self, label: str, pkg: str, noise_resolution: int | None = None):
        self.label = label
        self.noise_resolution = noise_resolution
        m = lambda name: importlib.import_module(f"{pkg}.{name}")  # noqa: E731
        self.pool = m("render.pool_fires")
        self.volume = m("render.volume")
        self.assemble = m("render.assemble")
        self.tables = m("optics.tables")

    def pool_fire(self, res):
        if self.noise_resolution is None:
            return self.pool.pool_fire(res)
        return self.pool.pool_fire(res, noise_resolution=self.noise_resolution)

    def noise(self, vol):
        shape = vol.shape
        lo, hi = np.asarray(vol.bounds_min), np.asarray(vol.bounds_max)
        spacing = (hi - lo) / np.asarray(shape)
        if self.noise_resolution is None:
            return self.pool.fractal_noise(shape, spacing, integral_scale=0.3, seed=0)
        fine = self.volume.near_cubic_grid(self.noise_resolution, lo, hi)[0]
        return self.pool.fractal_noise(shape, spacing, integral_scale=0.3, seed=0, synthesis_shape=fine)

    def rebuild(self, vol, extra=None):
        nd = dict(vol.number_density)
        nd.update(extra or {})
        return self.volume.Volume(vol.bounds_min, vol.bounds_max, vol.temperature, vol.pressure, nd,
                                  vol.soot_volume_fraction, dict(vol.metadata))

    def seed_na(self, vol):
        co2 = vol.number_density["CO2"]
        return self.rebuild(vol, {"Na": NA_PEAK / float(co2.max()) * co2})

    def absorber_fields(self, vol):
        v = vol.drop_empty()
        return self.tables.absorber_fields(v.temperature, v.number_density, v.soot_volume_fraction)[0]

    def scene_spectra(self, vol, fields, opts):
        T = vol.temperature
        ext = np.asarray(vol.bounds_max) - np.asarray(vol.bounds_min)
        return self.tables.scene_spectra(fields, float(T.min()), float(T.max()), 101325.0,
                                         float(np.linalg.norm(ext)), opts)

    def medium(self, vol, mode, opts):
        return self.assemble.build_medium(vol, mode, opts)[0]

    def options(self, bins=80):
        return self.tables.SpectralOptions(bins=bins)


def timed(fn, *args):
    t, c = time.perf_counter(), time.process_time()
    out = fn(*args)
    return time.perf_counter() - t, time.process_time() - c, out


def rel_diff(a, b) -> float:
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    if a.shape != b.shape:
        return float("inf")
    scale = max(float(np.max(np.abs(a))), 1e-300) if a.size else 1.0
    return float(np.max(np.abs(a - b))) / scale if a.size else 0.0


def medium_diff(m_new, m_old) -> float:
    """Max relative difference over every array of two media (fields, tables, majorant)."""
    d = [rel_diff(m_new.temperature, m_old.temperature), rel_diff(m_new.weights, m_old.weights),
         rel_diff(m_new.tables.temperature, m_old.tables.temperature),
         rel_diff(m_new.tables.kappa, m_old.tables.kappa), rel_diff(m_new.tables.emission, m_old.tables.emission)]
    if m_new.majorant is not None and m_old.majorant is not None:
        d += [rel_diff(m_new.majorant.kappa_max, m_old.majorant.kappa_max),
              rel_diff(m_new.majorant.emission_max, m_old.majorant.emission_max)]
    return max(d)


def run_scene(versions, res, scene, repeat):
    """Stage timings per version: {label: {stage: (wall, cpu)}}, and the max relative differences to the first
    version (noise field, set-up arrays)."""
    mode = "xyz" if scene == "soot xyz" else "spectral"
    lines = scene == "Na + soot, 80 bins"
    best = {v.label: {} for v in versions}
    results = {}

    def keep(label, stage, w, c):
        old = best[label].get(stage)
        if old is None or w < old[0]:
            best[label][stage] = (w, c)

    for _ in range(repeat):
        for v in versions:
            opts = v.options()
            w_vol, c_vol, vol = timed(v.pool_fire, res)
            keep(v.label, "volume", w_vol, c_vol)
            w, c, noise = timed(v.noise, vol)
            keep(v.label, "noise", w, c)
            w, c, _ = timed(v.rebuild, vol)
            keep(v.label, "volume checks", w, c)
            seed_w = seed_c = 0.0
            if lines:
                seed_w, seed_c, vol = timed(v.seed_na, vol)
                keep(v.label, "seed Na", seed_w, seed_c)
            w, c, fields = timed(v.absorber_fields, vol)
            keep(v.label, "absorber fields", w, c)
            w, c, _ = timed(v.scene_spectra, vol, fields, opts)
            keep(v.label, "tables", w, c)
            fields = None
            w_med, c_med, med = timed(v.medium, vol, mode, opts)
            keep(v.label, "medium", w_med, c_med)
            w_maj, c_maj, med = timed(med.with_majorant, 8)
            keep(v.label, "majorant", w_maj, c_maj)
            keep(v.label, "set-up", w_vol + seed_w + w_med + w_maj, c_vol + seed_c + c_med + c_maj)
            results[v.label] = (noise, med)
            vol = med = noise = fields = None
    first = versions[0].label
    diffs = {v.label: (rel_diff(results[v.label][0], results[first][0]),
                       medium_diff(results[v.label][1], results[first][1]),
                       render_diff(results[v.label][1], results[first][1], vol_shape_box(results[v.label][1])))
             for v in versions}
    return best, diffs


def vol_shape_box(medium):
    return medium.grid.bounds_min, medium.grid.bounds_max


def render_diff(m_new, m_old, box, pixels: int = 64) -> float:
    """Max relative difference of two 64^2 renders (today's march, numba when available) of the two media: the
    old medium's arrays put into a current Medium, so only the set-up differs."""
    from flamespec.render.camera import PinholeCamera
    from flamespec.transport.grid import GridSpec
    from flamespec.transport.march import render_image
    from flamespec.transport.medium import Medium, MediumTables

    if m_new is m_old:
        return 0.0
    lo, hi = (np.asarray(b, dtype=float) for b in box)
    c = 0.5 * (lo + hi)
    cam = PinholeCamera(tuple(c + np.array([0.0, -2.5 * (hi - lo).max(), 0.0])), tuple(c), (0.0, 0.0, 1.0), 30.0,
                        pixels, pixels)
    t = m_old.tables
    g = m_old.grid
    old = Medium(GridSpec(g.bounds_min, g.bounds_max, g.shape), m_old.temperature, m_old.weights,
                 MediumTables(t.temperature, t.kappa, t.emission, t.names, t.channel_kind))
    a = render_image(m_new, cam, progress=False)
    b = render_image(old, cam, progress=False)
    return rel_diff(a, b)


def cold_start(pkg: str, path: str | None) -> tuple[float, float, float, bool]:
    """(import s, first set-up s at resolution 64 XYZ, second set-up s, colour-science imported?) in a fresh
    process."""
    code = (
        "import sys, time\n"
        "t = time.perf_counter()\n"
        f"from {pkg}.render.pipeline import render_volume\n"
        f"from {pkg}.render.flames import pool_fire\n"
        f"from {pkg}.render.assemble import build_medium\n"
        "t1 = time.perf_counter()\n"
        "m, _ = build_medium(pool_fire(64), 'xyz'); m.with_majorant(8)\n"
        "t2 = time.perf_counter()\n"
        "m, _ = build_medium(pool_fire(64), 'xyz'); m.with_majorant(8)\n"
        "t3 = time.perf_counter()\n"
        "print(t1 - t, t2 - t1, t3 - t2, 'colour' in sys.modules)\n")
    env = dict(os.environ)
    if path:
        env["PYTHONPATH"] = path + os.pathsep + env.get("PYTHONPATH", "")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, check=True)
    a, b, c, d = out.stdout.split()
    return float(a), float(b), float(c), d == "True"


def child(pkg: str, res: int, scene: str, noise_resolution: int | None) -> None:
    """One set-up in this (fresh) process; prints the stage times (wall, user, sys) and the peak RSS."""
    import resource

    v = Version(pkg, pkg, noise_resolution)
    mode = "xyz" if scene == "soot xyz" else "spectral"
    opts = v.options()
    v.pool_fire(32)                    # imports and first-call caches out of the way (not fresh memory)
    v.medium(v.pool_fire(32) if scene != "Na + soot, 80 bins" else v.seed_na(v.pool_fire(32)), mode, opts)

    def ru():
        r = resource.getrusage(resource.RUSAGE_SELF)
        return time.perf_counter(), r.ru_utime, r.ru_stime

    marks = [ru()]
    vol = v.pool_fire(res)
    if scene == "Na + soot, 80 bins":
        vol = v.seed_na(vol)
    marks.append(ru())
    med = v.medium(vol, mode, opts)
    marks.append(ru())
    med.with_majorant(8)
    marks.append(ru())
    rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    out = [f"{b[0] - a[0]:.3f},{b[1] - a[1]:.3f},{b[2] - a[2]:.3f}" for a, b in zip(marks, marks[1:])]
    out.append(f"{marks[-1][0] - marks[0][0]:.3f},{marks[-1][1] - marks[0][1]:.3f},{marks[-1][2] - marks[0][2]:.3f}")
    print("RESULT", " ".join(out), f"{rss:.0f}")


def fresh_rows(versions, res, scene, repeat, before_pkg):
    """Markdown rows of the set-up in fresh processes (first touch of its memory included), alternated."""
    best = {}
    for _ in range(repeat):
        for v in versions:
            pkg = "flamespec_old" if v.label == "old" else "flamespec"
            env = dict(os.environ)
            if v.label == "old":
                env["PYTHONPATH"] = before_pkg + os.pathsep + env.get("PYTHONPATH", "")
            r = subprocess.run([sys.executable, __file__, "--child", pkg, str(res), scene,
                                str(v.noise_resolution or 0)], capture_output=True, text=True, env=env, check=True)
            parts = [ln for ln in r.stdout.splitlines() if ln.startswith("RESULT")][0].split()[1:]
            stages = [tuple(float(x) for x in p.split(",")) for p in parts[:4]]
            if v.label not in best or stages[3][0] < best[v.label][0][3][0]:
                best[v.label] = (stages, float(parts[4]))
    rows = []
    for v in versions:
        (vol, med, maj, tot), rss = best[v.label]
        cell = lambda t: f"{t[0]:.2f} / {t[1] + t[2]:.2f} ({t[2]:.2f})"  # noqa: E731
        rows.append(f"| {res} | {scene} | {v.label} | {cell(vol)} | {cell(med)} | {cell(maj)} | {cell(tot)} | "
                    f"{rss:.0f} |")
    return rows


STAGES = ("noise", "volume checks", "volume", "seed Na", "absorber fields", "tables", "medium", "majorant", "set-up")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--before-pkg", default=None, help="directory of an earlier tree renamed flamespec_old")
    ap.add_argument("--resolutions", type=int, nargs="+", default=[128, 256])
    ap.add_argument("--scenes", nargs="+", default=["soot xyz", "soot 80 bins", "Na + soot, 80 bins"])
    ap.add_argument("--repeat", type=int, default=2)
    ap.add_argument("--out", default=str(Path(__file__).parent / "results" / "setup.md"))
    ap.add_argument("--fresh-only", action="store_true", help="only the fresh-process rows")
    ap.add_argument("--noise-resolution", type=int, default=None,
                    help="synthesise the turbulence on this resolution's grid, as the registry's pool-fire example "
                         "does (64); default: on the volume's own grid (pool_fire's default)")
    ap.add_argument("--child", nargs=4, metavar=("PKG", "RES", "SCENE", "NOISE_RES"), help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args.child:
        if args.child[0] == "flamespec_old":
            sys.path.insert(0, os.environ["PYTHONPATH"].split(os.pathsep)[0])
        child(args.child[0], int(args.child[1]), args.child[2], int(args.child[3]) or None)
        return

    versions = []
    if args.before_pkg:
        sys.path.insert(0, args.before_pkg)
        versions.append(Version("old", "flamespec_old", args.noise_resolution))
    versions.append(Version("new", "flamespec", args.noise_resolution))
    up0 = uptime()
    noise = ("turbulence of the volume's own grid" if args.noise_resolution is None else
             f"turbulence synthesised at resolution {args.noise_resolution} (the registry example's)")
    lines = [f"## Run: set-up stages, {noise} ({time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())})", "",
             f"`uptime` before: {up0}. {os.cpu_count()} cores. Wall / CPU seconds, best of {args.repeat}, "
             "old and new alternated in one process.", ""]
    cold = []
    for v in versions:
        pkg = "flamespec_old" if v.label == "old" else "flamespec"
        cold.append((v.label, *cold_start(pkg, args.before_pkg if v.label == "old" else None)))
    lines += ["Fresh process, pool fire at resolution 64, XYZ (import = pipeline + flames + assemble):", "",
              "| version | import [s] | first set-up [s] | second set-up [s] | colour-science imported |",
              "|---|---|---|---|---|"]
    lines += [f"| {lab} | {a:.2f} | {b:.2f} | {c:.2f} | {'yes' if d else 'no'} |" for lab, a, b, c, d in cold]
    print("\n".join(lines), flush=True)
    lines += ["", "Fresh process per set-up (imports and first-call caches warmed at resolution 32 first, so the rows "
              "hold the set-up's own work and the first touch of its memory): wall / CPU (user + sys) (sys) [s], "
              f"best of {args.repeat}, old and new alternated; peak RSS of the process.", "",
              "| resolution | scene | version | volume | medium | majorant | set-up | peak RSS [MB] |",
              "|---|---|---|---|---|---|---|---|"]
    for res in args.resolutions:
        for scene in args.scenes:
            lines += fresh_rows(versions, res, scene, args.repeat, args.before_pkg)
            print("\n".join(lines[-len(versions):]), flush=True)
    lines.append(f"\n`uptime`: {uptime()}")
    if args.fresh_only:
        args.resolutions = []
    for v in versions:                 # warm every cache (catalogue files, line lists) before timing
        for scene in args.scenes:
            run_scene([v], 32, scene, 1)
    for res in args.resolutions:
        for scene in args.scenes:
            best, diffs = run_scene(versions, res, scene, args.repeat)
            labels = [v.label for v in versions]
            head = " | ".join(f"{lab} wall / CPU" for lab in labels)
            lines += ["", f"### pool fire resolution {res}, {scene}", "",
                      f"| stage | {head} |" + (" CPU ratio old/new |" if len(labels) > 1 else ""),
                      "|---|" + "---|" * len(labels) + ("---|" if len(labels) > 1 else "")]
            for stage in STAGES:
                if stage not in best[labels[0]]:
                    continue
                cells = " | ".join(f"{best[lab][stage][0]:.3f} / {best[lab][stage][1]:.3f}" for lab in labels)
                ratio = ""
                if len(labels) > 1:
                    r = best[labels[0]][stage][1] / max(best[labels[-1]][stage][1], 1e-9)
                    ratio = f" {r:.2f} |"
                lines.append(f"| {stage} | {cells} |{ratio}")
            if len(labels) > 1:
                lines.append(f"| max rel diff new vs old: noise field, set-up arrays, 64^2 render | | "
                             f"{diffs['new'][0]:.1e}, {diffs['new'][1]:.1e}, {diffs['new'][2]:.1e} |" + " |")
            lines.append(f"\n`uptime`: {uptime()}")
            print("\n".join(lines[-(len(STAGES) + 6):]), flush=True)
    lines += ["", f"`uptime` after: {uptime()}.", ""]
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    with open(out, "a") as fh:
        fh.write("\n".join(lines) + "\n")
    print(f"appended to {out}")


if __name__ == "__main__":
    main()
