"""Built-in flames: physically grounded :class:`~flamespec.render.volume.Volume` scenes with no external data.

* :func:`laminar_diffusion_flame` - a candle-sized laminar CH4/air jet diffusion flame: the mixture-fraction
  field of a laminar round jet (Schlichting's similarity solution, as in Turns ch. 9) mapped through a
  Cantera/GRI-Mech 3.0 counterflow flamelet shipped as ``data/flamelet_ch4_air.npz``.
* :func:`pool_fire` - a sooty turbulent pool fire: McCaffrey (1979) mean centre-line temperatures,
  Heskestad plume widths, seeded multiplicative fractal turbulence.
* :func:`seeded_flame` - the laminar flame with a metal salt carried by the fuel stream, split among atoms, ions
  and molecules by the flame equilibrium (:mod:`flamespec.render.seeding`).

Coordinates: z is up (the last array axis); the burner / pool is centred on x = y = 0 at z = 0.
``resolution`` is the number of cells along the longest box axis (the laminar flames: cells per 1.5 flame lengths,
so their 2.5 L_f box has 5/3 as many, :func:`~flamespec.render.laminar_flames.laminar_grid_cells`); the other axes
get the same spacing (rounded), so voxels are near-cubic (:func:`flamespec.render.volume.near_cubic_grid`).  The
crosswind fires (P&P Fig. 4) are built in :mod:`~flamespec.render.crosswind`.  See ``docs/flames.md`` for every
model and its source.

The laminar flames are built in :mod:`~flamespec.render.laminar_flames`, the pool fire and its correlations in
:mod:`~flamespec.render.pool_fires`; their public names are importable from here.  This module holds the
registry of named examples (:data:`EXAMPLES`).
"""

from __future__ import annotations

from typing import Callable

from flamespec.render.crosswind import bonfire_crosswind, crosswind_fire, heptane_pool_fire
from flamespec.render.example_resolution import DEFAULT_RESOLUTION
from flamespec.render.laminar_flames import (
    SEED_METALS,
    FlameletTable,
    flamelet_table_path,
    laminar_diffusion_flame,
    laminar_jet_mixture_fraction,
    laminar_jet_parameters,
    load_flamelet_table,
    seeded_flame,
)
from flamespec.render.pool_fires import (
    babrauskas_pool_heat_release_rate,
    fractal_noise,
    heskestad_flame_height,
    heskestad_plume_half_width,
    mccaffrey_centreline_temperature_rise,
    pool_fire,
)
from flamespec.render.seeding import DEFAULT_SALTS
from flamespec.render.volume import Volume

__all__ = [
    "FlameletTable", "load_flamelet_table", "flamelet_table_path",
    "laminar_jet_mixture_fraction", "laminar_jet_parameters", "mccaffrey_centreline_temperature_rise",
    "heskestad_flame_height", "heskestad_plume_half_width", "babrauskas_pool_heat_release_rate",
    "fractal_noise", "laminar_diffusion_flame", "pool_fire", "seeded_flame", "EXAMPLES", "list_examples",
    "crosswind_fire",
    "SEED_METALS",
]


# ---------------------------------------------------------------------------------------------- registry
EXAMPLES: dict[str, Callable[..., Volume]] = {
    "candle": laminar_diffusion_flame,
    # one flame at every resolution: the turbulence synthesised on the resolution-64 grid (the example's flame
    # before its default grid became 128) and sampled by its trigonometric interpolant, so refining the grid
    # converges to this flame (grid error against 256: 37 % at 64, 11 % at 128; docs/benchmarks.md §2)
    "pool-fire": lambda resolution=DEFAULT_RESOLUTION["pool-fire"], **kw: pool_fire(
        resolution, **{"noise_resolution": 64, **kw}),
    "heptane-pool-fire": heptane_pool_fire,
    "bonfire-crosswind": bonfire_crosswind,
    **{f"{m.lower()}-flame": (lambda resolution=64, _m=m, **kw: seeded_flame(_m, resolution, **kw))
       for m in SEED_METALS},
}

_DESCRIPTIONS = {
    "candle": "candle-sized laminar CH4/air jet flame: Cantera GRI-3.0 flamelet + laminar-jet Z field, prescribed soot",
    "pool-fire": "0.3 m n-heptane pool fire: McCaffrey plume temperatures, fractal turbulence, soot fv ~ 3e-6",
    "heptane-pool-fire": "P&P Fig. 4: 1 m n-heptane pool fire (~2.4 MW) in a 1 m/s breeze, tilted 25 deg (AGA "
                         "correlation), plume bent by Briggs' 2/3 law",
    "bonfire-crosswind": "P&P Fig. 4: 1 m wood bonfire (~340 kW, prescribed fuel) in a 3 m/s crosswind, tilted 64 deg "
                         "(AGA correlation), plume bent by Briggs' 2/3 law",
    **{f"{m.lower()}-flame": f"laminar CH4/air flame seeded with {DEFAULT_SALTS[m]} through the fuel (peak 1e18 "
                             f"{m} m^-3; atoms, ions and molecules by the flame equilibrium), no soot"
       for m in SEED_METALS},
}


def list_examples() -> dict[str, str]:
    """Names of the built-in flames with a one-line description each."""
    return {name: _DESCRIPTIONS[name] for name in EXAMPLES}
