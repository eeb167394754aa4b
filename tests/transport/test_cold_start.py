"""Cold start: a render that must first compile the numba kernels says so before the march, and the kernels can be
compiled ahead of time (python -m flamespec.transport.compile_kernels)."""

import os
import subprocess
import sys

import numpy as np
import pytest

pytest.importorskip("numba")

from flamespec.render import pipeline  # noqa: E402
from flamespec.render.flames import pool_fire  # noqa: E402
from flamespec.render.options import RenderOptions  # noqa: E402
from flamespec.transport import march, march_numba, walk_numba  # noqa: E402
from flamespec.transport.compile_kernels import compile_all  # noqa: E402


def test_kernels_are_ready_after_compile_all():
    seconds = compile_all(log=lambda *a: None)
    assert len(seconds) == 8 and all(np.isfinite(list(seconds.values())))
    assert march_numba.kernels_ready(3) and march_numba.kernels_ready(12)
    # the bent kernels a render calls are among them (one kernel serves serial and parallel walks)
    assert walk_numba.walk_kernel("bent", "xyz", False).signatures
    assert walk_numba.walk_kernel("bent", "channels", False).signatures
    assert not march.kernels_need_compiling(3) and not march.kernels_need_compiling(3, backend="numpy")


@pytest.mark.parametrize("ready", [True, False])
def test_render_says_when_it_compiles_kernels(monkeypatch, ready):
    monkeypatch.setattr(pipeline, "kernels_need_compiling", lambda n_channels, backend: not ready)
    monkeypatch.setattr(pipeline, "deposit_kernels_ready", lambda backend: True)
    vol = pool_fire(8)
    said = []
    pipeline.render_volume(vol, pipeline.auto_camera(vol, 4, 4), RenderOptions(mode="xyz", bins=10),
                           progress=False, log=said.append)
    assert any("compiling numba kernels, once" in s for s in said) == (not ready)


_NAMES = """
from flamespec.transport import walk_numba
from flamespec.transport.kernels import default_factory
for stepper, operation, batched in (("straight", "xyz", True), ("straight", "channels", True),
                                    ("straight", "channels", False), ("bent", "xyz", False)):
    walk_numba.walk_kernel(stepper, operation, True, batched=batched)
print("\\n".join(sorted(d.py_func.__qualname__ for d in default_factory()._memo.values())))
"""


def test_cached_kernel_names_do_not_depend_on_the_hash_seed():
    # numba finds a cached kernel by its name; a name that changed with PYTHONHASHSEED (the order of a set of
    # fastmath flags) made about every second process compile the march again (measured: the README's na-flame
    # render took 12.7 s instead of 3.1 s in such a process)
    names = set()
    for seed in ("0", "1", "2", "3", "4", "5"):
        out = subprocess.run([sys.executable, "-c", _NAMES], capture_output=True, text=True, check=True,
                             env={**os.environ, "PYTHONHASHSEED": seed}).stdout
        assert out.count("\n") > 10
        names.add(out)
    assert len(names) == 1


def test_render_says_it_compiles_before_the_line_tables(monkeypatch):
    # the line tables compile their deposition kernels first: the notice comes before them, once
    monkeypatch.setattr(pipeline, "kernels_need_compiling", lambda n_channels, backend: False)
    monkeypatch.setattr(pipeline, "deposit_kernels_ready", lambda backend: False)
    vol = pool_fire(8)
    said = []
    pipeline.render_volume(vol, pipeline.auto_camera(vol, 4, 4), RenderOptions(mode="xyz", bins=10),
                           progress=False, log=said.append)
    notices = [i for i, s in enumerate(said) if "compiling numba kernels, once" in s]
    tables = [i for i, s in enumerate(said) if s.startswith("preprocessing")]
    assert len(notices) == 1 and notices[0] < tables[0]


def test_deposit_kernels_ready_after_a_deposit():
    from flamespec.spectra.deposit import deposit, deposit_kernels_ready, deposit_per_line
    edges = np.linspace(1.0, 2.0, 11)
    S, w = np.ones((8, 1)), np.full((8, 1), 0.01)
    sigma = deposit(edges, [1.5], S, w, w, backend="numba")
    per = deposit_per_line(edges, [1.5], S, w, w, backend="numba")
    assert deposit_kernels_ready("numba") and deposit_kernels_ready("numpy")
    # nearly all of S inside the grid (a Voigt line of HWHM ~0.02 at the centre of a grid 1 wide), both kernels
    assert np.sum(sigma * np.diff(edges), axis=-1) == pytest.approx(np.ones(8), abs=0.03)
    assert np.array_equal(per.sigma(), sigma)
