"""What a render is asked to do: one options type per concern, each checked once, in its constructor.

* :class:`VolumeSpec` -- where the volume comes from (a built-in flame and its resolution, or a file);
* :class:`CameraSpec` -- the camera (position, aim, field of view, image size);
* :class:`RenderOptions` -- mode, spectra (:class:`~flamespec.optics.tables.SpectralOptions`), march
  (:class:`~flamespec.transport.options.MarchOptions`), path tracing;
* :class:`DisplayOptions` -- the Naka-Rushton adaptation of the displayed image;
* :class:`Budget` and :func:`check_budget` -- the memory and time a render will need, estimated before anything
  is allocated, refused with the estimate and the flag that raises the limit.

The scene file (:mod:`flamespec.render.scene`), the CLI flags (``flamespec render``) and Python callers all build
these same types, so a value has the same rules wherever it comes from; every default is written once, here or in
the lower layer's options type it comes from.  A bad value raises :class:`~flamespec.errors.OptionError` naming the
field; the scene reader and the CLI re-word it with the table and key, or the flag.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, fields

from flamespec import units
from flamespec.errors import OptionError, ValidationError
from flamespec.optics.tables import WAVELENGTH_LIMITS, SpectralOptions
from flamespec.render.camera import camera_frame
from flamespec.render.example_resolution import example_resolution
from flamespec.transport.options import DEFAULT_CHORD_SAMPLES, MarchOptions
from flamespec.validate import (
    require_bool,
    require_choice,
    require_int,
    require_number,
    require_vec3,
)

__all__ = ["VolumeSpec", "CameraSpec", "RenderOptions", "DisplayOptions", "Budget", "Estimate", "estimate_render",
           "check_budget", "RESOLUTION_RANGE", "IMAGE_SIZE_RANGE", "MODES", "ADAPTATIONS", "RESPONSES", "GAMUTS",
           "PIXEL_FILTERS"]

#: Cells along the longest axis of a built-in flame: 2 (the smallest grid with a gradient) to 4096.  What a
#: machine can hold is checked separately, from the memory estimate (:func:`check_budget`).
RESOLUTION_RANGE = (2, 4096)
#: Image width and height [pixels].
IMAGE_SIZE_RANGE = (1, 16384)
#: Render modes: fully spectral, or the paper's fast mode (absorption and emission projected on XYZ, P&P §3.6).
MODES = ("spectral", "xyz")
#: Display adaptations, responses and gamut mappings (see :func:`flamespec.render.display.display_xyz`).
ADAPTATIONS = ("flame", "scene", "luminance", "mean")
RESPONSES = ("luminance", "cone")
GAMUTS = ("hue", "clip")
VISIONS = ("photopic", "mesopic")
#: Pixel filters (:mod:`flamespec.render.pixel_filter`): box (the pixel's area, default), or pbrt-v4's Gaussian
#: and a Blackman-Harris window, both 1.5 pixels in radius.
PIXEL_FILTERS = ("box", "gaussian", "blackman-harris")

_SPECTRAL = SpectralOptions()
_MARCH = MarchOptions()


@dataclass(frozen=True)
class VolumeSpec:
    """Where the volume comes from: a built-in flame (``example``, with ``resolution``) or a ``file``.

    ``resolution`` None takes the example's default (:func:`flamespec.render.example_resolution.example_resolution`:
    128 for the pool fires, 64 for the laminar flames), chosen from each flame's measured grid error."""

    example: str | None = None
    file: str | None = None
    resolution: int | None = None

    def __post_init__(self):
        if (self.example is None) == (self.file is None):
            raise ValidationError("give exactly one of a built-in flame (example) or a volume file")
        res = example_resolution(self.example) if self.resolution is None else self.resolution
        object.__setattr__(self, "resolution", require_int("resolution", res, *RESOLUTION_RANGE,
                                                           what="an integer number of cells along the longest axis"))


