"""Default grid resolution of each built-in flame, chosen from its measured grid error.

The built-in flames are analytic models sampled at voxel centres, so their grid error is measured against the
same flame on a finer grid (``benchmarks/bench_error_resolution.py``; docs/benchmarks.md §2, "Grid resolution and
interpolation model").  The grid error of the pool fires is the largest error of a default render
(relative L2 of the XYZ image against resolution 256: 37 % at 64, 22 % at 96, 11 % at 128), so the turbulent
fires default to 128 (the pool fire: 10.2 % there, mean flame-pixel CIEDE2000 1.9); the laminar flames
(resolution = cells per 1.5 flame lengths, in a 2.5 L_f box) are within 1.4-7 % at 64, except Li (9.9 %), Sr
(12 %), B (13 %, nearly black) and Ba (135 %: not converged, a bright spot at the flame base); the table in
docs/benchmarks.md (benchmarks/results/example_resolution.md) states each example's error at its default.
"""

from __future__ import annotations

__all__ = ["DEFAULT_RESOLUTION", "FALLBACK_RESOLUTION", "example_resolution"]

#: Resolution of a built-in flame (or a volume file, where it is unused) not listed below.
FALLBACK_RESOLUTION = 64

#: Default resolution of the built-in flames whose grid error at 64 is larger than the other errors of a render.
DEFAULT_RESOLUTION: dict[str, int] = {
    "pool-fire": 128,
    "heptane-pool-fire": 128,
    "bonfire-crosswind": 128,
}


def example_resolution(name: str | None) -> int:
    """The default grid resolution of the built-in flame ``name`` (cells along its defining axis)."""
    return DEFAULT_RESOLUTION.get(name, FALLBACK_RESOLUTION) if name is not None else FALLBACK_RESOLUTION
