"""How rays are marched: the one options type of the transport layer, and the one backend policy.

Every marcher (straight, interval/shadow, scattering, bent) takes its defaults from here; the scene file, the CLI
flags and the Python API build the same :class:`MarchOptions`, validated once in its constructor.
"""

from __future__ import annotations

from dataclasses import dataclass

from flamespec.backend import (
    BACKENDS,
    DEFAULT_BACKEND,
    check_backend,
    numba_available,
    resolve_backend,
)
from flamespec.validate import require_bool, require_choice, require_int, require_number

__all__ = ["BACKENDS", "DEFAULT_BACKEND", "DEFAULT_STEP_FRACTION", "STEP_FRACTION_RANGE", "DEFAULT_CHORD_SAMPLES",
           "MarchOptions",
           "check_backend", "numba_available", "resolve_backend"]

#: March step as a fraction of the smallest voxel edge (P&P §5 march the grid at about half a voxel).
DEFAULT_STEP_FRACTION = 0.5
#: Samples per velocity-Verlet chord of the bent march (:func:`flamespec.transport.refractive.march_refractive`;
#: 1: one chord, one force lookup per sample).  Chosen from benchmarks/results/refraction_chords.md (candle and pool
#: fire at 64, 128^2 rays): image error <= 2e-5 relative L2 against 1 (the default step's own step-size error is
#: 2.6e-2), exit directions within 6e-5 rad; the march x1.45 faster than with 1.
DEFAULT_CHORD_SAMPLES = 4
#: Accepted step fractions: below 1e-3 a 256^3 grid needs > 5e5 steps per ray; above 4 a step skips 4 voxels.
STEP_FRACTION_RANGE = (1e-3, 4.0)


@dataclass(frozen=True)
class MarchOptions:
    """How rays are marched through a medium.

    Attributes
    ----------
    step_fraction : float
        Step length as a fraction of the smallest voxel edge, in :data:`STEP_FRACTION_RANGE`.
    backend : {"auto", "numpy", "numba"}
    jitter : bool
        Randomise each ray's first step (stratified offsets) against banding.
    seed : int
        Seed of the jitter offsets (and pixel jitter).
    t_min_transmittance : float or None
        Early termination once every channel's transmittance is below this (0 <= t < 1); None = the back
        end's default (the numba kernels 1e-6, with :func:`flamespec.transport.march_numba.termination_error_bound`).
    """

    step_fraction: float = DEFAULT_STEP_FRACTION
    backend: str = DEFAULT_BACKEND
    jitter: bool = True
    seed: int = 0
    t_min_transmittance: float | None = None

    def __post_init__(self):
        lo, hi = STEP_FRACTION_RANGE
        object.__setattr__(self, "step_fraction",
                           require_number("step_fraction", self.step_fraction, lo, hi,
                                          what="a march step as a fraction of a voxel"))
        require_choice("backend", self.backend, BACKENDS)
        require_bool("jitter", self.jitter)
        require_int("seed", self.seed, 0, None, what="a non-negative integer")
        if self.t_min_transmittance is not None:
            require_number("t_min_transmittance", self.t_min_transmittance, 0.0, 1.0, hi_open=True)
