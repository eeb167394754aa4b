"""Compile (or load) every march kernel ahead of time: ``python -m flamespec.transport.compile_kernels``
(``flamespec compile`` compiles these and the line-table and path-tracer kernels, in parallel processes).

A fresh install compiles the ray-marching kernels on first use (6-10 s each on an idle 2-core machine, longer when
the machine is busy); numba then caches them on disk (``cache=True`` on every kernel; the cache names carry a hash
of the kernel sources, :data:`flamespec.transport.kernels.SOURCE_TAG`), so later processes load them in about a
second.  Running this once after installing moves that wait out of the first render: it marches a few rays
through a tiny medium with every kernel variant a render uses (straight rays in XYZ and spectral mode, in
parallel; the serial interval marcher of shadow and scattering rays; bent rays).  A walk's kernel serves both
its serial and its parallel runs (the parallel ones run it in threads, :func:`flamespec.transport.march_numba.run_walk`),
so marching 4 rays compiles what a render of many rays calls.
"""

from __future__ import annotations

import time

import numpy as np

from flamespec.transport.grid import GridSpec
from flamespec.transport.march_numba import march_interval_numba, march_numba
from flamespec.transport.medium import Medium, MediumTables
from flamespec.transport.refractive import march_refractive, refractive_field

__all__ = ["VARIANTS", "compile_all"]


def _tiny_medium(n_channels: int) -> Medium:
    g = GridSpec((-0.01, -0.01, 0.0), (0.01, 0.01, 0.02), (3, 3, 3))
    Tg = np.array([300.0, 1000.0, 3000.0])
    ones = np.ones((1, 3, n_channels))
    return Medium(g, np.full(g.shape, 1000.0), np.full((1, *g.shape), 1e-6), MediumTables(Tg, ones, ones, ("a",)))


#: The variants :func:`compile_all` compiles, by name.
VARIANTS = tuple(f"{step} ({mode})" for mode in ("xyz", "spectral")
                 for step in ("straight", "interval", "interval, transmittance", "bent"))


def compile_all(log=print, only=None) -> dict:
    """Compile or load each kernel variant (those of :data:`VARIANTS` named in ``only``, default all); returns the
    seconds each took (``log`` reports them)."""
    o = np.array([[0.0, 0.0, -0.05]] * 4)
    d = np.array([[0.0, 0.0, 1.0]] * 4)
    seconds = {}
    for n_channels, mode in ((3, "xyz"), (12, "spectral")):
        med = _tiny_medium(n_channels).with_majorant(2)
        steps = {"straight": lambda: march_numba(med, o, d),
                 "interval": lambda: march_interval_numba(med, o, d, ds=0.005, sigma_s=1.0, parallel=False),
                 "interval, transmittance": lambda: march_interval_numba(med, o, d, ds=0.005, emission=False,
                                                                         parallel=False),
                 "bent": lambda: march_refractive(med, refractive_field(np.full(med.grid.shape, 1.0003), med.grid),
                                                  o, d, backend="numba")}
        for name, run in steps.items():
            if only is not None and f"{name} ({mode})" not in only:
                continue
            t = time.perf_counter()
            run()
            seconds[f"{name} ({mode})"] = time.perf_counter() - t
            log(f"  {name} rays, {mode}: {seconds[f'{name} ({mode})']:.1f} s")
    return seconds


if __name__ == "__main__":
    t0 = time.perf_counter()
    print("flamespec: compiling (or loading) the numba kernels ...")
    compile_all()
    print(f"flamespec: kernels ready in {time.perf_counter() - t0:.1f} s (cached for later runs)")
