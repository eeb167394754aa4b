"""Grid resolution and interpolation model: error rows against the same built-in flame on a much finer grid.

The built-in flames are analytic models, sampled at voxel centres at any resolution (the pool fire's turbulence is
synthesised once on the reference grid and sampled by its trigonometric interpolant: ``pool_fire(noise_resolution=)``),
so a coarse render can be compared with the same flame on a fine grid, ray for ray (same camera, same pixels, same
jitter seed).  Both errors below vanish as the grid is refined; they are the error of the flame's visible emission
on the grid, which the other rows of the report (each against a reference differing only in its own setting) do
not contain.

Interpolation models (the medium between voxel centres; all three are built from the same per-voxel data):

``T`` (flamespec's model, P&P §3.5)
    T and the absorber densities trilinear between centres, then the tables in T (:mod:`flamespec.transport.interp`).
``1/T``
    1/T trilinear instead of T (the Planck factor exp(-c2 / (lambda T)) is exponential-linear in 1/T), then the
    same tables; built exactly with the existing kernels by relabelling the table axis and the field by
    ``v = 1 + 1000 K (1/T_0 - 1/T)`` (ascending in T; linear in v between table nodes instead of in T: a change far
    below the table rows' error at 512 nodes).
``coefficients``
    kappa_c and j_c computed at the voxel centres and interpolated trilinearly themselves (what a renderer that
    stores per-voxel emission does); built as one absorber per channel and coefficient with unit tables, so the
    kernels' trilinear weights are the coefficients.  XYZ mode only (2 x 80 per-voxel spectra do not fit at 256^3).

Rows: (a) the default model at resolutions 32 ... 128 with the default step (1/2 voxel: the total error of a
default render of that grid); (b) each model at resolutions 32, 64, 128, in XYZ and in spectral mode; the
reference is the default model on the fine grid with step 1/4 voxel, in the same mode.  Separately, each built-in
example at its default resolution (64) against itself at a finer grid.
"""

from __future__ import annotations

import os
import time

import numpy as np

FULL = dict(ref_resolution=256, resolutions=[32, 48, 64, 96, 128], model_resolutions=[32, 64, 128], pixels=128,
            example_ref=160, example_pixels=96, default_resolution=64)
QUICK = dict(ref_resolution=96, resolutions=[24, 32, 48], model_resolutions=[24, 48], pixels=48,
             example_ref=64, example_pixels=32, default_resolution=32)
MODELS = ("T", "1/T", "coefficients")


def _relabel_inverse_T(medium):
    """The ``1/T`` model: field and table axis relabelled by v(T) = 1 + 1000 K (1/T_0 - 1/T)."""
    from flamespec.transport.medium import Medium, MediumTables

    t = medium.tables
    T0 = float(t.temperature[0])

    def v(T):
        return 1.0 + 1000.0 * (1.0 / T0 - 1.0 / np.asarray(T))

    tab = MediumTables(v(t.temperature), t.kappa, t.emission, t.names, t.channel_kind, t.channel_axis)
    return Medium(medium.grid, v(medium.temperature), medium.weights, tab)


def _coefficient_medium(medium):
    """The ``coefficients`` model: kappa_c and j_c at the voxel centres as 2 nC absorbers of unit tables."""
    from flamespec.transport import interp
    from flamespec.transport.medium import Medium, MediumTables

    t = medium.tables
    nC = t.n_channels
    T = medium.temperature
    it, ft = interp.table_position(t.temperature, T.ravel())
    ft = ft[:, None]
    kap = np.zeros((T.size, nC))
    jj = np.zeros((T.size, nC))
    for a in range(t.n_absorbers):
        w = medium.weights[a].ravel()[:, None]
        kap = interp.mix(kap, w, t.kappa[a][it], t.kappa[a][it + 1], ft)
        jj = interp.mix(jj, w, t.emission[a][it], t.emission[a][it + 1], ft)
    W = np.concatenate([kap.T, jj.T]).reshape(2 * nC, *T.shape)
    unit_k = np.zeros((2 * nC, 2, nC))
    unit_e = np.zeros((2 * nC, 2, nC))
    for c in range(nC):
        unit_k[c, :, c] = 1.0
        unit_e[nC + c, :, c] = 1.0
    tab = MediumTables(np.array([1.0, 2.0]), unit_k, unit_e, [f"k{c}" for c in range(nC)] +
                       [f"j{c}" for c in range(nC)], t.channel_kind, t.channel_axis)
    return Medium(medium.grid, np.full(T.shape, 1.5), W, tab)


