"""Compiled (numba, cached, nogil rows in threads) back end of :func:`flamespec.spectra.deposit.deposit`.

Same algorithm as the numpy reference (:func:`flamespec.spectra.deposit._deposit_numpy`): tail masses q(|x|) at
the clipped bin edges of each line's window, bin masses from tail differences.  Every formula is one of
:data:`flamespec.spectra.lineshape.FORMULAS`, compiled here from the very same Python function objects
(:func:`compile_formulas`: the code object is reused, its calls to other formulas re-pointed to their compiled
versions, ``erfc`` to ``math.erfc`` and ``faddeeva_re`` to Weideman's approximation); this module writes loops,
indices and sums, no formula of its own (``tests/spectra/test_lineshape.py`` checks that).  The Voigt core is
integrated cumulatively between consecutive edges instead of from each edge out to x_R (pieces <= sigma, same
quadrature formula), so it agrees with the reference to ~1e-14.

Importing this module imports numba; :func:`~flamespec.spectra.deposit.deposit` imports it only when the numba
back end is asked for (numba is optional).

Numba caches each compiled function keyed on the source file that defines it, so the kernels here would not
notice an edit of :mod:`~flamespec.spectra.lineshape`: :func:`deposit_kernel` compares a fingerprint of that
file, compiled into the cached code, with the current one and flushes the caches when they differ.

References
----------
Weideman, J. A. C. (1994). Computation of the complex error function. SIAM J. Numer. Anal. 31, 1497-1518.
"""

from __future__ import annotations

import hashlib
import math
import types
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numba as nb
import numpy as np

from flamespec.backend import with_globals
from flamespec.spectra import lineshape as _ls

__all__ = ["compile_formulas", "build_kernel", "deposit_kernel", "faddeeva_re", "formula_fingerprint",
           "ordered_sum"]

#: lineshape globals that the compiled formulas take from numba's world instead of scipy's
_NUMBA_PRIMITIVES = {"erfc": math.erfc}


def compile_formulas(module=_ls, *, cache=False):
    """``numba.njit(inline="always")`` of every formula of ``module.FORMULAS`` (looked up by name on ``module``
    now, so a patched module compiles patched formulas), as a namespace; ``faddeeva_re`` is Weideman's."""
    names = [f.__name__ for f in module.FORMULAS]
    out = {}

    def build(name):
        if name in out:
            return out[name]
        fn = getattr(module, name)
        deps = dict(_NUMBA_PRIMITIVES)
        for used in fn.__code__.co_names:
            if used == "faddeeva_re":
                deps[used] = build("faddeeva_re_weideman")
            elif used in names and used != name:
                deps[used] = build(used)
        out[name] = nb.njit(cache=cache, fastmath=False, inline="always")(with_globals(fn, deps))
        return out[name]

    for name in names:
        build(name)
    out["faddeeva_re"] = out["faddeeva_re_weideman"]
    return types.SimpleNamespace(**out)


# --------------------------------------------------------------------------------------------- kernel bodies
# Plain functions, compiled by build_kernel with the formulas (and each other) bound as globals.

def _tail_outer(code, x, dg, gl, sig):
    """Tail mass at x >= 0 where no core integral is needed: every Gaussian/Lorentz, a Voigt outside its core."""
    if code == GAUSSIAN:  # noqa: F821
        return gaussian_tail_mass(x, dg)  # noqa: F821  (bound by build_kernel)
    if code == LORENTZ or is_pure_lorentz(sig, gl):  # noqa: F821
        return lorentz_tail_mass(x, gl)  # noqa: F821
    return voigt_tail_asymptotic(x, sig, gl)  # noqa: F821


def _voigt_int(a, b, sig, gam):
    """integral_a^b V dt, 0 <= a <= b, by core_pieces pieces of voigt_piece_integral."""
    if b <= a:
        return 0.0
    npc = int(core_pieces(a, b, sig))  # noqa: F821
    h = (b - a) / npc
    tot = 0.0
    for p in range(npc):
        tot += voigt_piece_integral(a, h, p, sig, gam)  # noqa: F821
    return tot


