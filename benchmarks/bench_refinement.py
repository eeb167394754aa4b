"""Line refinement: error against time of ``SpectralOptions.tau_threshold`` and ``refine_resolution``.

:func:`flamespec.optics.tables.scene_spectra` refines the spectral grid around every line whose line-centre optical
depth along the longest path exceeds ``tau_threshold`` (default 0.01), with a core spacing of ``refine_resolution``
(default 0.1) Voigt HWHM.  The CaOH / SrOH band systems of the Ca and Sr seeded flames have 10^4 rotational lines,
nearly all above 0.01, so those flames carry 10^4 spectral channels against ~300 for the atomic flames.  This
benchmark measures what each setting costs (channels, table time, march time) and what it buys (error of the XYZ
image and of the displayed image against a finer reference), per flame:

* rows ``tau``: tau_threshold in THRESHOLDS and refinement off, refine_resolution at today's 0.1;
* rows ``res``: refine_resolution in RESOLUTIONS at today's tau_threshold 0.01;
* rows ``bands``: ``tau_threshold_bands`` (band-system lines only) in BAND_THRESHOLDS, atoms at 0.01;
* reference: tau_threshold REF_TAU (1e-3) for every line, refine_resolution 0.1 (the finest setting of the sweeps);
  ``--ref-tau`` takes a larger one where 1e-3 does not fit (Sr: 154,500 channels, > 12 GB of tables).

Same camera, pixels and jitter seed in every row (spectral mode, 80 display bins, numba, step 1/2 voxel), so a
row's error is that of its refinement setting alone.  Each row records ``os.getloadavg()`` (the machine is shared).

``python benchmarks/bench_refinement.py [--flames ca-flame ...] [--resolution 32] [--pixels 48]``: rows are merged
by (flame, set, label) into benchmarks/results/refinement.json after each row, and refinement.md is rewritten.
"""

from __future__ import annotations

import json
import os
import sys
import time
from pathlib import Path

RESULTS = Path(__file__).resolve().parent / "results"
FLAMES = ("na-flame", "li-flame", "ca-flame", "sr-flame")
REF_TAU = 1e-3
THRESHOLDS = (0.01, 0.03, 0.1, 0.3, 1.0, None)     # None: refinement off
RESOLUTIONS = (0.2, 0.5)                            # 0.1 is the tau = 0.01 row
BAND_THRESHOLDS = (0.1, 0.3, 1.0)                   # tau_threshold_bands, atoms at tau_threshold 0.01
TODAY = dict(tau_threshold=0.01, refine_resolution=0.1)


def render_refined(volume, camera, **spectral):
    """XYZ image, timings and channel count of one spectral render with ``SpectralOptions(**spectral)``."""
    from flamespec.optics.tables import SpectralOptions
    from flamespec.render.assemble import build_medium
    from flamespec.transport.march import render_image

    if "tau_threshold" in spectral and "tau_threshold_bands" not in spectral:
        spectral = {**spectral, "tau_threshold_bands": spectral["tau_threshold"]}    # one threshold for all lines
    t0 = time.perf_counter()
    c0 = time.process_time()
    medium, spectra = build_medium(volume, "spectral", SpectralOptions(**spectral))
    t1 = time.perf_counter()
    c1 = time.process_time()
    rad = render_image(medium, camera, backend="numba", progress=False, seed=0, step_fraction=0.5)
    t2 = time.perf_counter()
    c2 = time.process_time()
    refined = {r.name: [r.kind, r.n_lines_kept, r.n_lines_refined] for r in spectra.report}
    return spectra.radiance_to_XYZ(rad, "spectral"), {
        "channels": int(medium.n_channels), "table_s": t1 - t0, "march_s": t2 - t1, "table_cpu_s": c1 - c0,
        "march_cpu_s": c2 - c1, "absorbers": refined}


def _load() -> list[float]:
    return [round(v, 2) for v in os.getloadavg()]


def _row_key(r):
    return (r["flame"], r["set"], r["label"], r.get("reference", ""))


def _save(rows: list[dict], meta: dict) -> None:
    import fcntl

    path = Path(meta.get("json", RESULTS / "refinement.json"))
    with open("/tmp/flamespec-bench-refinement.lock", "w") as lock:     # two processes may run different flames
        fcntl.flock(lock, fcntl.LOCK_EX)
        _merge(path, rows, meta)


def _merge(path: Path, rows: list[dict], meta: dict) -> None:
    old = json.loads(path.read_text()) if path.exists() else {"rows": []}
    merged = {_row_key(r): r for r in old.get("rows", [])}
    merged.update({_row_key(r): r for r in rows})
    out = {**old.get("meta", {}), **{k: v for k, v in meta.items() if k != "json"}}
    data = {"meta": out, "rows": list(merged.values())}
    path.write_text(json.dumps(data, indent=1))
    path.with_suffix(".md").write_text(markdown(data))