def render_model(volume, camera, mode, model="T", step_fraction=0.5, bins=80):
    """XYZ image and timings of one render of ``volume`` with an interpolation model."""
    from flamespec.optics.tables import SpectralOptions
    from flamespec.render.assemble import build_medium
    from flamespec.transport.march import render_image

    t0 = time.perf_counter()
    medium, spectra = build_medium(volume, mode, SpectralOptions(bins=bins))
    if model == "1/T":
        medium = _relabel_inverse_T(medium)
    elif model == "coefficients":
        medium = _coefficient_medium(medium)
    t1 = time.perf_counter()
    rad = render_image(medium, camera, backend="numba", progress=False, seed=0, step_fraction=step_fraction)
    t2 = time.perf_counter()
    return spectra.radiance_to_XYZ(rad, mode), {"preprocess_s": t1 - t0, "march_s": t2 - t1,
                                                "channels": int(medium.n_channels)}


def pool_fire_study(P: dict, log=print) -> dict:
    """Rows (a) and (b) for the pool fire, for two flames: turbulence synthesised on the reference grid (detail
    down to the finest grid: what refining the model's own grid adds) and on the default grid (64: the default
    example's flame, smooth at the reference grid, so the rows converge)."""
    from bench_error import metrics

    from flamespec.render.flames import pool_fire
    from flamespec.render.pipeline import auto_camera

    R = P["ref_resolution"]
    out = {"pixels": P["pixels"], "ref_resolution": R, "rows": [], "flames": {}}
    for noise in (R, P["default_resolution"]):
        ref_vol = pool_fire(R, noise_resolution=noise)
        cam = auto_camera(ref_vol, P["pixels"], P["pixels"])
        res = sorted(set(P["resolutions"]) | set(P["model_resolutions"]))
        vols = {r: pool_fire(r, noise_resolution=noise) for r in res}
        flame = f"noise of the {noise} grid"
        out["flames"][flame] = f"resolution {R} ({' x '.join(map(str, ref_vol.shape))}), model T, step 1/4 voxel"
        for mode in ("xyz", "spectral"):
            render_model(vols[min(vols)], cam, mode)  # warm
            ref, _ = render_model(ref_vol, cam, mode, step_fraction=0.25)
            todo = [("resolution", "T", r) for r in P["resolutions"]]
            todo += [("model", m, r) for r in P["model_resolutions"] for m in MODELS
                     if not (m == "coefficients" and mode != "xyz") and not (m == "T" and r in P["resolutions"])]
            for kind, model, r in todo:
                XYZ, tm = render_model(vols[r], cam, mode, model)
                row = {"flame": flame, "set": kind, "mode": mode, "model": model, "resolution": r,
                       "shape": list(vols[r].shape), **tm, **metrics(XYZ, ref)}
                out["rows"].append(row)
                log(f"[resolution] pool-fire ({flame}) {mode:8s} res {r:4d} model {model:12s}: rel L2 "
                    f"{row['rel_L2']:.2e}, mean dE00 (flame px) {row['dE00_mean_flame']:.2f}")
    return out