@dataclass(frozen=True)
class CameraSpec:
    """A pinhole camera; ``position`` and ``look_at`` [m] both given, or both None (framed on the volume)."""

    position: tuple[float, float, float] | None = None
    look_at: tuple[float, float, float] | None = None
    up: tuple[float, float, float] = (0.0, 0.0, 1.0)
    fov_deg: float = 30.0
    width: int = 256
    height: int = 256

    def __post_init__(self):
        for name in ("position", "look_at"):
            v = getattr(self, name)
            if v is not None:
                object.__setattr__(self, name, require_vec3(name, v, "three numbers [x, y, z] in metres"))
        if (self.position is None) != (self.look_at is None):
            raise ValidationError("[camera] give both position_m and look_at_m, or neither (automatic framing)")
        object.__setattr__(self, "up", require_vec3("up", self.up, "three numbers, the up direction"))
        if self.position is not None:           # the view must define a frame: checked before any work
            camera_frame(self.position, self.look_at, self.up)
        object.__setattr__(self, "fov_deg", require_number("fov_deg", self.fov_deg, 0.0, 180.0, lo_open=True,
                                                           hi_open=True, what="a vertical field of view in degrees"))
        for name in ("width", "height"):
            object.__setattr__(self, name, require_int(name, getattr(self, name), *IMAGE_SIZE_RANGE,
                                                       what="an integer number of pixels"))


@dataclass(frozen=True)
class RenderOptions:
    """How the image is computed.  Flat fields (the scene file's ``[render]`` keys), checked by building the lower
    layers' option types once: :attr:`spectral` (:class:`SpectralOptions`) and :attr:`march` (:class:`MarchOptions`).

    Attributes
    ----------
    mode : "spectral" or "xyz"
    bins : display spectral bins over ``wavelength_range_nm``
    wavelength_range_nm : (min, max) vacuum wavelength [nm] (converted to m once, in :attr:`spectral`)
    step_fraction, backend, seed : the march (see :class:`MarchOptions`)
    cull_epsilon : relative line-culling bound, 0 = keep every line
    background_radiance : constant spectral radiance behind the volume [W m^-2 sr^-1 nm^-1]
    refraction, refraction_exaggerate : bend rays through the hot air's index field, with ``n - 1`` scaled
    refraction_chord_samples : RTE samples per velocity-Verlet chord of a bent ray (1: one force lookup per sample;
        the default's image error is <= 2e-5 relative L2 against 1, benchmarks/results/refraction_chords.md)
    scattering_coefficient_per_m, scattering_g : single scattering (Henyey-Greenstein), 0 = off
    spp : samples per pixel, stratified over the pixel filter's support (every renderer)
    bounces : indirect bounces of the path tracer (scenes with meshes)
    pixel_filter : "box" (the pixel's area, default), "gaussian" or "blackman-harris"
    """

    mode: str = "spectral"
    bins: int = _SPECTRAL.bins
    wavelength_range_nm: tuple[float, float] = tuple(float(units.m_to_nm(x)) for x in _SPECTRAL.wavelength_range)
    step_fraction: float = _MARCH.step_fraction
    backend: str = _MARCH.backend
    seed: int = _MARCH.seed
    cull_epsilon: float = _SPECTRAL.cull_epsilon
    background_radiance: float = 0.0
    refraction: bool = False
    refraction_exaggerate: float = 1.0
    refraction_chord_samples: int = DEFAULT_CHORD_SAMPLES
    scattering_coefficient_per_m: float = 0.0
    scattering_g: float = 0.0
    spp: int = 1
    bounces: int = 1
    pixel_filter: str = "box"

    def __post_init__(self):
        require_choice("mode", self.mode, MODES)
        rng = self.wavelength_range_nm
        try:
            lo_nm, hi_nm = (float(x) for x in rng)
        except (TypeError, ValueError):
            raise OptionError("wavelength_range_nm", rng, "[min, max] in nm") from None
        object.__setattr__(self, "wavelength_range_nm", (lo_nm, hi_nm))
        if self.cull_epsilon is None:
            object.__setattr__(self, "cull_epsilon", 0.0)
        try:
            spectral = SpectralOptions(bins=self.bins, wavelength_range=(float(units.nm_to_m(lo_nm)), float(units.nm_to_m(hi_nm))),
                                       cull_epsilon=self.cull_epsilon)
        except OptionError as exc:
            if exc.field != "wavelength_range":
                raise
            lo, hi = (float(units.m_to_nm(x)) for x in WAVELENGTH_LIMITS)
            raise OptionError("wavelength_range_nm", rng, f"[min, max] in nm with {lo:g} <= min < max <= {hi:g}") \
                from None
        object.__setattr__(self, "_spectral", spectral)
        object.__setattr__(self, "_march", MarchOptions(step_fraction=self.step_fraction, backend=self.backend,
                                                        seed=self.seed))
        require_number("background_radiance", self.background_radiance, 0.0, None,
                       what="a spectral radiance in W m^-2 sr^-1 nm^-1")
        require_bool("refraction", self.refraction)
        require_number("refraction_exaggerate", self.refraction_exaggerate, 0.0, 1e4, lo_open=True,
                       what="a factor on (n - 1), 1 = physical")
        require_int("refraction_chord_samples", self.refraction_chord_samples, 1, 64,
                    what="samples per Verlet chord of a bent ray")
        require_number("scattering_coefficient_per_m", self.scattering_coefficient_per_m, 0.0, None,
                       what="a scattering coefficient in m^-1 (0 = no scattering)")
        require_number("scattering_g", self.scattering_g, -1.0, 1.0, lo_open=True, hi_open=True,
                       what="a Henyey-Greenstein asymmetry")
        require_int("spp", self.spp, 1, 4096, what="samples per pixel")
        require_int("bounces", self.bounces, 0, 8, what="indirect bounces")
        require_choice("pixel_filter", self.pixel_filter, PIXEL_FILTERS)

    @property
    def spectral(self) -> SpectralOptions:
        """The spectral options (SI: wavelengths in m; ``cull_epsilon`` 0 is None there)."""
        return self._spectral

    @property
    def march(self) -> MarchOptions:
        """The march options."""
        return self._march

    @property
    def background_radiance_si(self) -> float:
        """``background_radiance`` in W m^-2 sr^-1 m^-1."""
        return float(units.per_nm_to_per_m(self.background_radiance))

    @property
    def needs_path_tracer(self) -> bool:
        """Whether rays bend or scatter (straight rays through the volume are enough otherwise)."""
        return self.refraction or self.scattering_coefficient_per_m > 0


