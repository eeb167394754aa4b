"""Interruptible kernels: the numba marchers run in chunks of rays with a Ctrl-C check between chunks, and the
chunking changes nothing (each ray is marched alone: bit-identical results)."""

import os
import signal
import threading

import numpy as np
import pytest

pytest.importorskip("numba")

from random_medium import random_medium  # noqa: E402

from flamespec.transport import march_numba as nbm  # noqa: E402
from flamespec.transport.interrupt import deferred_interrupt  # noqa: E402
from flamespec.transport.refractive import march_refractive, refractive_field  # noqa: E402




def _rays(n=300, seed=1):
    rng = np.random.default_rng(seed)
    o = np.column_stack([rng.uniform(-0.08, 0.08, n), rng.uniform(-0.08, 0.08, n), np.full(n, -0.3)])
    d = rng.normal(size=(n, 3)) * 0.2 + [0.0, 0.0, 1.0]
    return o, d / np.linalg.norm(d, axis=1, keepdims=True)


def _all_marchers(nC):
    med = random_medium(nC).with_majorant(2)
    o, d = _rays()
    u = np.random.default_rng(3).random(o.shape[0])
    field = refractive_field(1.0 + 3e-4 * np.random.default_rng(4).random(med.grid.shape), med.grid)
    return [nbm.march_numba(med, o, d, offsets=u, return_transmittance=True, return_skipped=True),
            nbm.march_interval_numba(med, o, d, 0.05, 0.4, ds=0.01, offsets=u, sigma_s=2.0,
                                     weight=med.weights[0]),
            march_refractive(med, field, o, d, offsets=u, backend="numba")]


@pytest.mark.parametrize("nC", [3, 12])
def test_chunked_march_is_bit_identical(monkeypatch, nC):
    """Straight (skipping, termination), interval with scattering extinction and bent rays: chunks of 7 rays
    give exactly the results of one kernel call over all rays."""
    monkeypatch.setattr(nbm, "chunk_rays", lambda n_channels: 10 ** 9)
    whole = _all_marchers(nC)
    monkeypatch.setattr(nbm, "chunk_rays", lambda n_channels: 7)
    chunked = _all_marchers(nC)
    for a, b in zip(whole, chunked):
        for x, y in zip(a, b):
            assert np.array_equal(x, y)


def test_chunk_sizes_are_whole_blocks_and_shrink_with_channels():
    sizes = [nbm.chunk_rays(n) for n in (1, 3, 80, 292, 100000)]
    assert all(s % nbm.RAY_BLOCK == 0 and s >= nbm.RAY_BLOCK for s in sizes)
    assert sizes == sorted(sizes, reverse=True)


def test_ctrl_c_during_a_march_is_a_keyboard_interrupt(monkeypatch):
    """A SIGINT arriving while kernels run ends the march with KeyboardInterrupt (not SystemError) at the next
    chunk boundary, and Python's own SIGINT handler is back afterwards."""
    previous = signal.getsignal(signal.SIGINT)
    if previous not in (signal.default_int_handler, signal.SIG_IGN):
        pytest.skip("SIGINT handler replaced by the test runner")
    # a runner started in the background (`cmd &`) inherits SIGINT ignored: Python's own handler for this test
    signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        _interrupt_a_march(monkeypatch)
    finally:
        signal.signal(signal.SIGINT, previous)


def _interrupt_a_march(monkeypatch):
    med = random_medium(12, shape=(24, 24, 24))
    o, d = _rays(4000)
    nbm.march_numba(med, o[:4], d[:4])  # load the kernel
    monkeypatch.setattr(nbm, "chunk_rays", lambda n_channels: 32)
    timer = threading.Timer(0.02, os.kill, (os.getpid(), signal.SIGINT))
    calls = []
    real = nbm.walk_kernel

    def counting(*args, **kw):
        k = real(*args, **kw)

        def run(*a):
            calls.append(1)
            return k(*a)
        return run

    monkeypatch.setattr(nbm, "walk_kernel", counting)
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            for _ in range(200):  # several marches of 125 chunks each; the signal comes during the first
                nbm.march_numba(med, o, d, skip_empty=False, t_min_transmittance=0.0)
    finally:
        timer.cancel()
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler
    assert len(calls) < 200 * 125


def test_deferred_interrupt_outside_the_main_thread_changes_nothing():
    seen = []

    def worker():
        with deferred_interrupt() as stop:
            seen.append(stop._previous is None)
            stop.check()

    t = threading.Thread(target=worker)
    t.start()
    t.join()
    assert seen == [True]
