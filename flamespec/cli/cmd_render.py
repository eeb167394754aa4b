"""``flamespec render``: render a scene file or a built-in flame to OpenEXR and PNG."""

from __future__ import annotations

import argparse
import sys
from dataclasses import replace
from pathlib import Path

import numpy as np

from flamespec import __version__
from flamespec.cli._common import positive, print_json
from flamespec.errors import OptionError, ValidationError
from flamespec.references import DATA_KEYS, citation_line, citations
from flamespec.render import flames
from flamespec.render.animated import ANIMATED
from flamespec.render.metadata import render_metadata
from flamespec.render.options import (
    Budget,
    CameraSpec,
    DisplayOptions,
    RenderOptions,
    VolumeSpec,
)
from flamespec.render.output import atomic_files, check_writable, write_exr, write_png
from flamespec.render.pipeline import display, render_scene, render_showcase, showcase_spp
from flamespec.render.scene import Scene, load_scene, scene_from_dict
from flamespec.render.sequence import SequenceOptions, render_sequence, render_tiled
from flamespec.render.sequence_cluster import client_for, default_workers
from flamespec.render.sequence_frames import parse_frames
from flamespec.render.showcase import SHOWCASES


def register(sub) -> None:
    p = sub.add_parser(
        "render", help="render a flame (scene file or built-in example) to EXR/PNG",
        description="Render a volume of temperature, pressure, species and soot with a physically based ray-marcher "
                    "(Pegoraro & Parker 2006): spectral absorption and emission of the species present, the RTE "
                    "integrated along camera rays, CIE XYZ, Naka-Rushton adaptation, sRGB. The EXR holds linear "
                    "absolute XYZ (Y in cd/m^2) with metadata; the PNG the displayed image.",
        epilog="examples:  flamespec render --list-examples\n"
               "           flamespec render --example na-flame -o na.exr --png na.png\n"
               "           flamespec render scene.toml -o out.exr --png out.png --mode xyz\n"
               "           flamespec render --lineup Li Ba Na K Sr Ca Cu --png docs/images/figure5.png\n"
               "           flamespec render --example pool-fire-animated --frames all -o out/frame_{:04d}.exr\n"
               "scene files: see the README (section 'Scene files') or flamespec/render/scene.py",
        formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("scene", nargs="?", help="scene file (TOML)")
    p.add_argument("--example", metavar="NAME", help="render a built-in flame instead of a scene file")
    p.add_argument("--list-examples", action="store_true", help="list the built-in flames")
    p.add_argument("--lineup", nargs="+", metavar="EL",
                   help="seeded flames of these metals side by side (the paper's Fig. 5)")
    p.add_argument("--lineup-adaptation", choices=("each", "shared"), default="each",
                   help="lineup display: each flame as a viewer adapted to it sees it (default), or one adaptation "
                        "for all (compares their brightness: the Na flame outshines the others by 10-1000x)")
    p.add_argument("-o", "--output", metavar="EXR", help="OpenEXR output (linear XYZ, float32)")
    p.add_argument("--png", metavar="PNG", help="PNG output (display sRGB)")
    p.add_argument("--resolution", type=int, metavar="N", help="grid cells along the longest axis (built-in flames; "
                   "default 128 for the pool fires, 64 for the laminar flames: their measured grid error)")
    p.add_argument("--width", type=int, help="image width in pixels (default 256)")
    p.add_argument("--height", type=int, help="image height in pixels (default 256)")
    p.add_argument("--mode", choices=["spectral", "xyz"], help="fully spectral (default) or the paper's XYZ mode")
    p.add_argument("--bins", type=int, help="display spectral bins over 360-830 nm (default 80)")
    p.add_argument("--backend", choices=["auto", "numba", "numpy"], help="ray-marcher back end (default auto)")
    p.add_argument("--step-fraction", type=float, help="march step as a fraction of a voxel (default 0.5)")
    p.add_argument("--adaptation-luminance", type=float, metavar="CD_M2",
                   help="absolute adaptation luminance of the viewer for display, e.g. 0.01 (night) to 1e4 "
                        "(daylight) (default: adapted to the flame's own mean luminance)")
    p.add_argument("--adaptation", choices=["flame", "scene", "luminance", "mean"],
                   help="display adaptation: to the flame's pixels (default; 'scene' for the path-traced "
                        "examples: the log-average of the lit scene), the image mean luminance, or the paper's "
                        "per-cone mean LMS")
    p.add_argument("--spp", type=int, metavar="N", help="samples per pixel, stratified (default 1; 4-16 anti-alias)")
    p.add_argument("--pixel-filter", choices=["box", "gaussian", "blackman-harris"],
                   help="pixel filter of the samples (default box: the pixel's area)")
    p.add_argument("--spectral-channels", action="store_true",
                   help="also store the display-bin spectral radiance as EXR channels")
    p.add_argument("--max-memory-gib", type=positive, metavar="GIB",
                   help="refuse renders estimated to need more memory (default: 3/4 of this machine's)")
    p.add_argument("--max-minutes", type=positive, metavar="MIN",
                   help="refuse renders estimated to take longer (default 60)")
    p.add_argument("--json", action="store_true", help="print a JSON summary (timings, absorbers, files)")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    seq = p.add_argument_group("sequences and tiles on dask.distributed (docs/simulations.md)")
    seq.add_argument("--frames", metavar="SEL", help="frames of a file with time steps or an animated example: all, "
                     "N, FIRST:LAST or FIRST:LAST:STEP (last included); several frames need -o with the frame "
                     "number, e.g. out/frame_{:04d}.exr")
    seq.add_argument("--scheduler", metavar="ADDR", help="dask scheduler, e.g. tcp://HOST:8786 (default "
                     "$DASK_SCHEDULER_ADDRESS, else a local cluster with one worker per core)")
    seq.add_argument("--workers", type=int, metavar="N", help="workers of the local cluster (default: one per core)")
    seq.add_argument("--tiles", type=int, metavar="N", help="split one frame into N bands of image rows across the "
                     "workers (same image as one process)")
    seq.add_argument("--preview", choices=["mp4", "gif", "none"], default="mp4",
                     help="sequence preview beside the frames (default mp4)")
    seq.add_argument("--per-frame-tables", action="store_true",
                     help="each frame its own spectral tables (default: one set for the whole sequence)")
    p.set_defaults(func=run)


def _check_output(path, suffix):
    if path is None:
        return None
    path = Path(path)
    if path.suffix.lower() != suffix:
        raise ValidationError(f"{path}: expected a {suffix} file name")
    return path


#: flag -> (options type, field): CLI values go through the same options types as the scene file.
_FLAGS = {
    "resolution": (VolumeSpec, "resolution"), "width": (CameraSpec, "width"), "height": (CameraSpec, "height"),
    "mode": (RenderOptions, "mode"), "bins": (RenderOptions, "bins"), "backend": (RenderOptions, "backend"),
    "step_fraction": (RenderOptions, "step_fraction"),
    "adaptation_luminance": (DisplayOptions, "adaptation_luminance_cd_m2"),
    "adaptation": (DisplayOptions, "adaptation"), "spp": (RenderOptions, "spp"),
    "pixel_filter": (RenderOptions, "pixel_filter"),
}


def _overrides(args, cls) -> dict:
    return {f: getattr(args, flag) for flag, (c, f) in _FLAGS.items() if c is cls and getattr(args, flag) is not None}


def _with(obj, changes: dict):
    """``obj`` with the CLI's changes, checked by the options type; an OptionError names the flag."""
    try:
        return replace(obj, **changes)
    except OptionError as exc:
        flag = next((fl for fl, (c, f) in _FLAGS.items() if c is type(obj) and f == exc.field), exc.field)
        raise ValidationError(f"--{flag.replace('_', '-')} {exc.value!r}: expected {exc.expected}") from None


def _budget(args) -> Budget:
    kw = {}
    if args.max_memory_gib is not None:
        kw["max_memory_bytes"] = args.max_memory_gib * 1024.0 ** 3
    if args.max_minutes is not None:
        kw["max_seconds"] = args.max_minutes * 60.0
    return Budget(**kw)


def _scene(args) -> Scene:
    if args.example and args.scene:
        raise ValidationError("give a scene file or --example NAME, not both")
    if args.example:
        scene = scene_from_dict({"scene": {"name": args.example}, "volume": {"example": args.example}},
                                f"example:{args.example}")
    elif args.scene:
        scene = load_scene(args.scene)
    else:
        raise ValidationError("give a scene file, --example NAME, --lineup or --list-examples")
    if getattr(args, "frames", None) is not None:      # --frames: the frames of a sequence, or one frame
        scene = replace(scene, frames=parse_frames(args.frames), time_s=None)
    return replace(scene, volume=_with(scene.volume, _overrides(args, VolumeSpec)),
                   camera=_with(scene.camera, _overrides(args, CameraSpec)),
                   render=_with(scene.render, _overrides(args, RenderOptions)),
                   display=_with(scene.display, _overrides(args, DisplayOptions)))


def _metadata(scene_name: str, res, volume_model: str, step_fraction: float, ropt=None, disp=None) -> dict:
    """EXR metadata: what was rendered, with the references of the data and models this render used."""
    return {"scene": scene_name, "flamespec_version": __version__, "mode": res.mode,
            "absorbers": ",".join(res.spectra.names),
            "left_out": "; ".join(f"{k}: {v}" for k, v in res.spectra.skipped.items()),
            "references": citation_line(res.references),
            "data_sources": ", ".join(k for k in res.references if k in DATA_KEYS),
            "volume_model": volume_model, "units": "XYZ absolute, Y in cd/m^2",
            "fine_spectral_bins": str(res.spectra.n_bins), "display_bins": str(res.spectra.grid.display.n_bins),
            "step_fraction": str(step_fraction), **render_metadata(ropt, disp)}


def run(args) -> int:
    if args.list_examples:
        ex = {**flames.list_examples(), **{k: a.description for k, a in ANIMATED.items()},
              **{k: " ".join((fn.__doc__ or "").split()).split("; ")[0].split(". ")[0] for k, fn in SHOWCASES.items()}}
        if args.json:
            print_json(ex)
        else:
            for name, desc in ex.items():
                print(f"{name:24s} {desc}")
        return 0
    if args.tiles is not None or "{" in (args.output or ""):
        return _sequence(args)
    exr = _check_output(args.output, ".exr")
    png = _check_output(args.png, ".png")
    if exr is None and png is None:
        raise ValidationError("nothing to write: give -o OUT.exr and/or --png OUT.png")
    check_writable([exr, png])          # before any work: a bad output path must not cost a render
    log = (lambda *a: print(*a, file=sys.stderr)) if not args.json else (lambda *a: None)
    budget = _budget(args)
    if args.lineup:
        return _lineup(args, exr, png, log, budget)
    if args.example in SHOWCASES:
        ropt = _with(RenderOptions(mode="xyz"), _overrides(args, RenderOptions))
        disp = _with(DisplayOptions(adaptation="scene"), _overrides(args, DisplayOptions))
        res = render_showcase(args.example, ropt, resolution=args.resolution, width=args.width, height=args.height,
                              budget=budget, progress=not args.no_progress, log=log)
        ropt = replace(ropt, spp=showcase_spp(ropt))        # what the showcase rendered with (metadata)
        name, model = args.example, args.example
    else:
        scene = _scene(args)
        ropt, disp, name = scene.render, scene.display, scene.name
        res = render_scene(scene, budget=budget, progress=not args.no_progress, log=log)
        model = scene.volume.example or scene.volume.file
    rgb = display(res.XYZ, disp)
    meta = _metadata(name, res, model, ropt.step_fraction, ropt, disp)
    extra = None
    if args.spectral_channels and res.mode == "spectral":
        disp_rad = res.spectra.display_radiance(res.radiance)
        de = res.spectra.grid.display.edges
        extra = {f"spectral.{0.5e9 * (de[i] + de[i + 1]):.1f}nm": disp_rad[..., i] * 1e-9 for i in range(de.size - 1)}
        meta["spectral_units"] = "W m^-2 sr^-1 nm^-1, display-bin averages, vacuum wavelength"
    _write_all(exr, png, res.XYZ, rgb, meta, extra, name)
    written = [str(p) for p in (exr, png) if p is not None]
    H, W = res.XYZ.shape[:2]
    summary = {"scene": name, "files": written, "timings_s": res.timings, "absorbers": list(res.spectra.names),
               "left_out": res.spectra.skipped, "spectral_bins": res.spectra.n_bins, "image": [W, H],
               "max_luminance_cd_m2": float(res.XYZ[..., 1].max()), "references": citations(res.references)}
    if args.json:
        print_json(summary)
    else:
        log("wrote " + ", ".join(written))
    return 0


def _sequence(args) -> int:
    """--frames (a sequence, -o PATTERN) or --tiles (one frame in bands) on dask.distributed; every argument is
    checked before the cluster starts."""
    log = (lambda *a: print(*a, file=sys.stderr)) if not args.json else (lambda *a: None)
    if args.workers is not None and args.workers < 1:
        raise ValidationError(f"--workers {args.workers}: expected an integer >= 1")
    scene = _scene(args)
    if args.tiles is not None and not 1 <= args.tiles <= scene.camera.height:
        raise ValidationError(f"--tiles {args.tiles}: expected an integer from 1 to the image height "
                              f"{scene.camera.height}")
    n_tasks = args.tiles or len(scene.frame_indices())        # the frame selection checked against the data
    if args.tiles is not None:
        exr, png = _check_output(args.output, ".exr"), _check_output(args.png, ".png")
        if exr is None and png is None:
            raise ValidationError("nothing to write: give -o OUT.exr and/or --png OUT.png")
        check_writable([exr, png])
    else:
        if not args.output:
            raise ValidationError("a sequence needs -o with the frame number, e.g. -o out/frame_{:04d}.exr")
        if args.png:
            raise ValidationError("--png: a sequence writes EXR frames and a preview (--preview mp4|gif); "
                                  "render one frame with --frames N -o F.exr --png F.png")
        opts = SequenceOptions(args.output, preview=args.preview, progress=not args.no_progress and not args.json,
                               shared_tables=not args.per_frame_tables)
    with client_for(args.scheduler, workers=args.workers or default_workers(n_tasks)) as client:
        if args.tiles is not None:
            res = render_tiled(scene, client, args.tiles, log=log)
            meta = _metadata(scene.name, res, scene.volume.example or scene.volume.file, scene.render.step_fraction,
                             scene.render, scene.display)
            _write_all(exr, png, res.XYZ, display(res.XYZ, scene.display), meta, None, scene.name)
            summary = {"scene": scene.name, "files": [str(p) for p in (exr, png) if p], "tiles": args.tiles,
                       "timings_s": res.timings, "references": citations(res.references)}
            failed = {}
        else:
            res = render_sequence(scene, opts, client, log=log)
            failed = res.failed
            summary = {"scene": scene.name, "manifest": str(res.manifest), "rendered": sorted(res.rendered),
                       "skipped": sorted(res.skipped), "failed": {str(k): v for k, v in failed.items()},
                       "preview": str(res.preview) if res.preview else None, "wall_s": res.wall_s,
                       "frame_s": {str(k): v for k, v in sorted(res.frame_seconds.items())}}
    if args.json:
        print_json(summary)
    elif "manifest" in summary:
        log(f"{len(summary['rendered'])} frames rendered, {len(summary['skipped'])} already complete; manifest "
            f"{summary['manifest']}" + (f"; preview {summary['preview']}" if summary["preview"] else ""))
    else:
        log("wrote " + ", ".join(summary["files"]))
    if failed:
        print(f"flamespec: {len(failed)} frame(s) failed: " + "; ".join(f"frame {k}: {v}" for k, v in
                                                                      sorted(failed.items())), file=sys.stderr)
        return 1
    return 0


def _write_all(exr, png, XYZ, rgb, meta, extra, title) -> None:
    """EXR and PNG together: both are written to temporary files and renamed only when both succeeded."""
    targets = [p for p in (exr, png) if p is not None]
    with atomic_files(targets) as tmps:
        tmp = dict(zip(targets, tmps))
        if exr is not None:
            write_exr(tmp[exr], XYZ, channel_names=("X", "Y", "Z"), metadata=meta, extra_channels=extra)
        if png is not None:
            write_png(tmp[png], rgb, metadata={"Software": f"flamespec {__version__}", "Title": title})


def _lineup(args, exr, png, log, budget: Budget) -> int:
    """Seeded flames side by side (same camera; one adaptation per flame, or shared): the paper's Figure 5."""
    ropt = _with(RenderOptions(), _overrides(args, RenderOptions))
    disp = _with(DisplayOptions(), _overrides(args, DisplayOptions))
    size = _with(CameraSpec(width=96, height=192), _overrides(args, CameraSpec))
    vspec = _with(VolumeSpec(example="na-flame", resolution=48), _overrides(args, VolumeSpec))
    images, refs = [], []
    for el in args.lineup:
        name = f"{el.lower()}-flame"
        if name not in flames.EXAMPLES:
            raise ValidationError(f"--lineup {el}: no seeded flame for {el!r}; metals: {', '.join(flames.SEED_METALS)}")
        scene = Scene(f"lineup:{el}", name, replace(vspec, example=name), size, ropt, disp)
        res = render_scene(scene, budget=budget, progress=not args.no_progress, log=log)
        images.append(res.XYZ)
        refs += res.references
    XYZ = np.concatenate(images, axis=1)
    each = args.lineup_adaptation == "each"
    rgb = np.concatenate([display(img, disp) for img in images], axis=1) if each else display(XYZ, disp)
    meta = {"scene": "lineup " + " ".join(args.lineup), "flamespec_version": __version__,
            "display_adaptation": f"{disp.adaptation}, " + ("each flame its own" if each else "shared by all"),
            "references": citation_line(refs)}
    _write_all(exr, png, XYZ, rgb, meta, None, meta["scene"])
    written = [str(p) for p in (exr, png) if p is not None]
    if args.json:
        print_json({"scene": meta["scene"], "files": written, "elements": list(args.lineup),
                    "image": [int(XYZ.shape[1]), int(XYZ.shape[0])],
                    "max_luminance_cd_m2": float(XYZ[..., 1].max()), "references": citations(refs)})
    else:
        log("wrote " + ", ".join(written))
    return 0