@dataclass(frozen=True)
class DisplayOptions:
    """How the displayed image is made from absolute XYZ (:func:`flamespec.render.display.display_xyz`).

    Attributes
    ----------
    adaptation : "flame" (default), "scene", "luminance" or "mean"
        The viewer's adaptation luminance: the mean luminance of the flame's own (emitting) pixels; the
        log-average luminance of the visible pixels (a room lit by the flame: the eye adapts to the scene, the
        flame itself may saturate); the image's mean luminance; or the paper's per-cone mean LMS (P&P §4).
    adaptation_luminance_cd_m2 : float or None
        A stated, absolute adaptation luminance [cd m^-2] used instead (e.g. 0.01 night, 1e4 daylight).
    response : "luminance", "cone" or None
        Naka-Rushton (P&P eq. 13) of each pixel's luminance, shown at its own hue; or per cone, as in the paper.
        None (default): "cone" with the paper's "mean" adaptation, else "luminance".
    gamut : "hue" (default) or "clip"
        Out-of-gamut colours moved towards the white point at constant CIELAB hue; or each channel clipped.
    exponent : Naka-Rushton exponent n (1 in P&P).
    dark_adapted_luminance_cd_m2 : the lowest adaptation luminance, the eye's dark-adapted state [cd m^-2]
        (default 1e-6, the absolute threshold of rod vision): flames far below it are shown dark.
    flame_fraction : pixels with at least this fraction of the peak luminance are the flame ("flame" adaptation).
    vision : "photopic" (default: colour kept at any adaptation) or "mesopic" (colour fades with the adaptation
        luminance through the CIE mesopic range 0.005-5 cd/m^2: grey at the scotopic end).
    """

    adaptation: str = "flame"
    adaptation_luminance_cd_m2: float | None = None
    response: str | None = None
    gamut: str = "hue"
    exponent: float = 1.0
    dark_adapted_luminance_cd_m2: float = 1e-6
    flame_fraction: float = 0.01
    vision: str = "photopic"

    def __post_init__(self):
        require_choice("adaptation", self.adaptation, ADAPTATIONS)
        require_choice("vision", self.vision, VISIONS)
        if self.adaptation_luminance_cd_m2 is not None:
            require_number("adaptation_luminance_cd_m2", self.adaptation_luminance_cd_m2, 0.0, None, lo_open=True,
                           what="a positive luminance in cd/m^2")
        if self.response is not None:
            require_choice("response", self.response, RESPONSES)
        require_choice("gamut", self.gamut, GAMUTS)
        require_number("exponent", self.exponent, 0.0, 10.0, lo_open=True, what="a Naka-Rushton exponent in (0, 10]")
        require_number("dark_adapted_luminance_cd_m2", self.dark_adapted_luminance_cd_m2, 0.0, None,
                       what="a luminance in cd/m^2 (>= 0)")
        require_number("flame_fraction", self.flame_fraction, 0.0, 1.0, lo_open=True,
                       what="a fraction of the peak luminance in (0, 1]")

    @property
    def response_mode(self) -> str:
        """The response used: ``response``, or when None "cone" with the paper's "mean" adaptation, else
        "luminance" (resolved here, not stored, so ``replace(opts, adaptation=...)`` re-resolves it)."""
        if self.response is not None:
            return self.response
        return "cone" if self.adaptation == "mean" else "luminance"


