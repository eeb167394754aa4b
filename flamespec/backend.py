"""The one backend policy of flamespec: "auto" | "numba" | "numpy", the same default everywhere.

Every routine with two implementations (the ray marchers, line-profile deposition, triangle intersection) takes
``backend=`` and resolves it here: "numpy" is the reference (the oracle), "numba" the compiled kernels built from
the same formulas, "auto" picks numba when it can be imported.
"""

from __future__ import annotations

import types

from flamespec.errors import ValidationError

__all__ = ["BACKENDS", "DEFAULT_BACKEND", "check_backend", "numba_available", "resolve_backend", "with_globals",
           "compiled_or_cached"]

#: The back ends: "numpy" (the reference), "numba" (the fast kernels), "auto" (numba when importable).
BACKENDS = ("auto", "numpy", "numba")
#: The one default back end.
DEFAULT_BACKEND = "auto"


def check_backend(backend: str) -> str:
    """``backend`` if it is one of :data:`BACKENDS`, else :class:`~flamespec.errors.ValidationError`."""
    if backend not in BACKENDS:
        raise ValidationError(f"backend must be one of {BACKENDS}, got {backend!r}")
    return backend


def numba_available() -> bool:
    """Whether numba can be imported (kernels are compiled, or loaded from the cache, on first use)."""
    try:
        import numba  # noqa: F401  (optional at run time: the numpy reference works without it)
    except ImportError:
        return False
    return True


def resolve_backend(backend: str) -> str:
    """The back end that runs, "numpy" or "numba": "auto" is numba when importable."""
    check_backend(backend)
    if backend == "auto":
        return "numba" if numba_available() else "numpy"
    return backend


def with_globals(fn: types.FunctionType, bindings: dict) -> types.FunctionType:
    """``fn`` (a module-level function) with the same code, name and file, its global names ``bindings`` re-pointed
    (e.g. to the compiled versions of the functions it calls), for ``numba.njit(cache=True)``.

    This is how a kernel built at run time stays cacheable.  Numba finds a cached kernel by its file, qualified
    name and line, and accepts it when the key matches, which includes the pickled contents of the function's
    closure cells; a compiled callee pickles with a per-process id, so a kernel *defined inside a function* that
    calls a dispatcher of that function's scope got a new key in every process and was compiled again by each
    (measured: the path tracer's triangle and light-pdf kernels, 2026-12-15).  A clone of a module-level function
    has no closure, so its key is the same in every process.
    """
    g = dict(fn.__globals__)
    g.update(bindings)
    clone = types.FunctionType(fn.__code__, g, fn.__name__, fn.__defaults__, fn.__closure__)
    clone.__qualname__ = fn.__qualname__
    clone.__module__ = fn.__module__
    clone.__doc__ = fn.__doc__
    return clone


def compiled_or_cached(dispatcher) -> bool:
    """Whether a numba dispatcher is compiled in this process or has entries in numba's disk cache for its current
    source (then its first call loads it instead of compiling).  A heuristic for the "compiling kernels, once"
    notices: it reads numba's cache index, not the exact argument types; True when numba's internals do not
    allow the check (say nothing rather than fail a render)."""
    if dispatcher.signatures:
        return True
    try:
        return bool(dispatcher._cache._cache_file._load_index())
    except Exception:  # noqa: BLE001 -- numba internals changed
        return True