def _one_line(edges, x0, S, dg, gl, code, cut, acc, qbuf, obuf):
    """Deposit one line into acc (n,); returns the strength left outside."""
    n = edges.size - 1
    if is_delta(code, dg, gl):  # noqa: F821
        k = np.searchsorted(edges, x0, side="right") - 1
        if k >= 0 and k < n:
            acc[k] += S
            return 0.0
        return S
    W = half_window(code, dg, gl, cut)  # noqa: F821
    lo = max(x0 - W, edges[0])
    hi = min(x0 + W, edges[n])
    if not hi > lo:
        return S
    k0 = max(np.searchsorted(edges, lo, side="right") - 1, 0)
    k1 = min(np.searchsorted(edges, hi, side="left"), n)
    nbins = k1 - k0
    if nbins <= 0:
        return S
    # offsets of the clipped edges
    for j in range(nbins + 1):
        obuf[j] = edges[k0 + j] - x0
    obuf[0] = lo - x0
    obuf[nbins] = hi - x0
    sig = gaussian_sigma(dg)  # noqa: F821
    xr = voigt_core_radius(sig, gl) if code == VOIGT else 0.0  # noqa: F821
    for j in range(nbins + 1):
        if not abs(obuf[j]) < xr:
            qbuf[j] = _tail_outer(code, abs(obuf[j]), dg, gl, sig)
    if xr > 0.0:
        qr = voigt_tail_asymptotic(xr, sig, gl)  # noqa: F821
        # right side: 0 <= o < xr, walking inward from xr; left side: -xr < o < 0, the same in |o|
        cur = xr
        q = qr
        for j in range(nbins, -1, -1):
            o = obuf[j]
            if o >= 0.0 and o < xr:
                q += _voigt_int(o, cur, sig, gl)
                cur = o
                qbuf[j] = q
        cur = xr
        q = qr
        for j in range(nbins + 1):
            o = obuf[j]
            if o < 0.0 and -o < xr:
                q += _voigt_int(-o, cur, sig, gl)
                cur = -o
                qbuf[j] = q
    for j in range(nbins):
        acc[k0 + j] += S * bin_mass(obuf[j], obuf[j + 1], qbuf[j], qbuf[j + 1])  # noqa: F821
    return S * (mass_below(obuf[0], qbuf[0]) + mass_above(obuf[nbins], qbuf[nbins]))  # noqa: F821


def _rows_into(edges, centers, S, dg, gl, code, cut, b0, b1, l0, l1, acc, outside):
    """Lines l0..l1-1 of the rows b0..b1-1 deposited, line after line, into ``acc[b - b0]`` (one thread's share of
    :func:`build_kernel`'s sums)."""
    n = edges.size - 1
    qbuf = np.empty(n + 1)
    obuf = np.empty(n + 1)
    for b in range(b0, b1):
        for i in range(l0, l1):
            outside[b, i] = _one_line(edges, centers[i], S[b, i], dg[b, i], gl[b, i], code, cut,
                                      acc[b - b0], qbuf, obuf)


def _rows_per_line(edges, centers, S, dg, gl, code, cut, b0, b1, per, outside):
    """Each line's own S * bin mass of the rows b0..b1-1, ``per[b, i]``, as :func:`_rows_into` adds them
    (0.0 + v: the same numbers)."""
    n = edges.size - 1
    qbuf = np.empty(n + 1)
    obuf = np.empty(n + 1)
    for b in range(b0, b1):
        for i in range(S.shape[1]):
            outside[b, i] = _one_line(edges, centers[i], S[b, i], dg[b, i], gl[b, i], code, cut,
                                      per[b, i], qbuf, obuf)