# ----------------------------------------------------------------------------------------------------------
# what a render will cost, before it is allocated
# ----------------------------------------------------------------------------------------------------------
def _available_memory() -> int:
    """Physical memory of this machine [bytes] (POSIX sysconf; 8 GiB where it cannot be read)."""
    try:
        return int(os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES"))
    except (ValueError, OSError, AttributeError):
        return 8 << 30


#: Channel-steps per second of the numba straight marcher on one core of the reference machine (measured:
#: pool fire 512^2 / 174x174x256, 80 spectral bins + refinement, 6.6 s on 2 cores, docs/benchmarks.md); the numpy
#: reference is ~30x slower.  Only the order of magnitude matters: the estimate guards against hours, not seconds.
_CHANNEL_STEPS_PER_S = {"numba": 1.0e9, "numpy": 3.0e7}


@dataclass(frozen=True)
class Budget:
    """Limits a render must fit: memory [bytes] (default: 3/4 of this machine's) and estimated time [s]."""

    max_memory_bytes: float = 0.75 * _available_memory()
    max_seconds: float = 3600.0

    def __post_init__(self):
        require_number("max_memory_bytes", self.max_memory_bytes, 0.0, None, lo_open=True)
        require_number("max_seconds", self.max_seconds, 0.0, None, lo_open=True)


@dataclass(frozen=True)
class Estimate:
    """Memory [bytes] and time [s] a render is expected to need, with what dominates."""

    memory_bytes: float
    seconds: float
    cells: int
    channels: int
    rays: int


def estimate_render(cells: int, width: int, height: int, options: RenderOptions, *, n_absorbers: int = 4,
                    channels: int | None = None, longest_axis: int | None = None) -> Estimate:
    """Memory and time of a render, from the grid size, the image size [pixels] and the options (no allocation).

    Memory: the volume's fields and the medium's packed copy ((6 + 3 n_absorbers) float64 per cell), the tables
    (2 x n_absorbers x 1024 temperatures x channels) and the image buffers (rays x (6 + 3 channels) float64).
    Time: rays x steps per ray x channels x samples per pixel at :data:`_CHANNEL_STEPS_PER_S`.  ``channels``
    defaults to the display bins (spectral; refinement adds some) or 3 (xyz).
    """
    nC = int(channels) if channels is not None else (3 if options.mode == "xyz" else options.bins)
    rays = int(width) * int(height) * options.spp
    n_axis = longest_axis if longest_axis is not None else round(cells ** (1.0 / 3.0))
    steps = 1.8 * n_axis / options.step_fraction          # a diagonal-ish chord through the box
    memory = 8.0 * (cells * (6 + 3 * n_absorbers) + 2 * n_absorbers * 1024 * nC + rays * (6 + 3 * nC))
    rate = _CHANNEL_STEPS_PER_S["numpy" if options.backend == "numpy" else "numba"]
    seconds = rays * steps * max(nC, 1) / rate
    return Estimate(memory, seconds, int(cells), nC, rays)


def check_budget(estimate: Estimate, budget: Budget = Budget()) -> Estimate:
    """``estimate`` if it fits ``budget``; else :class:`~flamespec.errors.ValidationError` with the estimate and
    the CLI flag that raises the limit (``--max-memory-gib``, ``--max-minutes``)."""
    gib = 1024.0 ** 3
    if estimate.memory_bytes > budget.max_memory_bytes:
        raise ValidationError(
            f"this render needs about {estimate.memory_bytes / gib:.3g} GiB ({estimate.cells:.3g} grid cells, "
            f"{estimate.channels} channels, {estimate.rays} rays), over the limit of "
            f"{budget.max_memory_bytes / gib:.3g} GiB: lower the resolution, the image size or the bins, "
            f"or raise the limit with --max-memory-gib")
    if estimate.seconds > budget.max_seconds:
        raise ValidationError(
            f"this render would take about {estimate.seconds / 60:.3g} min ({estimate.rays} rays x "
            f"{estimate.channels} channels), over the limit of {budget.max_seconds / 60:.3g} min: lower the "
            f"resolution, the image size, the bins or the samples per pixel, or raise the limit with --max-minutes")
    return estimate


def field_names(cls) -> tuple[str, ...]:
    """The option names of an options type (the keys its scene-file table accepts)."""
    return tuple(f.name for f in fields(cls))
