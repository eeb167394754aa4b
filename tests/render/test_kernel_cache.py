"""The render layer's numba kernels are found in numba's disk cache by a later process (a kernel whose cache key
changed in every process was compiled again by each: flamespec.backend.with_globals)."""

import json
import os
import subprocess
import sys

import pytest

pytest.importorskip("numba")

_RUN = """
import json
import numpy as np
from flamespec.render import nee_pdf, triangles
from flamespec.transport.grid import GridSpec
o = np.array([[0.0, 0.0, -1.0], [0.1, 0.0, -1.0]])
d = np.array([[0.0, 0.0, 1.0], [0.0, 0.0, 1.0]])
v0 = np.array([[-1.0, -1.0, 0.0]])
t, tri, u, v = triangles.intersect_triangles(o, d, v0, np.array([[2.0, 0.0, 0.0]]), np.array([[0.0, 2.0, 0.0]]),
                                             backend="numba")
g = GridSpec((-0.5, -0.5, -0.5), (0.5, 0.5, 0.5), (4, 4, 4))
p = nee_pdf.direction_pdf(o, d, g, np.ones(g.shape), backend="numba")
stats = {name: [sum(k.stats.cache_hits.values()), sum(k.stats.cache_misses.values())]
         for name, k in (("triangles", triangles._get_numba_kernel()), ("direction_pdf", nee_pdf._numba_kernel()))}
print(json.dumps({"t": t.tolist(), "p": p.tolist(), "stats": stats}))
"""


def _run(cache_dir, seed):
    env = {**os.environ, "NUMBA_CACHE_DIR": str(cache_dir), "PYTHONHASHSEED": seed}
    out = subprocess.run([sys.executable, "-c", _RUN], capture_output=True, text=True, check=True, env=env)
    return json.loads(out.stdout.strip().splitlines()[-1])


def test_a_second_process_loads_the_render_kernels_from_the_cache(tmp_path):
    first = _run(tmp_path, "1")
    second = _run(tmp_path, "2")
    assert all(misses == 1 and hits == 0 for hits, misses in first["stats"].values())    # compiled once
    assert all(misses == 0 and hits == 1 for hits, misses in second["stats"].values())   # then loaded
    # the same numbers from the loaded kernels: the ray hits the z = 0 plane at t = 1; the pdf of a ray through
    # the unit box of density 1 from 1 m before it is int_{0.5}^{1.5} t^2 dt = (1.5^3 - 0.5^3) / 3
    assert first["t"] == second["t"] and first["t"][0] == pytest.approx(1.0, rel=1e-15)
    assert first["p"] == second["p"] and first["p"][0] == pytest.approx((1.5**3 - 0.5**3) / 3, rel=1e-12)