def _in_threads(n_threads, work, n_items):
    """``work(lo, hi)`` on ``n_threads`` consecutive shares of ``range(n_items)``, each in its own thread (the
    kernels are ``nogil``); serial for one thread.  Threads instead of numba's ``prange``: a parfor kernel makes
    numba optimise its callees once more (cold compile of the per-line kernel 4.25 -> ~3 s, 2026-12-15)."""
    shares = [(k * n_items // n_threads, (k + 1) * n_items // n_threads) for k in range(n_threads)]
    shares = [sh for sh in shares if sh[1] > sh[0]]
    if len(shares) <= 1:
        for lo, hi in shares:
            work(lo, hi)
        return
    with ThreadPoolExecutor(len(shares)) as pool:
        for f in [pool.submit(work, lo, hi) for lo, hi in shares]:
            f.result()


@nb.njit(cache=True, fastmath=False)
def ordered_sum(per, sel):  # pragma: no cover - compiled (tested against deposit)
    """``sum_j per[:, sel[j], :]`` added in the order of ``sel``, one line at a time from 0.0: the sums the kernel
    forms when it deposits the lines ``sel`` in that order (one temperature per thread, B >= threads)."""
    B, L, n = per.shape
    acc = np.zeros((B, n))
    for b in range(B):
        for i in sel:
            for k in range(n):
                acc[b, k] += per[b, i, k]
    return acc


def _fingerprint():
    return _FINGERPRINT  # noqa: F821  (bound by build_kernel: the lineshape fingerprint at compile time)


def formula_fingerprint(module=_ls) -> float:
    """48 bits of the SHA-256 of the formulas' source file, as an (exact) float."""
    return float(int(hashlib.sha256(Path(module.__file__).read_bytes()).hexdigest()[:12], 16))


def _arr(a):
    # C-contiguous, aligned, writeable float64: one compiled signature (read-only inputs would compile another)
    return np.require(a, dtype=np.float64, requirements=["C", "A", "W"])


def build_kernel(module=_ls, *, cache=False, parallel=True):
    """The deposition kernel compiled from ``module``'s formulas: ``f(edges, centers, S, dg, gl, code, cut)``
    -> (sum S*mass per bin (B, n), outside (B, L)).  ``cache=True`` only for the unpatched module (numba's cache
    is keyed on this file, not on the formulas)."""
    F = compile_formulas(module, cache=cache)
    g = dict(vars(F), GAUSSIAN=module.GAUSSIAN, LORENTZ=module.LORENTZ, VOIGT=module.VOIGT,
             _FINGERPRINT=formula_fingerprint(module))
    jit = nb.njit(cache=cache, fastmath=False)
    g["_tail_outer"] = jit(with_globals(_tail_outer, g))
    g["_voigt_int"] = jit(with_globals(_voigt_int, g))
    g["_one_line"] = jit(with_globals(_one_line, g))
    rows = nb.njit(cache=cache, fastmath=False, nogil=True)(with_globals(_rows_into, g))
    rows_lines = nb.njit(cache=cache, fastmath=False, nogil=True)(with_globals(_rows_per_line, g))
    fp = jit(with_globals(_fingerprint, g))
    dispatchers = list(vars(F).values()) + [g["_tail_outer"], g["_voigt_int"], g["_one_line"], rows, rows_lines, fp]
    state = {"checked": not cache}

    def check_cache():
        if not state["checked"]:
            if fp() != g["_FINGERPRINT"]:   # stale cache: compiled from an older lineshape.py
                for d in dispatchers:
                    d.recompile()
            state["checked"] = True

    def threads():
        return int(nb.get_num_threads()) if parallel else 1

    def per_line(edges, centers, S, dg, gl, code, cut):
        """(each line's S * bin mass (B, L, n), outside (B, L)): :func:`ordered_sum` of its lines ``sel`` is
        the kernel's sum for those lines in that order, where B >= the number of threads."""
        check_cache()
        edges, centers, S, dg, gl = (_arr(a) for a in (edges, centers, S, dg, gl))
        B, L = S.shape
        per = np.zeros((B, L, edges.size - 1))
        outside = np.zeros((B, L))
        _in_threads(threads(), lambda b0, b1: rows_lines(edges, centers, S, dg, gl, int(code), float(cut), b0, b1,
                                                         per, outside), B)
        return per, outside

    def deposit_kernel(edges, centers, S, dg, gl, code, cut):
        """(sum S * bin mass per row (B, n), outside (B, L)): one row per thread, line after line from 0.0, with
        at least as many rows as threads; else each row's lines split between the threads, their private sums
        added in thread order."""
        check_cache()
        edges, centers, S, dg, gl = (_arr(a) for a in (edges, centers, S, dg, gl))
        code, cut = int(code), float(cut)
        B, L = S.shape
        n = edges.size - 1
        nt = threads()
        outside = np.zeros((B, L))
        acc = np.zeros((B, n))
        if B >= nt:
            _in_threads(nt, lambda b0, b1: rows(edges, centers, S, dg, gl, code, cut, b0, b1, 0, L, acc[b0:b1],
                                                outside), B)
            return acc, outside
        step = (L + nt - 1) // nt
        for b in range(B):
            priv = np.zeros((nt, n))

            def chunks(c0, c1, b=b, priv=priv):      # thread c: lines c*step .. into priv[c]
                for c in range(c0, c1):
                    rows(edges, centers, S, dg, gl, code, cut, b, b + 1, c * step, min(L, (c + 1) * step),
                         priv[c:c + 1], outside)

            _in_threads(nt, chunks, nt)
            for c in range(nt):
                acc[b] += priv[c]
        return acc, outside

    deposit_kernel.formulas = F
    deposit_kernel.per_line = per_line
    deposit_kernel.entry_points = (rows, rows_lines)     # (deposit, deposit_per_line)
    return deposit_kernel


#: The kernel of the package (cached on disk).
deposit_kernel = build_kernel(cache=True)
#: Re w(x + i y), Weideman (1994) N = 40: the kernel's Faddeeva function, compiled, callable from Python.
faddeeva_re = deposit_kernel.formulas.faddeeva_re_weideman
