"""Scene -> image, each stage once: options -> volume -> medium (tables) -> march or path trace -> XYZ.

:func:`render_scene` is what ``flamespec render`` runs; :func:`render_volume` the same from a volume and a camera
(the Python entry point).  The stages and where they live::

    Scene (render.scene: VolumeSpec, CameraSpec, RenderOptions, DisplayOptions; budget checked, render.options)
      -> Volume (render.flames or a file, render.volume)
      -> Medium + SceneSpectra (render.assemble: optics.tables -> transport.medium)
      -> radiance (transport.march.render_image; or render.pathtrace when meshes, refraction or scattering)
      -> absolute CIE XYZ (SceneSpectra.radiance_to_XYZ) -> display sRGB (render.display, P&P eq. 13)
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field, replace

import matplotlib.image as mpimg
import numpy as np

from flamespec import references
from flamespec.errors import ValidationError
from flamespec.optics.refractive_index import refractive_index_grid
from flamespec.optics.tables import SceneSpectra
from flamespec.render.assemble import build_medium
from flamespec.render.camera import auto_camera, make_camera
from flamespec.render.display import display_xyz
from flamespec.render.geometry import Mesh, Scene, load_mesh, transform_matrix
from flamespec.render.options import (
    Budget,
    DisplayOptions,
    RenderOptions,
    VolumeSpec,
    check_budget,
    estimate_render,
)
from flamespec.render.pathtrace import PathTracer
from flamespec.render.patch_lights import with_patch_lights
from flamespec.render.pixel_filter import pixel_sample_offsets
from flamespec.render.scene import Scene as SceneFile
from flamespec.render.showcase import SHOWCASES
from flamespec.spectra.deposit import deposit_kernels_ready
from flamespec.transport.march import kernels_need_compiling, render_image
from flamespec.transport.refractive import refractive_field
from flamespec.transport.scatter import ScatteringSpec

__all__ = ["RenderResult", "render_scene", "render_volume", "render_showcase", "display", "load_meshes", "auto_camera",
           "make_camera", "sample_offsets", "showcase_spp", "SHOWCASE_SPP"]


@dataclass
class RenderResult:
    """Everything a render produced.

    XYZ : (H, W, 3) absolute CIE XYZ (Y in cd m^-2); radiance : (H, W, nC) marched channels;
    spectra : the scene's tables; mode : "spectral" or "xyz"; timings : seconds per stage;
    medium : what was marched; references : keys of :mod:`flamespec.references` for the data and models used.
    """

    XYZ: np.ndarray
    radiance: np.ndarray
    spectra: SceneSpectra
    mode: str
    timings: dict = field(default_factory=dict)
    medium: object = None
    references: tuple[str, ...] = ()


#: The cold-start notice (measured on the idle 2-core machine, 2026-12-15: the README's na-flame render from an
#: empty numba cache, ~4 s for the line tables' kernels and ~10 s for the march's).
_COMPILING = ("compiling numba kernels, once (about 15 s on an idle 2-core machine; later runs load them from "
              "numba's cache; `flamespec compile` does it ahead of time)")


def _noop(*_args) -> None:
    return None


def volume_cells_bound(spec: VolumeSpec) -> int | None:
    """An upper bound of a built-in flame's grid cells before it is built (``resolution`` cells on its longest axis);
    None for a file (its size is known once read)."""
    return spec.resolution ** 3 if spec.example is not None else None


def render_scene(scene: SceneFile, *, budget: Budget = Budget(), progress: bool = True, log=None) -> RenderResult:
    """Render a validated :class:`~flamespec.render.scene.Scene`: its volume, camera, meshes and options.

    The memory and time are estimated and checked against ``budget`` before the volume is built, and again
    (with the real grid and channel count) before the march allocates its image.
    """
    say = log or _noop
    cells = volume_cells_bound(scene.volume)
    if cells is not None:
        check_budget(estimate_render(cells, scene.camera.width, scene.camera.height, scene.render,
                                     longest_axis=scene.volume.resolution), budget)
    t0 = time.perf_counter()
    volume = scene.load_volume()
    t_volume = time.perf_counter() - t0
    say(f"scene {scene.name}: grid {volume.shape}, species {', '.join(volume.species) or 'none'}"
        f"{', soot' if volume.soot_volume_fraction is not None else ''} ({t_volume:.2f} s)")
    camera = make_camera(scene.camera, volume)
    res = render_volume(volume, camera, scene.render, meshes=load_meshes(scene.meshes), budget=budget,
                        progress=progress, log=log)
    res.timings = {"volume_s": t_volume, **res.timings}
    return res


def render_volume(volume, camera, opts: RenderOptions = RenderOptions(), *, meshes: tuple = (),
                  budget: Budget = Budget(), progress: bool = True, log=None, medium=None,
                  spectra: SceneSpectra | None = None) -> RenderResult:
    """Render a volume through a camera: straight rays (:func:`~flamespec.transport.march.render_image`) or, when
    there are meshes, refraction or scattering, the path tracer (:class:`~flamespec.render.pathtrace.PathTracer`).

    ``medium`` and ``spectra`` may be given to reuse tables built before (both from
    :func:`~flamespec.render.assemble.build_medium` of this volume and ``opts``).
    """
    say = log or _noop
    timings = {}
    n_abs = len(volume.species) + (volume.soot_volume_fraction is not None)
    check_budget(estimate_render(int(np.prod(volume.shape)), camera.width, camera.height, opts,
                                 n_absorbers=max(n_abs, 1), longest_axis=max(volume.shape)), budget)
    # a fresh install compiles the numba kernels on first use: say so before the tables (whose line deposition
    # compiles first) rather than after them
    said_compiling = False
    if medium is None and not (meshes or opts.needs_path_tracer) and (
            kernels_need_compiling(3 if opts.mode == "xyz" else 0, opts.march.backend)
            or (volume.species and not deposit_kernels_ready(opts.march.backend))):
        say(_COMPILING)
        said_compiling = True
    t0 = time.perf_counter()
    if medium is None or spectra is None:
        medium, spectra = build_medium(volume, opts.mode, opts.spectral)
    timings["preprocess_s"] = time.perf_counter() - t0
    check_budget(estimate_render(int(np.prod(volume.shape)), camera.width, camera.height, opts,
                                 n_absorbers=medium.tables.n_absorbers, channels=medium.n_channels,
                                 longest_axis=max(volume.shape)), budget)
    say(f"preprocessing {timings['preprocess_s']:.2f} s: absorbers {', '.join(spectra.names) or 'none'}; "
        f"{spectra.n_bins} spectral bins ({opts.bins} display bins + refinement)")
    for r in spectra.report:
        if r.kind != "soot":
            say(f"  {r.name}: {r.n_lines_kept}/{r.n_lines_total} lines kept (cull bound {r.cull_bound:.2g}), "
                f"{r.n_lines_refined} resolved on a fine grid")
    for name, why in spectra.skipped.items():
        say(f"  left out {name}: {why}")
    bg = spectra.background_channels(opts.background_radiance_si, opts.mode) if opts.background_radiance else None
    t1 = time.perf_counter()
    offsets = sample_offsets(camera, opts)
    if meshes or opts.needs_path_tracer:
        rad = _path_trace(volume, medium, camera, opts, meshes, bg, progress, offsets)
        timings["path_trace_s"] = time.perf_counter() - t1
        say(f"path tracing {timings['path_trace_s']:.2f} s ({camera.width}x{camera.height}, {opts.spp} spp, "
            f"{len(meshes)} meshes, refraction {'x%g' % opts.refraction_exaggerate if opts.refraction else 'off'})")
    else:
        m = opts.march
        if not said_compiling and kernels_need_compiling(medium.n_channels, m.backend):
            say(_COMPILING)
        rad = render_image(medium, camera, backend=m.backend, progress=progress, seed=m.seed,
                           step_fraction=m.step_fraction, jitter=m.jitter, background=bg, spp=opts.spp,
                           pixel_offsets=offsets)
        timings["march_s"] = time.perf_counter() - t1
        say(f"march {timings['march_s']:.2f} s ({camera.width}x{camera.height}, {opts.spp} spp, "
            f"{opts.pixel_filter} filter, backend {m.backend})")
    refs = references.used_by(spectra.names, spectra.report, mode=opts.mode, refraction=opts.refraction,
                              scattering=opts.scattering_coefficient_per_m > 0, meshes=bool(meshes))
    return RenderResult(spectra.radiance_to_XYZ(rad, opts.mode), rad, spectra, opts.mode, timings, medium, refs)


def sample_offsets(camera, opts: RenderOptions) -> np.ndarray:
    """Sub-pixel sample positions (spp, H*W, 2) of a render: stratified, distributed by ``opts.pixel_filter``
    (:func:`~flamespec.render.pixel_filter.pixel_sample_offsets`), seeded by the render's seed; the pixel centres
    for one sample with the box filter."""
    rng = np.random.default_rng([int(opts.march.seed), 0x5EED])
    return pixel_sample_offsets(opts.spp, camera.width * camera.height, rng, opts.pixel_filter)


def _path_trace(volume, medium, camera, opts: RenderOptions, meshes, background, progress,
                offsets=None) -> np.ndarray:
    t = medium.tables
    scene = Scene(tuple(meshes), medium.n_channels, channel_kind=t.channel_kind, channel_axis=t.channel_axis)
    refr = None
    if opts.refraction:
        refr = refractive_field(refractive_index_grid(volume, exaggerate=opts.refraction_exaggerate), medium.grid)
    scat = ScatteringSpec(np.full(medium.n_channels, opts.scattering_coefficient_per_m), opts.scattering_g) \
        if opts.scattering_coefficient_per_m > 0 else None
    tracer = PathTracer(medium, scene, refraction=refr, scattering=scat, background=background, bounces=opts.bounces,
                        step_fraction=opts.march.step_fraction, backend=opts.march.backend,
                        chord_samples=opts.refraction_chord_samples)
    tracer = with_patch_lights(tracer, seed=opts.march.seed)          # the showcases' default (patch_lights.py)
    return tracer.render(camera, spp=opts.spp, seed=opts.march.seed, progress=progress, pixel_offsets=offsets)


def display(XYZ: np.ndarray, opts: DisplayOptions = DisplayOptions()) -> np.ndarray:
    """Display sRGB (encoded, [0, 1]) of an absolute XYZ image (:func:`flamespec.render.display.display_xyz`).

    Default: the viewer adapted to the flame's own mean luminance (at least the dark-adapted threshold), the
    Naka-Rushton response (P&P eq. 13) of each pixel's luminance, each pixel shown at its own CIELAB hue (out-of-gamut
    colours mapped towards the white point at constant hue).  ``adaptation = "mean"`` with ``response = "cone"`` is
    the paper's per-cone mean-LMS adaptation; ``adaptation_luminance_cd_m2`` a stated, absolute adaptation.
    """
    return display_xyz(XYZ, opts)


def load_meshes(specs) -> tuple[Mesh, ...]:
    """[[mesh]] tables -> :class:`~flamespec.render.geometry.Mesh` objects, placed by their transforms."""
    meshes = []
    for m in specs or ():
        matrix = transform_matrix(translate=m.get("translate_m", (0.0, 0.0, 0.0)),
                                  rotate_deg=m.get("rotate_deg", (0.0, 0.0, 0.0)), scale=m.get("scale", 1.0))
        mesh = load_mesh(m["file"], albedo=m.get("albedo", 0.5), matrix=matrix)
        if "texture" in m:
            tex = np.asarray(mpimg.imread(m["texture"]), dtype=float)[..., :3]
            if mesh.uv is None:
                raise ValidationError(f"{m['file']}: a texture needs UV coordinates in the mesh file")
            mesh = replace(mesh, texture=tex)
        meshes.append(mesh)
    return tuple(meshes)



#: Samples per pixel of a showcase when the options ask for one (a path-traced scene needs several).
SHOWCASE_SPP = 4


def showcase_spp(opts: RenderOptions) -> int:
    """The samples per pixel a showcase renders with: ``opts.spp``, or :data:`SHOWCASE_SPP` when that is 1."""
    return opts.spp if opts.spp > 1 else SHOWCASE_SPP


def render_showcase(name: str, opts: RenderOptions, *, resolution: int | None = None, width: int | None = None,
                    height: int | None = None, budget: Budget = Budget(), progress: bool = True,
                    log=None) -> RenderResult:
    """Render one of :data:`flamespec.render.showcase.SHOWCASES` (the paper's Figs. 1 and 2)."""
    if name not in SHOWCASES:
        raise ValidationError(f"no showcase {name!r}; expected one of {', '.join(SHOWCASES)}")
    kw = {k: v for k, v in (("resolution", resolution), ("width", width), ("height", height)) if v is not None}
    spp = showcase_spp(opts)
    res_cells = kw.get("resolution", 48)
    check_budget(estimate_render(res_cells ** 3, kw.get("width", 200), kw.get("height", 200), replace(opts, spp=spp),
                                 longest_axis=res_cells), budget)
    sc = SHOWCASES[name](**kw, spp=spp)
    t0 = time.perf_counter()
    res = sc.render(opts, progress=progress)
    seconds = time.perf_counter() - t0
    (log or _noop)(f"{sc.description}: {seconds:.1f} s")
    refs = references.used_by(res.spectra.names, res.spectra.report, mode=opts.mode,
                              refraction=sc.refraction_exaggerate is not None, meshes=bool(sc.meshes))
    return RenderResult(res.spectra.radiance_to_XYZ(res.image, opts.mode), res.image, res.spectra, opts.mode,
                        {"total_s": seconds}, res.medium, refs)
