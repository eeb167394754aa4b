"""The kernel factory: numba kernels compiled from the very function objects the numpy reference calls.

There is one copy of each formula (:mod:`~flamespec.transport.rte`, :mod:`~flamespec.transport.interp`,
:mod:`~flamespec.transport.grid`, :mod:`~flamespec.transport.verlet`, :mod:`~flamespec.transport.majorant`) and
one copy of the traversal (:mod:`~flamespec.transport.walk_numba`).  :class:`Factory` ``njit``-compiles a
function after re-pointing the globals it calls:

* every plain Python function it calls is compiled the same way, recursively, looked up in its home module at
  build time (so an edit of a formula -- or a test's monkeypatch -- reaches every kernel built afterwards);
* a :class:`Spec` names a function compiled with its own flags and extra bindings (e.g. the vectorised channel
  loop's :func:`~flamespec.transport.rte.segment_update` with ``exp_neg`` bound to
  :func:`~flamespec.transport.fastexp.exp_neg_fast`);
* ``rebind`` maps global names to other functions: it is how one walk source becomes the straight, interval
  and bent kernels (the stepper and the per-segment operation are bound by name).

Functions without a :class:`Spec` are compiled ``inline="always"`` (inlined in numba IR into their caller,
so they take the caller's fastmath flags): the generated code is that of hand-inlined formulas.
``cache=True`` builds cache on disk under a name that carries a hash of the sources of the transport modules, so
editing any formula recompiles (numba's own cache would not see an edit of a callee in another file).
"""

from __future__ import annotations

import hashlib
import sys
import types
from pathlib import Path

from numba import njit
from numba.core.registry import CPUDispatcher

__all__ = ["Factory", "Spec", "default_factory", "SOURCE_TAG"]

_HERE = Path(__file__).resolve().parent
#: The modules whose text decides the compiled kernels (their hash is part of every cached kernel's name).
_SOURCES = ("rte.py", "interp.py", "grid.py", "verlet.py", "majorant.py", "fastexp.py", "walk_numba.py",
            "walk_batch.py", "walk_bent.py", "kernels.py")
SOURCE_TAG = hashlib.sha1(b"".join((_HERE / f).read_bytes() for f in _SOURCES)).hexdigest()[:10]


class Spec:
    """A function to be compiled with its own numba options and extra global bindings.

    Calling a Spec from Python calls the function itself (so kernel pieces stay runnable without numba).
    """

    def __init__(self, fn, rebind=None, **options):
        self.fn = fn
        self.rebind = dict(rebind or {})
        self.options = options

    def __call__(self, *args):
        return self.fn(*args)


def _scalar_select(c, a, b):
    """``a if c else b``: the kernels' binding of :func:`flamespec.transport.grid._select` (numpy.where)."""
    if c:
        return a
    return b


#: Bindings every build starts from: scalar replacements of array-only helpers.
DEFAULT_REBIND = {"_select": _scalar_select}


def _options_text(options: dict) -> tuple:
    """Numba options as text that is the same in every process: a set (numba's ``fastmath={"arcp", ...}``) is
    written sorted, since the order of a set of strings changes with the interpreter's hash seed (so the cached
    kernel's name, and whether a later process finds it, would change from run to run)."""
    def text(value):
        if isinstance(value, (set, frozenset)):
            return "{" + ", ".join(sorted(map(repr, value))) + "}"
        return repr(value)
    return tuple(sorted(f"({k!r}, {text(v)})" for k, v in options.items()))


def _describe(v) -> str:
    """A description of a binding that is the same in every process (names the cached kernels)."""
    if isinstance(v, Spec):
        return f"Spec({_describe(v.fn)}, {sorted((k, _describe(x)) for k, x in v.rebind.items())}, " \
               f"{list(_options_text(v.options))})"
    return f"{getattr(v, '__module__', '')}.{getattr(v, '__qualname__', type(v).__name__)}"


def _home(fn):
    """The function object currently bound to ``fn``'s name in its home module (``fn`` when not found)."""
    mod = sys.modules.get(getattr(fn, "__module__", None) or "")
    cur = getattr(mod, fn.__name__, None) if mod is not None else None
    return cur if isinstance(cur, types.FunctionType) else fn


class Factory:
    """Builds (and memoises) numba versions of shared Python functions; see the module docstring.

    Parameters
    ----------
    cache : bool
        Cache the compiled kernels on disk (numba's cache; the names carry :data:`SOURCE_TAG`).  A factory built
        to test perturbed formulas must use ``cache=False``.
    """

    def __init__(self, cache: bool = True):
        self.cache = bool(cache)
        self._memo = {}
        self._count = 0

    def jit(self, fn, rebind=None, **options):
        """The numba dispatcher of ``fn`` (a function or :class:`Spec`) with its callees compiled alike."""
        bind = dict(DEFAULT_REBIND)
        bind.update(rebind or {})
        return self._compile(fn, bind, options)

    def _resolve(self, value, bind):
        if isinstance(value, Spec):
            sub = dict(bind)
            sub.update(value.rebind)
            return self._compile(value.fn, sub, value.options)
        if isinstance(value, types.FunctionType):
            return self._compile(value, bind, {})
        return value

    def _compile(self, fn, bind, options):
        if isinstance(fn, Spec):
            sub = dict(bind)
            sub.update(fn.rebind)
            return self._compile(fn.fn, sub, {**fn.options, **options})
        if isinstance(fn, CPUDispatcher):
            return fn
        fn = _home(fn)
        opts = {"inline": "always", "fastmath": False} if not options else dict(options)
        key = (fn, tuple(sorted((k, id(v)) for k, v in bind.items())), _options_text(opts))
        hit = self._memo.get(key)
        if hit is not None:
            return hit
        g = dict(fn.__globals__)
        for name in fn.__code__.co_names:
            if name in bind:
                g[name] = self._resolve(bind[name], bind)
            elif name in g:
                g[name] = self._resolve(g[name], bind)
        self._count += 1
        clone = types.FunctionType(fn.__code__, g, fn.__name__, fn.__defaults__, fn.__closure__)
        variant = hashlib.sha1(repr((sorted((k, _describe(v)) for k, v in bind.items()), key[2])).encode()
                               ).hexdigest()[:8]
        clone.__qualname__ = f"{fn.__qualname__}__{variant}_{SOURCE_TAG}"
        clone.__module__ = fn.__module__
        clone.__doc__ = fn.__doc__
        disp = njit(cache=self.cache, **opts)(clone)
        self._memo[key] = disp
        return disp


_DEFAULT = None


def default_factory() -> Factory:
    """The process-wide factory of the kernels in use (cached on disk)."""
    global _DEFAULT
    if _DEFAULT is None:
        _DEFAULT = Factory(cache=True)
    return _DEFAULT