def examples_study(P: dict, log=print, only=None) -> dict:
    """Each built-in example at its default resolution (:func:`~flamespec.render.example_resolution.example_resolution`)
    against itself on a finer grid (``example_ref``, or 2x the default where that is larger; spectral, 80 bins,
    step 1/2 voxel there and 1/4 voxel in the reference): the grid error of a default render.  The crosswind fires
    synthesise their turbulence on their own grid (no finer grid holds the same flame): left out, said so."""
    from bench_error import metrics

    from flamespec.render.example_resolution import example_resolution
    from flamespec.render.flames import EXAMPLES
    from flamespec.render.pipeline import auto_camera

    rows, skipped = [], {}
    for name, make in EXAMPLES.items():
        if only is not None and name not in only:
            continue
        if name in ("heptane-pool-fire", "bonfire-crosswind"):
            skipped[name] = "turbulence synthesised on the render's own grid: no finer grid holds the same flame"
            continue
        default = example_resolution(name) if P is FULL else P["default_resolution"]
        R = max(P["example_ref"], 2 * default) if P is FULL else P["example_ref"]
        kw = {}      # the registry's pool fire is one flame at every resolution (turbulence of the 64 grid)
        t0 = time.perf_counter()
        load = os.getloadavg()
        vol = make(default, **kw)
        ref_vol = make(R, **kw)
        cam = auto_camera(ref_vol, P["example_pixels"], P["example_pixels"])
        XYZ, tm = render_model(vol, cam, "spectral")
        ref, tm_ref = render_model(ref_vol, cam, "spectral", step_fraction=0.25)
        rows.append({"example": name, "resolution": default, "reference_resolution": R, "shape": list(vol.shape),
                     "ref_shape": list(ref_vol.shape), **tm, "ref_march_s": tm_ref["march_s"],
                     "wall_s": time.perf_counter() - t0, "load_average": [round(v, 2) for v in load],
                     **metrics(XYZ, ref)})
        log(f"[resolution] {name:10s} res {default} vs {R}: rel L2 {rows[-1]['rel_L2']:.2e}, "
            f"mean dE00 (flame px) {rows[-1]['dE00_mean_flame']:.2f}, {rows[-1]['wall_s']:.0f} s")
    return {"pixels": P["example_pixels"], "rows": rows, "skipped": skipped}


def run(quick: bool = False, log=print) -> dict:
    P = QUICK if quick else FULL
    t = time.perf_counter()
    res = {"parameters": P, "pool_fire": pool_fire_study(P, log), "examples": examples_study(P, log)}
    res["wall_s"] = time.perf_counter() - t
    return res