def study(flame: str, resolution: int, pixels: int, rows: list, meta: dict, log=print, ref_tau: float = REF_TAU,
          resolutions=RESOLUTIONS, bands=BAND_THRESHOLDS, sets=("tau", "res", "bands")) -> None:
    from bench_error import metrics

    from flamespec.render.flames import EXAMPLES
    from flamespec.render.pipeline import auto_camera

    vol = EXAMPLES[flame](resolution)
    cam = auto_camera(vol, pixels, pixels)
    render_refined(vol, cam, refine=False)          # warm: kernels, catalogue, species models
    load = _load()
    ref, tm_ref = render_refined(vol, cam, tau_threshold=ref_tau, refine_resolution=0.1)
    base = {"flame": flame, "resolution": resolution, "shape": list(vol.shape), "pixels": pixels,
            "reference": f"tau {ref_tau:g}"}
    rows.append({**base, "set": "reference", "label": f"tau {ref_tau:g}", "tau_threshold": ref_tau,
                 "refine_resolution": 0.1, **tm_ref, "load_before": load, "load_after": _load(),
                 **metrics(ref, ref)})
    _save(rows, meta)
    log(f"[refinement] {flame} reference tau {ref_tau:g}: {tm_ref['channels']} channels, tables "
        f"{tm_ref['table_s']:.1f} s, march {tm_ref['march_s']:.1f} s, load {load}")
    todo = [("tau", f"tau {t:g}" if t is not None else "refine off",
             dict(tau_threshold=t, refine_resolution=0.1) if t is not None else dict(refine=False))
            for t in reversed(THRESHOLDS) if t is None or t > ref_tau]
    todo += [("res", f"res {r:g}", dict(tau_threshold=TODAY["tau_threshold"], refine_resolution=r))
             for r in sorted(resolutions, reverse=True)]
    todo += [("bands", f"bands tau {t:g}", dict(tau_threshold=TODAY["tau_threshold"], tau_threshold_bands=t,
                                                 refine_resolution=0.1)) for t in sorted(bands, reverse=True)]
    for kind, label, kw in (t for t in todo if t[0] in sets):
        load = _load()
        XYZ, tm = render_refined(vol, cam, **kw)
        row = {**base, "set": kind, "label": label, "tau_threshold": kw.get("tau_threshold"),
               "tau_threshold_bands": kw.get("tau_threshold_bands", kw.get("tau_threshold")),
               "refine_resolution": kw.get("refine_resolution"), **tm, "load_before": load, "load_after": _load(),
               **metrics(XYZ, ref)}
        rows.append(row)
        _save(rows, meta)
        log(f"[refinement] {flame} {label:10s}: {tm['channels']:6d} ch, tables {tm['table_s']:6.1f} s, march "
            f"{tm['march_s']:5.1f} s, rel L2 {row['rel_L2']:.2e}, dE00 mean {row['dE00_mean']:.3f} max "
            f"{row['dE00_max']:.2f}, load {load}")


def against_old(flame: str, resolution: int, pixels: int, bands, log=print) -> list[dict]:
    """``--against-old``: tau_threshold_bands rows against the old default (tau 0.01 for every line), with the
    pixel and luminance of the largest CIEDE2000 and the count of pixels above 1 (docs/benchmarks.md §2)."""
    import colour
    import numpy as np
    from bench_error import _lab, metrics

    from flamespec.render.display import display_image
    from flamespec.render.flames import EXAMPLES
    from flamespec.render.pipeline import auto_camera

    vol = EXAMPLES[flame](resolution)
    cam = auto_camera(vol, pixels, pixels)
    render_refined(vol, cam, refine=False)          # warm
    old, to = render_refined(vol, cam, tau_threshold=0.01, tau_threshold_bands=0.01)
    log(f"[against-old] {flame} old: {to['channels']} ch, {to['table_s']:.1f} + {to['march_s']:.1f} s, load {_load()}")
    La = float(max(old[..., 1].mean(), 0.0))
    lab_old = _lab(display_image(old, La, gamut="desaturate"))
    rows = []
    for tb in bands:
        new, tn = render_refined(vol, cam, tau_threshold=0.01, tau_threshold_bands=tb)
        dE = np.asarray(colour.delta_E(_lab(display_image(new, La, gamut="desaturate")), lab_old, method="CIE 2000"))
        i = np.unravel_index(np.argmax(dE), dE.shape)
        row = {"flame": flame, "tau_threshold_bands": tb, **tn, "old": to, "load": _load(), **metrics(new, old),
               "max_pixel_Y_over_peak": float(old[i][1] / old[..., 1].max()), "pixels_dE_over_1": int((dE > 1).sum())}
        rows.append(row)
        log(f"[against-old] {flame} bands {tb:g}: {tn['channels']} ch, {tn['table_s']:.1f} + {tn['march_s']:.2f} s, "
            f"rel L2 {row['rel_L2']:.2e}, dE00 mean {row['dE00_mean']:.3f} flame {row['dE00_mean_flame']:.3f} max "
            f"{row['dE00_max']:.2f} (at Y/peak {row['max_pixel_Y_over_peak']:.1e}), px > 1: "
            f"{row['pixels_dE_over_1']}, load {row['load']}")
    return rows


