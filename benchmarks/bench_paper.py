"""The paper's setting: 512x512 pixels, 1 sample per pixel, a 256^3-class volume, step 1/2 voxel.

Pegoraro & Parker (2006), §5, report 40-80 s per frame for their flames (512x512, 256^3-class grids) on a dual
Xeon 3 GHz (2006).  This script measures, on this machine, with the full pipeline of
:mod:`flamespec.render.pipeline` split into its stages:

* preprocessing (per-scene spectral tables, :func:`flamespec.render.assemble.build_medium`) and the majorant grid;
* the march with the numba back end (whole image) and the numpy reference on a deterministic subset of the rays
  (every ``--numpy-row-stride``-th image row, with the very same jitter offsets the full render uses), per-ray
  times and their ratio measured in the same run, plus the agreement of the two back ends on that subset;
* XYZ mode (3 channels) against fully spectral (80 display bins + lines refined on a fine local grid);
* soot only (pool fire) against soot + Na lines (the laminar CH4 flame seeded with Na, with soot);
* wall time and peak memory: tracemalloc peak of Python/numpy allocations per stage (numba's own temporaries
  are not traced) and the process's peak resident set (``resource.getrusage().ru_maxrss``).

Each configuration runs in a fresh subprocess (so ``ru_maxrss`` is that configuration's own peak), which first
warms numba with a tiny render (kernels load from numba's on-disk cache); numba's compile time from scratch is
measured once in a subprocess with an empty ``NUMBA_CACHE_DIR``.  Usage::

    python benchmarks/bench_paper.py [--quick] [--numpy-row-stride 16]
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
RESULTS = HERE / "results"

SCENES = {
    "pool-fire": "pool fire (soot only; H2O/CO2 have no lines in 360-830 nm)",
    "na-soot": "laminar CH4 flame seeded with Na, with soot (soot + Na I lines)",
}


def machine() -> dict:
    model = "unknown"
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                model = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    import numba

    return {"cpu": model, "cores": os.cpu_count(), "numba_threads": numba.config.NUMBA_NUM_THREADS,
            "python": platform.python_version(), "numpy": np.__version__, "numba": numba.__version__,
            "platform": platform.platform()}


def make_volume(scene: str, resolution: int):
    from flamespec.render import flames

    if scene == "pool-fire":
        return flames.pool_fire(resolution)
    if scene == "na-soot":
        # the laminar resolution counts cells per 1.5 flame lengths and the box is 2.5 L_f tall: this many cells
        # per 1.5 L_f put `resolution` cells along the box's vertical (the paper's 256^3-class grid at 256)
        from flamespec.render.laminar_flames import DEFAULT_HEIGHT_FLAME_LENGTHS, RESOLUTION_FLAME_LENGTHS

        per = int(round(resolution * RESOLUTION_FLAME_LENGTHS / DEFAULT_HEIGHT_FLAME_LENGTHS))
        return flames.seeded_flame("Na", per, soot=True)
    raise ValueError(scene)


def _maxrss_mib() -> float:
    import resource

    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0  # Linux: kB


# ------------------------------------------------------------------------------------------------ worker
def worker(spec: dict) -> dict:
    """One configuration, in this (fresh) process."""
    import tracemalloc

    t = time.perf_counter()
    from flamespec.optics.tables import SpectralOptions
    from flamespec.render.assemble import build_medium
    from flamespec.render.pipeline import auto_camera
    from flamespec.transport.march import march, render_image
    from flamespec.transport.march_numba import DEFAULT_T_MIN

    out = {"spec": spec, "import_s": time.perf_counter() - t}
    mode = spec["mode"]
    opts = SpectralOptions(bins=80)
    # warm numba (load the cached kernels, or compile them) on a small job of the same kind, with enough rays
    # (80^2 >= PARALLEL_MIN_RAYS, LOCALITY_MIN_RAYS) to take the parallel, sorted path the timed march takes
    t = time.perf_counter()
    tiny = make_volume(spec["scene"], 8)
    m_tiny, _ = build_medium(tiny, mode, opts)
    render_image(m_tiny, auto_camera(tiny, 80, 80), backend="numba", progress=False)
    out["warmup_s"] = time.perf_counter() - t

    t = time.perf_counter()
    vol = make_volume(spec["scene"], spec["resolution"])
    out["volume_build_s"] = time.perf_counter() - t
    out["shape"] = list(vol.shape)
    out["species"] = list(vol.species)
    W, H = spec["width"], spec["height"]
    cam = auto_camera(vol, W, H)

    tracemalloc.start()
    t = time.perf_counter()
    medium, spectra = build_medium(vol, mode, opts)
    out["preprocess_s"] = time.perf_counter() - t
    out["preprocess_peak_MiB"] = tracemalloc.get_traced_memory()[1] / 2**20
    out["n_fine_bins"] = spectra.n_bins
    out["n_channels"] = medium.n_channels
    out["absorbers"] = list(spectra.names)
    out["lines"] = {r.name: [r.n_lines_kept, r.n_lines_total, r.n_lines_refined] for r in spectra.report
                    if r.kind != "soot"}
    out["skipped"] = dict(spectra.skipped)
    tracemalloc.reset_peak()
    t = time.perf_counter()
    medium = medium.with_majorant(8)
    out["majorant_s"] = time.perf_counter() - t

    tracemalloc.reset_peak()
    t = time.perf_counter()
    rad = render_image(medium, cam, backend="numba", progress=False, seed=0, step_fraction=0.5)
    out["numba_march_s"] = time.perf_counter() - t
    out["numba_march_peak_MiB"] = tracemalloc.get_traced_memory()[1] / 2**20
    XYZ = spectra.radiance_to_XYZ(rad, mode)
    out["Y_max_cd_m2"] = float(XYZ[..., 1].max())
    out["Y_mean_cd_m2"] = float(XYZ[..., 1].mean())
    out["numba_per_ray_us"] = out["numba_march_s"] / (W * H) * 1e6

    # the same rays and offsets as render_image (rng(seed): rays, then one uniform offset per ray)
    rng = np.random.default_rng(0)
    o, d = cam.generate_rays(jitter=False, rng=rng)
    offsets = rng.random(o.shape[0])
    stride = spec["numpy_row_stride"]
    if stride:
        rows = np.arange(0, H, stride)
        idx = (rows[:, None] * W + np.arange(W)[None, :]).ravel()
        out["subset"] = f"every {stride}th row ({rows.size} rows x {W} = {idx.size} rays)"
        out["subset_rays"] = int(idx.size)
        ref_full = rad.reshape(-1, rad.shape[-1])[idx]
        tracemalloc.reset_peak()
        t = time.perf_counter()
        L_np = march(medium, o[idx], d[idx], backend="numpy", offsets=offsets[idx], step_fraction=0.5)
        out["numpy_subset_s"] = time.perf_counter() - t
        out["numpy_march_peak_MiB"] = tracemalloc.get_traced_memory()[1] / 2**20
        t = time.perf_counter()
        L_nb = march(medium, o[idx], d[idx], backend="numba", offsets=offsets[idx], step_fraction=0.5)
        out["numba_subset_s"] = time.perf_counter() - t
        L_nb0 = march(medium, o[idx], d[idx], backend="numba", offsets=offsets[idx], step_fraction=0.5,
                      t_min_transmittance=0.0)
        scale = max(float(np.abs(L_np).max()), 1e-300)
        out["numpy_per_ray_us"] = out["numpy_subset_s"] / idx.size * 1e6
        out["numba_subset_per_ray_us"] = out["numba_subset_s"] / idx.size * 1e6
        out["ratio_numpy_over_numba_subset"] = out["numpy_subset_s"] / out["numba_subset_s"]
        out["ratio_numpy_over_numba_full_per_ray"] = out["numpy_per_ray_us"] / out["numba_per_ray_us"]
        out["maxdiff_numba_noterm_vs_numpy"] = float(np.abs(L_nb0 - L_np).max() / scale)
        out["maxdiff_numba_default_vs_numpy"] = float(np.abs(L_nb - L_np).max() / scale)
        out["numba_subset_equals_full_image"] = bool(np.array_equal(L_nb, ref_full))
        out["t_min_default"] = DEFAULT_T_MIN
    tracemalloc.stop()
    out["maxrss_MiB"] = _maxrss_mib()
    return out


def compile_worker() -> dict:
    """Import + first call with an empty numba cache: compile time of the march kernels."""
    t = time.perf_counter()
    import flamespec.transport.march_numba  # noqa: F401
    from flamespec.optics.tables import SpectralOptions
    from flamespec.render.assemble import build_medium
    from flamespec.render.pipeline import auto_camera
    from flamespec.transport.march import render_image

    t_imp = time.perf_counter() - t
    v = make_volume("pool-fire", 8)
    m, _ = build_medium(v, "xyz", SpectralOptions(bins=10))
    cam = auto_camera(v, 4, 4)
    t = time.perf_counter()
    render_image(m, cam, backend="numba", progress=False)
    first = time.perf_counter() - t
    t = time.perf_counter()
    render_image(m, cam, backend="numba", progress=False)
    second = time.perf_counter() - t
    return {"import_s": t_imp, "first_call_s": first, "second_call_s": second}


def _spawn(args: list[str], env=None) -> dict:
    cmd = [sys.executable, str(Path(__file__).resolve())] + args
    res = subprocess.run(cmd, capture_output=True, text=True, env=env)
    if res.returncode != 0:
        raise RuntimeError(f"benchmark worker failed ({' '.join(args)}):\n{res.stderr[-4000:]}")
    return json.loads(res.stdout.strip().splitlines()[-1])


# ------------------------------------------------------------------------------------------------ driver
def run(quick: bool = False, numpy_row_stride: int | None = None, log=print) -> dict:
    res, W = (64, 128) if quick else (256, 512)
    stride = numpy_row_stride or 16
    load_before = [round(v, 2) for v in os.getloadavg()]
    log(f"[paper] compile time (fresh numba cache) ...")
    with tempfile.TemporaryDirectory() as cache:
        env = dict(os.environ, NUMBA_CACHE_DIR=cache)
        comp = _spawn(["--compile"], env)
    log(f"[paper]   first call {comp['first_call_s']:.1f} s")
    runs = []
    for scene in SCENES:
        for mode in ("xyz", "spectral"):
            spec = {"scene": scene, "mode": mode, "resolution": res, "width": W, "height": W,
                    "numpy_row_stride": stride}
            log(f"[paper] {scene} {mode} {W}x{W}, resolution {res} ...")
            r = _spawn(["--worker", json.dumps(spec)])
            log(f"[paper]   preprocess {r['preprocess_s']:.2f} s, numba march {r['numba_march_s']:.2f} s, "
                f"numpy/numba per ray {r.get('ratio_numpy_over_numba_subset', float('nan')):.0f}x")
            runs.append(r)
    result = {"quick": quick, "machine": machine(), "date": time.strftime("%Y-%m-%d %H:%M:%S %Z"),
              "compile": comp, "runs": runs, "resolution": res, "image": [W, W], "numpy_row_stride": stride,
              "load_average": {"before": load_before, "after": [round(v, 2) for v in os.getloadavg()]},
              "paper": "Pegoraro & Parker 2006, §5: 40-80 s per 512x512 frame, 256^3-class grids, dual Xeon 3 GHz"}
    suffix = "_quick" if quick else ""
    RESULTS.mkdir(parents=True, exist_ok=True)
    (RESULTS / f"paper{suffix}.json").write_text(json.dumps(result, indent=1))
    (RESULTS / f"paper{suffix}.md").write_text(markdown(result))
    return result


def markdown(result: dict) -> str:
    m = result["machine"]
    W, H = result["image"]
    lines = [f"## The paper's setting ({W}x{H}, 1 spp, step 1/2 voxel)", "",
             f"Machine: {m['cpu']}, {m['cores']} cores (numba threads {m['numba_threads']}); numpy {m['numpy']}, "
             f"numba {m['numba']}, Python {m['python']}. Date {result['date']}."
             + (f" Load average (1, 5, 15 min) before {result['load_average']['before']}, after "
                f"{result['load_average']['after']}." if "load_average" in result else ""), "",
             f"Paper: {result['paper']}.", "",
             f"numba compile from an empty cache: first call {result['compile']['first_call_s']:.1f} s "
             f"(import {result['compile']['import_s']:.2f} s); kernels then load from numba's disk cache "
             f"(warm-up of each worker below: {min(r['warmup_s'] for r in result['runs']):.1f}-"
             f"{max(r['warmup_s'] for r in result['runs']):.1f} s, including a tiny preprocessing; a value near the "
             f"compile time means numba's cache was stale, i.e. the kernel source had just changed). "
             f"All times below are warm.", ""]
    lines += ["| scene | grid (nx x ny x nz) | mode | channels | preprocess [s] | majorant [s] | numba march [s] | "
              "total [s] | numba per ray [us] | numpy per ray [us] (subset) | numpy / numba (same subset) | "
              "traced peak pre / march [MiB] | max RSS [MiB] |", "|" + "---|" * 13]
    for r in result["runs"]:
        s = r["spec"]
        tot = r["preprocess_s"] + r["majorant_s"] + r["numba_march_s"]
        lines.append(
            f"| {s['scene']} | {' x '.join(map(str, r['shape']))} | {s['mode']} | {r['n_channels']} | "
            f"{r['preprocess_s']:.2f} | {r['majorant_s']:.2f} | {r['numba_march_s']:.2f} | {tot:.2f} | "
            f"{r['numba_per_ray_us']:.1f} | {r.get('numpy_per_ray_us', float('nan')):.0f} | "
            f"{r.get('ratio_numpy_over_numba_subset', float('nan')):.0f}x | "
            f"{r['preprocess_peak_MiB']:.0f} / {r['numba_march_peak_MiB']:.0f} | {r['maxrss_MiB']:.0f} |")
    r0 = result["runs"][0]
    lines += ["", f"numpy reference: run on a deterministic subset, {r0.get('subset', 'none')}, with the same "
              f"jitter offsets as the full render (seed 0); 'numpy / numba' is the ratio of their wall times on "
              f"that same subset, in the same process.  numba there uses its defaults (early termination at "
              f"T < {r0.get('t_min_default', 1e-6):g}, exact empty-space skipping); the numpy reference has "
              f"neither.  Agreement on the subset (max |L_numba - L_numpy| / max L_numpy):", ""]
    for r in result["runs"]:
        if "maxdiff_numba_noterm_vs_numpy" in r:
            lines.append(f"- {r['spec']['scene']} {r['spec']['mode']}: no termination "
                         f"{r['maxdiff_numba_noterm_vs_numpy']:.1e}, default termination "
                         f"{r['maxdiff_numba_default_vs_numpy']:.1e}; numba subset rays bit-identical to the "
                         f"full image: {r['numba_subset_equals_full_image']}")
    lines += ["", "Scene contents:", ""]
    seen = set()
    for r in result["runs"]:
        s = r["spec"]
        if (s["scene"], s["mode"]) in seen or s["mode"] != "spectral":
            continue
        seen.add((s["scene"], s["mode"]))
        lns = "; ".join(f"{k}: {v[0]}/{v[1]} lines kept, {v[2]} refined" for k, v in r["lines"].items())
        lines.append(f"- {s['scene']} ({SCENES[s['scene']]}): grid {' x '.join(map(str, r['shape']))} "
                     f"(built in {r['volume_build_s']:.1f} s), absorbers {', '.join(r['absorbers'])}; "
                     f"{r['n_fine_bins']} fine bins (80 display bins + refinement){'; ' + lns if lns else ''}; "
                     f"left out: {', '.join(f'{k} ({v})' for k, v in r['skipped'].items())}; "
                     f"Y max {r['Y_max_cd_m2']:.3g} cd/m^2, mean {r['Y_mean_cd_m2']:.3g} cd/m^2.")
    lines += ["", "Memory: 'traced peak' is tracemalloc's peak of Python/numpy allocations during preprocessing and "
              "during the march (tracemalloc was on for the timed stages; numba-internal temporaries are not "
              "traced); 'max RSS' is the worker process's peak resident set (ru_maxrss), including the "
              "interpreter, numba and the volume.", ""]
    return "\n".join(lines)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--quick", action="store_true", help="128x128 image, resolution-64 volumes")
    ap.add_argument("--numpy-row-stride", type=int, default=16)
    ap.add_argument("--worker", help=argparse.SUPPRESS)
    ap.add_argument("--compile", action="store_true", help=argparse.SUPPRESS)
    a = ap.parse_args(argv)
    if a.worker:
        print(json.dumps(worker(json.loads(a.worker))))
        return
    if a.compile:
        print(json.dumps(compile_worker()))
        return
    r = run(a.quick, a.numpy_row_stride)
    print(markdown(r))


if __name__ == "__main__":
    main()