def markdown(res: dict) -> str:
    pf = res["pool_fire"]
    lines = ["### Grid resolution and interpolation model (pool fire, against the same flame on a finer grid)", "",
             f"Reference: the same flame at resolution {pf['ref_resolution']}, model T, step 1/4 voxel, the same "
             f"mode; {pf['pixels']}x{pf['pixels']} pixels, seed 0. Two flames: the turbulence synthesised on the "
             f"reference grid (detail down to its voxels: a coarser grid point-samples it) and on the default "
             f"grid (the default example's own flame, smooth on the reference grid). Models: `T` = T and "
             "densities trilinear, then the tables in T (flamespec); `1/T` = 1/T trilinear, then the tables; "
             "`coefficients` = kappa and j computed at the voxel centres and interpolated themselves (XYZ mode "
             "only). Step 1/2 voxel (the default) in every row, so a row is the total error of a default render "
             "of that grid with that model.", "",
             "| flame | mode | model | resolution (grid) | rel L2 (XYZ) | mean dE00 | mean dE00 (flame px) | "
             "max dE00 | preprocess [s] | march [s] |", "|---|---|---|---|---|---|---|---|---|---|"]
    rows = sorted(pf["rows"], key=lambda r: (r["flame"], r["mode"], r["resolution"], MODELS.index(r["model"])))
    for r in rows:
        lines.append(f"| {r['flame']} | {r['mode']} | {r['model']} | {r['resolution']} "
                     f"({' x '.join(map(str, r['shape']))}) | {r['rel_L2']:.2e} | {r['dE00_mean']:.3f} | "
                     f"{r['dE00_mean_flame']:.3f} | {r['dE00_max']:.2f} | {r['preprocess_s']:.2f} | "
                     f"{r['march_s']:.2f} |")
    ex = res["examples"]
    lines += ["", f"Each built-in example at its default resolution (`flamespec.render.example_resolution`; spectral, "
              f"80 bins, step 1/2 voxel) against the same flame on a finer grid (step 1/4 voxel), "
              f"{ex['pixels']}x{ex['pixels']} pixels:", "",
              "| example | default resolution (grid) | reference | rel L2 (XYZ) | mean dE00 | mean dE00 (flame px) | "
              "max dE00 | channels | preprocess [s] | march [s] |",
              "|---|---|---|---|---|---|---|---|---|---|"]
    for r in ex["rows"]:
        lines.append(f"| {r['example']} | {r['resolution']} ({' x '.join(map(str, r['shape']))}) | "
                     f"{r.get('reference_resolution', '')} | {r['rel_L2']:.2e} | {r['dE00_mean']:.3f} | "
                     f"{r['dE00_mean_flame']:.3f} | {r['dE00_max']:.2f} | {r['channels']} | {r['preprocess_s']:.1f} | "
                     f"{r['march_s']:.2f} |")
    for name, why in ex.get("skipped", {}).items():
        lines.append(f"\n{name}: not in this table ({why}).")
    lines.append("")
    return "\n".join(lines)


def examples_markdown(ex: dict, header: str) -> str:
    """The example table alone (benchmarks/results/example_resolution.md)."""
    table = markdown({"pool_fire": {"ref_resolution": "", "pixels": "", "rows": []}, "examples": ex})
    return header + "\n" + table[table.index("Each built-in example"):]


def main(argv=None):
    """``python benchmarks/bench_error_resolution.py [--examples NAME ...]``: the example table only, written to
    benchmarks/results/example_resolution.{md,json} (merged by example name with the stored rows)."""
    import argparse
    import json
    import sys
    from pathlib import Path

    here = Path(__file__).resolve().parent
    sys.path.insert(0, str(here))
    ap = argparse.ArgumentParser(description="grid error of each built-in example at its default resolution")
    ap.add_argument("--examples", nargs="*", help="only these examples (default: all)")
    a = ap.parse_args(argv)
    out = here / "results" / "example_resolution.json"
    stored = json.loads(out.read_text()) if out.exists() else {"pixels": FULL["example_pixels"], "rows": [],
                                                               "skipped": {}}
    t = time.perf_counter()
    ex = examples_study(FULL, only=a.examples)
    new = {r["example"] for r in ex["rows"]}
    ex["rows"] = [r for r in stored["rows"] if r["example"] not in new] + ex["rows"]
    ex["skipped"] = {**stored.get("skipped", {}), **ex["skipped"]}
    if "note" in stored and not {r["example"] for r in stored["rows"]} <= new:
        ex["note"] = stored["note"]
    out.write_text(json.dumps(ex, indent=1))
    loads = "; ".join(f"{r['example']} {r['load_average'][0]:.1f}" for r in ex["rows"] if "load_average" in r)
    header = (f"# Grid error of each built-in example at its default resolution\n\n`python "
              f"benchmarks/bench_error_resolution.py`, last run {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())} "
              f"({time.perf_counter() - t:.0f} s) on the shared 2-core machine; 1-minute load average at the start "
              f"of each example: {loads or 'not recorded'}{'; ' + ex['note'] if ex.get('note') else ''}. The errors do not depend on "
              f"the load, the times do.\n")
    (here / "results" / "example_resolution.md").write_text(examples_markdown(ex, header))
    print(examples_markdown(ex, header))


if __name__ == "__main__":
    main()