def markdown(data: dict) -> str:
    m = data.get("meta", {})
    lines = ["### Line refinement: tau_threshold and refine_resolution (error against time)", "",
             f"`python benchmarks/bench_refinement.py` ({m.get('host', '')}). Each flame at resolution "
             f"{m.get('resolution', '')}, {m.get('pixels', '')}x{m.get('pixels', '')} pixels, spectral mode, 80 "
             f"display bins, numba, step 1/2 voxel, seed 0; reference: each flame's `reference` row (tau_threshold "
             f"{REF_TAU:g} where it runs, else the smallest that does; refine_resolution 0.1). `tau` rows: "
             "tau_threshold swept for every line at refine_resolution 0.1 (the defaults before issue 14: tau "
             "0.01, res 0.1); `res` rows: refine_resolution at tau 0.01; `bands` rows: `tau_threshold_bands` "
             "(band-system lines) with the atoms at 0.01 (the default since issue 14: 0.1). rel L2 of the XYZ "
             "image; CIEDE2000 of the displayed images (adapted to the reference's mean luminance) over all "
             "pixels and over the flame pixels (Y > 1e-3 max). Times are wall seconds on a shared 2-core machine: "
             "the 1-minute load average before each row is beside it. `refined lines` = lines resolved, per "
             "absorber.", "",
             "| flame | reference | setting | channels | refined lines | tables [s] | march [s] | rel L2 (XYZ) | "
             "mean dE00 | mean dE00 (flame px) | max dE00 | load |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    order = {"reference": 0, "tau": 1, "res": 2, "bands": 3}
    rows = sorted(data["rows"], key=lambda r: (FLAMES.index(r["flame"]) if r["flame"] in FLAMES else 9,
                                               r.get("reference", ""), order[r["set"]],
                                               -(r["tau_threshold"] or 1e9) if r["set"] == "tau"
                                               else -(r.get("tau_threshold_bands") or 0) if r["set"] == "bands"
                                               else -(r["refine_resolution"] or 0)))
    for r in rows:
        refd = ", ".join(f"{n} {v[2]}" for n, v in r["absorbers"].items() if v[2])
        lines.append(f"| {r['flame']} | {r.get('reference', '')} | {r['label']} | {r['channels']} | {refd or '0'} | "
                     f"{r['table_s']:.1f} | {r['march_s']:.1f} | "
                     f"{r['rel_L2']:.2e} | {r['dE00_mean']:.3f} | {r['dE00_mean_flame']:.3f} | "
                     f"{r['dE00_max']:.2f} | {r['load_before'][0]:.1f} |")
    lines.append("")
    return "\n".join(lines)


def main(argv=None):
    import argparse
    import socket

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--flames", nargs="+", default=list(FLAMES))
    ap.add_argument("--resolution", type=int, default=32)
    ap.add_argument("--pixels", type=int, default=48)
    ap.add_argument("--ref-tau", type=float, default=REF_TAU,
                    help="reference tau_threshold (1e-3 refines 2,268 CaOH / 3,480 SrOH lines: 87k / 155k channels, "
                         "12 GB of tables for Sr at 1024 T nodes)")
    ap.add_argument("--resolutions", type=float, nargs="*", default=list(RESOLUTIONS))
    ap.add_argument("--bands", type=float, nargs="*", default=list(BAND_THRESHOLDS),
                    help="tau_threshold_bands rows (atoms at 0.01)")
    ap.add_argument("--json", default=str(RESULTS / "refinement.json"), help="rows merged into this file (+ .md)")
    ap.add_argument("--against-old", type=float, nargs="*", default=None, metavar="TAU_BANDS",
                    help="only: these tau_threshold_bands against tau 0.01 everywhere (printed, not stored)")
    ap.add_argument("--sets", nargs="*", default=["tau", "res", "bands"])
    a = ap.parse_args(argv)
    meta = {"resolution": a.resolution, "pixels": a.pixels, "host": f"{socket.gethostname()}, {os.cpu_count()} CPUs",
            "date": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()), "json": a.json}
    if a.against_old is not None:
        for f in a.flames:
            against_old(f, a.resolution, a.pixels, a.against_old)
        return
    rows: list[dict] = []
    for f in a.flames:
        study(f, a.resolution, a.pixels, rows, meta, ref_tau=a.ref_tau, resolutions=a.resolutions,
              bands=a.bands, sets=a.sets)


if __name__ == "__main__":
    sys.path.insert(0, str(Path(__file__).resolve().parent))
    main()
