"""The public ray-marching entry points: check the inputs, pick a back end, tile images.

``march`` decides; :mod:`flamespec.transport.march_numpy` (reference) and :mod:`flamespec.transport.march_numba`
(fast) compute, with the same scheme and the same formulas.
"""

from __future__ import annotations

import warnings

import numpy as np

from flamespec.backend import DEFAULT_BACKEND, resolve_backend
from flamespec.errors import ValidationError
from flamespec.transport.march_numpy import march_numpy
from flamespec.transport.medium import Medium
from flamespec.transport.options import BACKENDS, DEFAULT_STEP_FRACTION, check_backend

__all__ = ["march", "render_image", "numba_available", "kernels_need_compiling", "validate_rays", "check_backend", "BACKENDS"]

_UNIT_TOL = 1e-6
_warned_no_numba = False


def numba_available() -> bool:
    """Whether the numba back end can be imported (imports it, compiling or loading cached kernels)."""
    try:
        import flamespec.transport.march_numba  # noqa: F401
    except ImportError:
        return False
    return True


def kernels_need_compiling(n_channels: int, backend: str = DEFAULT_BACKEND) -> bool:
    """Whether a render of ``n_channels`` channels with ``backend`` will first compile the numba kernels (a fresh
    install, or kernel sources changed): the pipeline says so before its progress bar sits at 0 %."""
    if resolve_backend(backend) != "numba" or _numba_backend() is None:
        return False
    from flamespec.transport.march_numba import kernels_ready

    return not kernels_ready(n_channels)


def _numba_backend():
    """The numba march function, or None (with a one-time warning) when numba is unavailable."""
    global _warned_no_numba
    try:
        from flamespec.transport.march_numba import march_numba
    except ImportError as exc:
        if not _warned_no_numba:
            warnings.warn(f"numba is not available ({exc}); falling back to the numpy ray-marcher",
                          UserWarning, stacklevel=3)
            _warned_no_numba = True
        return None
    return march_numba


def validate_rays(origins, directions) -> tuple[np.ndarray, np.ndarray]:
    """Check ray arrays: shapes (N, 3), finite, unit directions (|1 - |d|| <= 1e-6).

    Returns the arrays as C-contiguous float64; raises :class:`~flamespec.errors.ValidationError`.
    """
    o = np.ascontiguousarray(origins, dtype=np.float64)
    d = np.ascontiguousarray(directions, dtype=np.float64)
    if o.ndim != 2 or o.shape[1] != 3:
        raise ValidationError(f"origins must have shape (N, 3), got {o.shape}")
    if d.shape != o.shape:
        raise ValidationError(f"directions must have the shape of origins {o.shape}, got {d.shape}")
    if not np.all(np.isfinite(o)):
        raise ValidationError("ray origins must be finite")
    if not np.all(np.isfinite(d)):
        raise ValidationError("ray directions must be finite")
    norm = np.sqrt(np.sum(d * d, axis=1))
    if d.shape[0] and np.max(np.abs(norm - 1.0)) > _UNIT_TOL:
        raise ValidationError(f"ray directions must be unit vectors (worst |d| = "
                              f"{norm[np.argmax(np.abs(norm - 1.0))]:.9g})")
    return o, d


def _validate_medium(medium) -> None:
    if not isinstance(medium, Medium):
        raise ValidationError(f"medium must be a flamespec.transport.medium.Medium, got {type(medium).__name__}")
    # Medium and MediumTables validate themselves on construction (finite, nonnegative tables and weights,
    # T range spanned); re-check the tables here in case arrays were swapped in by hand.
    t = medium.tables
    if np.any(t.kappa < 0) or np.any(t.emission < 0):
        raise ValidationError("medium tables must be nonnegative")


