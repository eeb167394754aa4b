"""``flamespec compile``: compile (or load) every numba kernel a render uses, ahead of time.

A fresh install compiles its numba kernels on first use: the README's na-flame render from an empty cache spends
~15 s of its ~18.5 s compiling on an idle 2-core machine (the line deposition ~4 s, the march ~10 s; 2026-12-15),
and a path-traced render compiles more.  Numba caches them on disk, so later processes load them in about a
second.  This command moves that wait out of the first render, and runs the jobs in parallel processes
(``--jobs``).  Each job is a tiny render through the real pipeline, so what it compiles are exactly the
specialisations a render calls:

* ``xyz``: a tiny na-flame in XYZ mode (the straight XYZ march, the Saha split, the line deposition);
* ``spectral``: the same flame, spectral (the straight channel march);
* ``path``: the stick-behind-flame showcase, tiny (the path tracer: interval marches, triangles, light pdfs);
* ``bent-xyz``, ``bent-spectral``, ``interval-spectral``, ``transmittance-spectral``: the march variants none of those renders calls (:data:`MARCH_ONLY`, by
  :func:`flamespec.transport.compile_kernels.compile_all`): bent rays, the spectral path tracer's interval marches.
"""

from __future__ import annotations

import os
import time
from concurrent.futures import ProcessPoolExecutor
from multiprocessing import get_context

from flamespec.cli._common import print_json, print_table
from flamespec.errors import ValidationError
from flamespec.render.camera import auto_camera
from flamespec.render.flames import EXAMPLES
from flamespec.render.options import RenderOptions
from flamespec.render.pipeline import render_showcase, render_volume
from flamespec.transport.compile_kernels import compile_all


def _tiny_render(mode: str) -> None:
    vol = EXAMPLES["na-flame"](12)
    render_volume(vol, auto_camera(vol, 8, 8), RenderOptions(mode=mode, bins=10), progress=False)


def _tiny_path_trace() -> None:
    render_showcase("stick-behind-flame", RenderOptions(mode="xyz", spp=1), resolution=12, width=8, height=8,
                    progress=False)


#: The march variants no tiny render above compiles (bent rays; the spectral path tracer's interval marches), by
#: job name.
MARCH_ONLY = {"bent-spectral": "bent (spectral)", "interval-spectral": "interval (spectral)",
              "bent-xyz": "bent (xyz)", "transmittance-spectral": "interval, transmittance (spectral)"}

_RUN = {"path": _tiny_path_trace, "spectral": lambda: _tiny_render("spectral"), "xyz": lambda: _tiny_render("xyz"),
        **{job: (lambda v=v: compile_all(log=lambda *a: None, only=(v,))) for job, v in MARCH_ONLY.items()}}
#: The jobs, the longest first (measured from an empty cache, 2026-12-15), for the process pool.
JOBS = tuple(_RUN)


def run_job(name: str) -> tuple[str, float]:
    """Run one job (in this process); returns its name and wall seconds."""
    t = time.perf_counter()
    _RUN[name]()
    return name, time.perf_counter() - t


def register(sub) -> None:
    p = sub.add_parser(
        "compile", help="compile the numba kernels ahead of time (once per install)",
        description="Compile (or load from numba's cache) every numba kernel a render uses, by tiny renders in "
                    "parallel processes, so the first real render does not wait for them.",
        epilog="examples:  flamespec compile\n           flamespec compile --jobs 1 --only xyz spectral",
        formatter_class=__import__("argparse").RawDescriptionHelpFormatter)
    p.add_argument("--jobs", type=int, default=None, metavar="N",
                   help="processes at once (default: the CPU count, at most the number of jobs; 1: in this process)")
    p.add_argument("--only", nargs="+", choices=JOBS, metavar="JOB", help=f"run only these jobs ({', '.join(JOBS)})")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run)


def run(args) -> int:
    names = [j for j in JOBS if args.only is None or j in args.only]
    jobs = args.jobs if args.jobs is not None else min(os.cpu_count() or 1, len(names))
    if jobs < 1:
        raise ValidationError(f"--jobs must be >= 1, got {jobs}")
    t0 = time.perf_counter()
    if jobs == 1:
        done = [run_job(n) for n in names]
    else:
        # fresh interpreters (spawn): each compiles into numba's disk cache; this process only waits
        with ProcessPoolExecutor(min(jobs, len(names)), mp_context=get_context("spawn")) as pool:
            done = list(pool.map(run_job, names))
    total = time.perf_counter() - t0
    if args.json:
        print_json({"jobs": dict(done), "processes": min(jobs, len(names)), "wall_s": total})
    else:
        print_table(["job", "seconds"], done, ["s", ".1f"])
        print(f"kernels ready in {total:.1f} s ({min(jobs, len(names))} processes; cached for later runs)")
    return 0
