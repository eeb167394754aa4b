"""Three example scenes after Pegoraro & Parker (2006), Figs. 1 and 2, ready to render.

* :func:`stick_behind_flame` -- a wooden stick seen through a candle flame; the hot air warps it (refraction
  exaggerated, as in the paper's Fig. 1 right).
* :func:`brick_wall_behind_flame` -- a brick wall seen through the candle's hot plume (Fig. 2).
* :func:`pool_fire_floor` -- a pool fire lighting a floor, the fire the only light (Fig. 1 middle);
* :func:`pool_fire_room` -- the pool fire in a closed room, two bounces (Fig. 1 left).

Each function ``(resolution, width, height, spp) -> ShowcaseScene``; :meth:`ShowcaseScene.render` builds the
scene's medium with the render options' spectra and path-traces it.  All meshes are procedural (trimesh boxes /
cylinders / quads, procedural textures): nothing is downloaded.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

from flamespec.backend import DEFAULT_BACKEND
from flamespec.optics.colorimetry import spectral_to_XYZ
from flamespec.optics.refractive_index import refractive_index_grid
from flamespec.render.assemble import build_medium
from flamespec.render.camera import PinholeCamera
from flamespec.render.flames import EXAMPLES
from flamespec.render.geometry import (
    Mesh,
    Scene,
    box_mesh,
    brick_texture,
    checker_texture,
    cylinder_mesh,
    quad_mesh,
    transform_matrix,
    wood_texture,
)
from flamespec.render.guiding import train_guide
from flamespec.render.options import RenderOptions
from flamespec.render.patch_lights import build_patch_lights
from flamespec.render.pathtrace import PathTracer
from flamespec.render.pixel_filter import pixel_sample_offsets
from flamespec.transport.medium import Medium
from flamespec.transport.options import DEFAULT_STEP_FRACTION
from flamespec.transport.refractive import refractive_field

__all__ = ["ShowcaseScene", "ShowcaseResult", "stick_behind_flame", "brick_wall_behind_flame", "pool_fire_floor",
           "pool_fire_room", "SHOWCASES"]


@dataclass(frozen=True)
class ShowcaseResult:
    """A rendered showcase: radiance image (H, W, nC) [per channel unit of the medium], the medium, and
    the path tracer used."""

    image: np.ndarray
    medium: object
    tracer: object
    spectra: object = None

    def xyz(self) -> np.ndarray:
        """The image as absolute XYZ (H, W, 3): the channels themselves in "xyz" mode; spectral channels are
        integrated against the CIE 1931 CMFs with the medium's bin edges (``tables.channel_axis`` are the bin
        centres; edges are taken half-way between them)."""
        t = self.medium.tables
        if t.channel_kind == "xyz":
            return self.image

        c = np.asarray(t.channel_axis)
        mid = 0.5 * (c[1:] + c[:-1])
        edges = np.concatenate([[c[0] - (mid[0] - c[0])], mid, [c[-1] + (c[-1] - mid[-1])]])
        return spectral_to_XYZ(self.image, edges)


@dataclass(frozen=True, eq=False)
class ShowcaseScene:
    """A ready-to-render scene: a flame volume, meshes, a camera and the light-transport options.

    Attributes
    ----------
    name : str
    volume : Volume
    camera : PinholeCamera
    meshes : tuple of Mesh
    spp : int
        Samples per pixel.
    refraction_exaggerate : float or None
        Factor on n - 1 (None: straight rays).
    light_samples, bounces : int
        Next-event samples per hit and indirect bounces.
    guide : bool
        Learn a direction guide for the BSDF rays in a pre-pass (:func:`~flamespec.render.guiding.train_guide`)
        before rendering.
    quasi_random : bool
        Light strata and cosine directions of the first hit from rotated Halton sequences over the passes
        (:mod:`flamespec.render.qmc`).
    patches : int
        Sample bright surface patches at bounce origins of depth < ``patches`` (0: off; 1: the surfaces the camera
        sees; :mod:`flamespec.render.patch_lights`, a pre-pass estimates their light).
    indirect_light_samples : int or None
        Light samples at bounce points (None: ``light_samples``).
    step_fraction : float
        Camera-ray march step (fraction of the smallest voxel edge).
    description : str
    """

    name: str
    volume: object
    camera: PinholeCamera
    meshes: tuple = ()
    spp: int = 4
    refraction_exaggerate: float | None = None
    light_samples: int = 4
    bounces: int = 1
    step_fraction: float = DEFAULT_STEP_FRACTION
    description: str = ""
    extra: dict = field(default_factory=dict)
    guide: bool = False
    quasi_random: bool = True
    patches: int = 0
    indirect_light_samples: int | None = None

    def tracer(self, medium, *, backend: str = DEFAULT_BACKEND):
        """The :class:`~flamespec.render.pathtrace.PathTracer` of this scene for a given medium."""
        t = medium.tables
        scene = Scene(self.meshes, medium.n_channels, channel_kind=t.channel_kind, channel_axis=t.channel_axis)
        refr = None
        if self.refraction_exaggerate is not None:
            n = refractive_index_grid(self.volume, exaggerate=self.refraction_exaggerate)
            refr = refractive_field(n, medium.grid)
        return PathTracer(medium, scene, refraction=refr, light_samples=self.light_samples, bounces=self.bounces,
                          step_fraction=self.step_fraction, backend=backend, quasi_random=self.quasi_random,
                          indirect_light_samples=self.indirect_light_samples)

    def guided(self, tracer, *, seed: int = 0):
        """``tracer`` with its pre-pass data: the BSDF-ray guide learned for this scene's camera (when ``guide``) and
        the bright-patch distribution (when ``patches``); unchanged when both are off."""
        if self.guide:
            tracer = replace(tracer, guide=train_guide(tracer, self.camera, seed=seed))
        if self.patches and tracer.bounces > 0:
            tracer = replace(tracer, patch_lights=build_patch_lights(tracer, seed=seed, depth=self.patches))
        return tracer

    def render(self, options: RenderOptions = RenderOptions(mode="xyz"), *, medium: Medium | None = None,
               threads: int | None = None, progress: bool = True) -> ShowcaseResult:
        """Path-trace the scene with ``options`` (mode, bins, back end, seed, pixel filter): ``spp`` stratified
        samples per pixel distributed by the pixel filter, the surfaces lit by NEE + MIS (:mod:`~flamespec.render.nee`).

        The medium is built from the scene's volume (:func:`~flamespec.render.assemble.build_medium`) unless one is
        given (e.g. a toy medium in a test); its spectra are then ``None``.
        """
        spectra = None
        if medium is None:
            medium, spectra = build_medium(self.volume, options.mode, options.spectral)
        pt = self.guided(self.tracer(medium, backend=options.march.backend), seed=options.march.seed)
        offsets = pixel_sample_offsets(self.spp, self.camera.width * self.camera.height,
                                       np.random.default_rng([int(options.march.seed), 0x5EED]), options.pixel_filter)
        img = pt.render(self.camera, spp=self.spp, seed=options.march.seed, threads=threads, progress=progress,
                        pixel_offsets=offsets)
        return ShowcaseResult(img, medium, pt, spectra)


def _candle(resolution):
    return EXAMPLES["candle"](resolution)


def stick_behind_flame(resolution: int = 48, width: int = 160, height: int = 200, spp: int = 4,
                       exaggerate: float = 30.0) -> ShowcaseScene:
    """A wooden stick (6 mm diameter, textured) 3 cm behind a candle flame, lit by it, seen through it.

    The hot plume bends the camera rays; ``exaggerate`` multiplies n - 1 so the warp is visible at this scale,
    as in the paper's Fig. 1 (right).  Meshes lie outside the flame's box (required with refraction).
    """
    vol = _candle(resolution)
    hi = np.asarray(vol.bounds_max)
    y_stick = hi[1] + 0.03
    stick = cylinder_mesh(0.003, 0.16, sections=24, albedo=(0.45, 0.28, 0.13), texture=wood_texture(),
                          matrix=transform_matrix(translate=(0.0, y_stick, 0.045), rotate_deg=(0.0, 15.0, 0.0)),
                          name="stick")
    cam = PinholeCamera(position=(0.0, -0.30, 0.045), look_at=(0.0, 0.0, 0.045), up=(0, 0, 1), fov_y_deg=24.0,
                        width=width, height=height)
    # 32 light samples: the stick's lit pixels are few and camera rays dominate a pass (2 % in ~5 passes, not ~54)
    return ShowcaseScene("stick_behind_flame", vol, cam, (stick,), spp=spp, refraction_exaggerate=exaggerate,
                         light_samples=32, bounces=0,
                         description="a wooden stick behind a candle flame, warped by the hot air (refraction "
                                     f"x{exaggerate:g}; Pegoraro & Parker 2006, Fig. 1 right)")


def brick_wall_behind_flame(resolution: int = 48, width: int = 200, height: int = 160, spp: int = 4,
                            exaggerate: float = 30.0) -> ShowcaseScene:
    """A brick wall (procedural texture) 2 cm behind a candle flame; the plume's refraction ripples the
    mortar lines (Pegoraro & Parker 2006, Fig. 2; ``exaggerate`` multiplies n - 1)."""
    vol = _candle(resolution)
    hi = np.asarray(vol.bounds_max)
    y_wall = hi[1] + 0.02
    W, H = 0.3, 0.22
    wall = quad_mesh([-W / 2, y_wall, -0.03], [W, 0, 0], [0, 0, H], texture=brick_texture(512, 512, rows=10,
                     bricks_per_row=5), uv_repeat=(1.0, 1.0), name="brick wall")
    floor = quad_mesh([-W / 2, y_wall, -0.0005], [W, 0, 0], [0, -0.3, 0], albedo=0.3, name="table")
    # the table (z just below the flame's box) faces up: edge order gives normal +z
    floor = Mesh(floor.vertices, floor.faces[:, ::-1], 0.3, floor.uv, None, None, None, "table")
    cam = PinholeCamera(position=(0.0, -0.28, 0.05), look_at=(0.0, 0.0, 0.045), up=(0, 0, 1), fov_y_deg=30.0,
                        width=width, height=height)
    # bright patches (the table under the candle) sampled at the first bounce, 1 light sample at bounce points:
    # 640x480, 60 s: 10.8 % -> 5.8 %, CPU s for 2 % 1870 -> 730 (results/showcase.md run 6)
    return ShowcaseScene("brick_wall_behind_flame", vol, cam, (wall, floor), spp=spp,
                         refraction_exaggerate=exaggerate, light_samples=4, bounces=1, patches=1,
                         indirect_light_samples=1,
                         description="a brick wall behind a candle flame seen through the hot plume (refraction "
                                     f"x{exaggerate:g}; Pegoraro & Parker 2006, Fig. 2)")


def pool_fire_floor(resolution: int = 48, width: int = 200, height: int = 150, spp: int = 4) -> ShowcaseScene:
    """A 0.3 m heptane pool fire on a tiled floor; the fire is the only light (Pegoraro & Parker 2006, Fig. 1
    middle).  No refraction; one indirect bounce."""
    vol = EXAMPLES["pool-fire"](resolution)
    floor = quad_mesh([-4.0, -4.0, 0.0], [8.0, 0, 0], [0, 8.0, 0], texture=checker_texture(16, 512,
                      a=(0.55, 0.52, 0.48), b=(0.2, 0.2, 0.2)), name="floor")
    back = quad_mesh([-4.0, 2.5, 0.0], [8.0, 0, 0], [0, 0, 4.0], albedo=(0.5, 0.5, 0.5), name="back wall")
    cam = PinholeCamera(position=(0.0, -3.6, 1.3), look_at=(0.0, 0.0, 0.7), up=(0, 0, 1), fov_y_deg=45.0,
                        width=width, height=height)
    # guide off: at 640x480 (2 x 5 passes) it measured worse (41 % vs 31 % in 180 s), though better at 160x120 and
    # 320x240 (noise per pass 1.0 -> 0.7); bench_showcase, results/showcase.md run 4
    # bright patches (the floor around the fire) sampled at the first bounce, 1 light sample at bounce points:
    # 640x480, 60 s: 38 % -> 18 %, per-pass noise 1.21 -> 0.47, CPU s for 2 % 35000 -> 7100 (run 6)
    return ShowcaseScene("pool_fire_floor", vol, cam, (floor, back), spp=spp, refraction_exaggerate=None,
                         light_samples=4, bounces=1, guide=False, patches=1, indirect_light_samples=1,
                         description="a 0.3 m n-heptane pool fire lighting a floor and a wall, the only light "
                                     "(Pegoraro & Parker 2006, Fig. 1 middle)")


def pool_fire_room(resolution: int = 48, width: int = 200, height: int = 150, spp: int = 4) -> ShowcaseScene:
    """The 0.3 m heptane pool fire in a closed 5 m x 5 m x 3 m room (walls and ceiling albedo 0.6, tiled floor), the
    fire the only light, two indirect bounces (after Pegoraro & Parker 2006, Fig. 1 left: a fully path-traced room
    lit only by the flame; theirs burns methane)."""
    vol = EXAMPLES["pool-fire"](resolution)
    room = box_mesh([5.0, 5.0, 3.0], albedo=(0.6, 0.58, 0.55), matrix=transform_matrix(translate=(0.0, 0.0, 1.5)),
                    name="room")
    floor = quad_mesh([-2.5, -2.5, 0.002], [5.0, 0, 0], [0, 5.0, 0], texture=checker_texture(10, 512,
                      a=(0.55, 0.52, 0.48), b=(0.2, 0.2, 0.2)), name="floor")
    cam = PinholeCamera(position=(0.4, -2.3, 1.5), look_at=(0.0, 0.0, 0.8), up=(0, 0, 1), fov_y_deg=60.0,
                        width=width, height=height)
    # bright patches sampled at the first two bounce origins, 1 light sample at bounce points: 640x480, 60 s:
    # per-pass noise 0.87 -> 0.37, CPU s for 2 % 27900 -> 10100 (run 6, 2-4 passes only)
    return ShowcaseScene("pool_fire_room", vol, cam, (room, floor), spp=spp, refraction_exaggerate=None,
                         light_samples=4, bounces=2, guide=False, patches=2, indirect_light_samples=1,
                         description="a 0.3 m n-heptane pool fire lighting a closed room, the only light, two "
                                     "bounces (after Pegoraro & Parker 2006, Fig. 1 left)")


#: name -> scene function (``flamespec render --example NAME``).
SHOWCASES = {
    "stick-behind-flame": stick_behind_flame,
    "brick-wall-behind-flame": brick_wall_behind_flame,
    "pool-fire-floor": pool_fire_floor,
    "pool-fire-room": pool_fire_room,
}