def march(medium: Medium, origins, directions, *, backend: str = DEFAULT_BACKEND,
          step_fraction: float = DEFAULT_STEP_FRACTION,
          jitter: bool = True, seed=0, offsets=None, background=None, t_min_transmittance=None,
          return_transmittance: bool = False, **backend_options):
    """Radiance along rays through a medium (front-to-back integration of P&P eq. 3, Pegoraro & Parker 2006).

    Parameters
    ----------
    medium : Medium
        Fields and tables.
    origins : array_like, shape (N, 3)
        Ray origins [m].
    directions : array_like, shape (N, 3)
        Unit ray directions.
    backend : {"auto", "numpy", "numba"}
        "auto" uses numba when importable, else numpy (warning once).
    step_fraction, jitter, seed, offsets, background, return_transmittance
        See :func:`flamespec.transport.march_numpy.march_numpy`.
    t_min_transmittance : float, optional
        Early-termination threshold; None = the back end's default (numpy 0, numba 1e-6).
    **backend_options
        Passed to the numba back end (``skip_empty``, ``skip_kappa_eps``, ``skip_emission_eps``,
        ``majorant_block``); ignored by numpy.

    Returns
    -------
    radiance : ndarray, shape (N, nC)
        [units of the tables' emission * m].
    transmittance : ndarray, shape (N, nC)
        When ``return_transmittance``.
    """
    check_backend(backend)
    _validate_medium(medium)
    o, d = validate_rays(origins, directions)
    common = dict(step_fraction=step_fraction, jitter=jitter, seed=seed, offsets=offsets,
                  background=background, return_transmittance=return_transmittance)
    if t_min_transmittance is not None:
        tm = float(t_min_transmittance)
        if not (np.isfinite(tm) and 0.0 <= tm < 1.0):
            raise ValidationError(f"t_min_transmittance must be in [0, 1), got {t_min_transmittance}")
        common["t_min_transmittance"] = tm
    fn = None
    if resolve_backend(backend) == "numba":
        fn = _numba_backend()
        if fn is not None:
            return fn(medium, o, d, **common, **backend_options)
    return march_numpy(medium, o, d, **common)


#: Default relative threshold of render_image's empty-space skipping (numba back end): blocks whose majorants are
#: below this fraction of the medium's largest absorption and emission coefficients are skipped.
SKIP_RELATIVE = 1e-9


def render_image(medium: Medium, camera, *, backend: str = DEFAULT_BACKEND, chunk_size: int = 16384,
                 progress: bool = True, jitter_pixels: bool = False, seed=0, skip_relative: float = SKIP_RELATIVE,
                 spp: int = 1, pixel_offsets=None, **march_options) -> np.ndarray:
    """Render an image (H, W, nC) of radiance through a camera: the mean of ``spp`` passes of one ray per pixel.

    The rays are marched in chunks of ``chunk_size`` (tqdm progress bar when ``progress``).  Jitter offsets
    of the march are drawn once per pass for the whole image from ``seed``, so the image does not depend on the
    chunk size.  Pass ``s`` shoots its rays through ``pixel_offsets[s]`` (sample positions in pixel units from each
    pixel's top-left corner, e.g. stratified and filter-distributed by
    :func:`flamespec.render.pixel_filter.pixel_sample_offsets`); without them a pass goes through the pixel
    centres, or through uniform random points in the pixels when ``jitter_pixels`` or ``spp > 1``.

    Parameters
    ----------
    medium : Medium
    camera : PinholeCamera or OrthographicCamera
        Anything with ``width``, ``height`` and ``generate_rays(jitter, rng)``.
    backend : {"auto", "numpy", "numba"}
    chunk_size : int
        Rays per chunk.
    progress : bool
        Show a tqdm progress bar.
    jitter_pixels : bool
        Jitter the ray positions within pixels (seeded by ``seed``).
    seed : int
        Seed for pixel jitter and march offsets.
    spp : int
        Passes (samples per pixel), >= 1.
    pixel_offsets : array_like (spp, H*W, 2), optional
        Sub-pixel sample positions of each pass.
    skip_relative : float
        Numba back end: skip majorant blocks whose absorption and emission bounds are below this fraction of the
        medium's largest (default :data:`SKIP_RELATIVE` = 1e-9; 0 skips only exactly empty blocks).  The
        change per ray and channel is at most ``S * skip_relative * (j_max + kappa_max * S_bound)`` (S the
        skipped length; :func:`flamespec.transport.march_numba.skip_error_bound`); measured on the 512^2 pool fire:
        1.8e-11 of the image maximum, march 2.08 -> 1.66 s.
    **march_options
        Passed to :func:`march` (``step_fraction``, ``jitter``, ``background``, ...); ``offsets`` is not
        accepted here.

    Returns
    -------
    ndarray, shape (H, W, nC)
        Radiance [units of the tables' emission * m].
    """
    if "offsets" in march_options or "return_transmittance" in march_options:
        raise ValidationError("render_image takes neither offsets nor return_transmittance")
    _validate_medium(medium)
    chunk_size = int(chunk_size)
    if chunk_size < 1:
        raise ValidationError(f"chunk_size must be >= 1, got {chunk_size}")
    spp = int(spp)
    if spp < 1:
        raise ValidationError(f"spp must be >= 1, got {spp}")
    n = int(camera.width) * int(camera.height)
    if pixel_offsets is not None:
        pixel_offsets = np.asarray(pixel_offsets, dtype=np.float64)
        if pixel_offsets.shape != (spp, n, 2):
            raise ValidationError(f"pixel_offsets must have shape (spp, H*W, 2) = ({spp}, {n}, 2), "
                                  f"got {pixel_offsets.shape}")
    rng = np.random.default_rng(seed)
    jitter = march_options.pop("jitter", True)
    check_backend(backend)
    fast = resolve_backend(backend) == "numba" and _numba_backend() is not None
    if fast and medium.majorant is None and march_options.get("skip_empty", True):
        medium = medium.with_majorant(int(march_options.get("majorant_block", 8)))
    if (medium.majorant is not None and skip_relative > 0 and fast
            and "skip_kappa_eps" not in march_options and "skip_emission_eps" not in march_options):
        # near-empty space (e.g. the Gaussian tails of prescribed soot in cold air) is skipped too; the change is
        # bounded by skip_error_bound: S * skip_relative * (max emission + max kappa * max source function)
        march_options["skip_kappa_eps"] = skip_relative * float(np.max(medium.majorant.kappa_max, initial=0.0))
        march_options["skip_emission_eps"] = skip_relative * float(np.max(medium.majorant.emission_max, initial=0.0))
    # one pass needs no accumulator: fresh memory is costly to touch (~2.5 ms of system time per MB on this VM;
    # a 512^2 x 80 image is 168 MB), so the passes are summed into a second array only when spp > 1
    out = np.empty((n, medium.n_channels))
    acc = np.zeros((n, medium.n_channels)) if spp > 1 else None
    bar = None
    if progress:
        from tqdm.auto import tqdm

        bar = tqdm(total=n * spp, unit="ray", desc="render", leave=False)
    try:
        for p in range(spp):
            if pixel_offsets is not None:
                o, d = camera.generate_rays(rng=rng, offsets=pixel_offsets[p])
            else:
                o, d = camera.generate_rays(jitter=jitter_pixels or spp > 1, rng=rng)
            offsets = rng.random(n) if jitter else np.zeros(n)
            for s in range(0, n, chunk_size):
                e = min(s + chunk_size, n)
                out[s:e] = march(medium, o[s:e], d[s:e], backend=backend, offsets=offsets[s:e], **march_options)
                if bar is not None:
                    bar.update(e - s)
            if acc is not None:
                acc += out
    finally:
        if bar is not None:
            bar.close()
    if acc is None:
        return out.reshape(camera.height, camera.width, medium.n_channels)
    acc /= spp
    return acc.reshape(camera.height, camera.width, medium.n_channels)
