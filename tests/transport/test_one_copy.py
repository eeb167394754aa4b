"""One copy of each formula for both back ends (issue "Step 6").

Two proofs:

* **perturbation** -- deliberately wrong formulas (phi series, linear interpolation, the Verlet kick, the segment
  midpoint, the slab test) is monkeypatched into its shared module; the numpy reference sees it, a fresh kernel
  factory compiles it into the numba kernels, and both back ends must change identically (agree with each
  other to 1e-9 while differing from the unperturbed result by > 1e-4).  A formula re-typed in a kernel (or in
  the numpy walk) would not see the edit and the back ends would disagree.
* **structure** -- the kernel bodies (:mod:`flamespec.transport.walk_numba`) and the numpy walk
  (:mod:`flamespec.transport.walk`, the bent stepper) hold no arithmetic of the physics themselves: no division,
  no power, no ``exp``/``sqrt``/``log`` call, no float constant other than 0 and 1 (the phi series' 1/2 ... 1/8,
  Verlet's 1/2 and the midpoint's 1/2 would all show); the wrapper modules compile no kernels of their own.
"""

import ast
import inspect
from pathlib import Path

import numpy as np
import pytest

from flamespec.transport import grid, interp, refractive, rte, verlet, walk
from flamespec.transport.grid import GridSpec, _select
from flamespec.transport.march_numpy import march_numpy
from flamespec.transport.medium import Medium, MediumTables
from flamespec.transport.refractive import march_refractive, refractive_field
from flamespec.transport.scatter import ScatteringSpec, march_interval

TRANSPORT = Path(grid.__file__).resolve().parent


# ----------------------------------------------------------------------------------------------------------
# perturbed formulas (numba-compilable; each visibly wrong)
# ----------------------------------------------------------------------------------------------------------
def _phi_series_wrong(x):
    return 1.0 - x / 2.5


def _lerp_wrong(a, b, f):
    return (1.0 - f) * a + f * b * 1.01


def _kick_wrong(P, D, h):
    return P + 0.6 * h * D


def _midpoint_wrong(a, b):
    return 0.45 * a + 0.55 * b


def _chord_fraction_wrong(j, m):
    return 0.9 * j / m


def _slab_wrong(o, d, lo, hi):
    zero = d == 0.0
    safe = _select(zero, 1.0, d)
    t_lo = (lo - o) / safe
    t_hi = (hi - o) / safe
    inside = (o >= lo) & (o <= hi)
    t_min = _select(zero, _select(inside, -np.inf, np.inf), np.minimum(t_lo, t_hi))
    t_max = _select(zero, _select(inside, np.inf, -np.inf), 0.9 * np.maximum(t_lo, t_hi))
    return t_min, t_max


PERTURBED = [(rte, "phi_series", _phi_series_wrong), (interp, "lerp", _lerp_wrong),
             (verlet, "verlet_kick", _kick_wrong), (rte, "segment_midpoint", _midpoint_wrong),
             (grid, "slab_axis", _slab_wrong), (verlet, "chord_fraction", _chord_fraction_wrong)]


def _medium(nC, seed=0):
    rng = np.random.default_rng(seed)
    g = GridSpec([-0.1, -0.1, 0.0], [0.1, 0.1, 0.2], (6, 5, 7))
    Tg = np.linspace(300.0, 2500.0, 12)
    tab = MediumTables(Tg, 8.0 * rng.random((2, 12, nC)), 5.0 * rng.random((2, 12, nC)), ("a", "b"))
    return Medium(g, 300.0 + 2000.0 * rng.random(g.shape), rng.random((2, *g.shape)), tab)


def _rays(n=60, seed=1):
    rng = np.random.default_rng(seed)
    o = np.column_stack([rng.uniform(-0.05, 0.05, n), rng.uniform(-0.05, 0.05, n), np.full(n, -0.3)])
    d = rng.normal(size=(n, 3)) * 0.15 + [0.0, 0.0, 1.0]
    return o, d / np.linalg.norm(d, axis=1, keepdims=True)


def _thin_reference(L, T, kappa, j, ds):
    """rte.segment_update_thin element-wise: the numpy reference of the three-channel kernel path, which takes
    exp(-tau) = 1 - tau phi(tau) from the phi series on thin segments (an identity of the true phi only)."""
    f = np.vectorize(lambda *a: rte.segment_update_thin(*a), otypes=[float, float])
    return f(L, T, kappa, j, ds)


def _runs(backend, kernels=None, monkeypatch=None):
    """Straight (3 channels: the register path), interval with scattering (4 channels: the channel loop) and
    bent rays (4 channels), through one back end; returns the list of result arrays."""
    from flamespec.transport import march_numba, refractive_numba

    o, d = _rays()
    u = np.random.default_rng(2).random(o.shape[0])
    m3, m4 = _medium(3), _medium(4, seed=3)
    index = 1.0 + 0.05 * np.random.default_rng(4).random(m4.grid.shape)
    field = refractive_field(index, m4.grid)
    spec = ScatteringSpec([0.5, 1.0, 1.5, 2.0])
    if backend == "numpy":
        if monkeypatch is not None:
            with monkeypatch.context() as m:
                m.setattr(rte, "segment_update", _thin_reference)
                L3 = march_numpy(m3, o, d, offsets=u, t_min_transmittance=0.0)
        else:
            L3 = march_numpy(m3, o, d, offsets=u, t_min_transmittance=0.0)
        L4, T4 = march_interval(m4, o, d, 0.05, 0.4, ds=0.011, offsets=u, extra_extinction=spec, backend="numpy")
        Lb, Tb, xp, xd = march_refractive(m4, field, o, d, offsets=u, backend="numpy")
    else:
        L3 = march_numba.march_numba(m3, o, d, offsets=u, t_min_transmittance=0.0, kernels=kernels)
        L4, T4 = march_numba.march_interval_numba(m4, o, d, 0.05, 0.4, ds=0.011, offsets=u, sigma_s=spec.sigma_s,
                                                  parallel=False, kernels=kernels)
        t0, t1 = m4.grid.ray_box(o, d)
        ds = 0.5 * float(np.min(m4.grid.spacing))
        Lb, Tb, xp, xd = refractive_numba.march_refractive_numba(
            m4, field, o, d, t0, t1, u, ds, np.zeros(4), 0.0, int(50 * np.linalg.norm(m4.grid.extent) / ds) + 10,
            parallel=False, kernels=kernels)
    return [L3, L4, T4, Lb, Tb, xp, xd]


def _rel(a, b):
    return float(np.max(np.abs(a - b) / np.maximum(np.abs(b), 1e-300)))


def test_a_formula_edited_once_changes_both_back_ends(monkeypatch):
    pytest.importorskip("numba")
    from flamespec.transport.kernels import Factory

    base_np = _runs("numpy")
    base_nb = _runs("numba")
    for a, b in zip(base_nb, base_np):
        assert _rel(a, b) < 1e-9
    for mod, name, wrong in PERTURBED:
        monkeypatch.setattr(mod, name, wrong)
    pert_np = _runs("numpy", monkeypatch=monkeypatch)
    pert_nb = _runs("numba", kernels=Factory(cache=False))   # a fresh build: compiles the perturbed formulas
    for k, (a, b, c) in enumerate(zip(pert_nb, pert_np, base_np)):
        assert _rel(b, c) > 1e-4, f"result {k}: the perturbation is not visible in the numpy reference"
        assert _rel(a, b) < 1e-9, f"result {k}: the numba kernels did not follow the edited formula"


def test_each_perturbation_reaches_the_numpy_reference(monkeypatch):
    """Each perturbed formula alone changes the reference (so the combined test checks every one of them)."""
    base = _runs("numpy")
    for mod, name, wrong in PERTURBED:
        with monkeypatch.context() as m:
            m.setattr(mod, name, wrong)
            pert = _runs("numpy")
        assert max(_rel(a, b) for a, b in zip(pert, base)) > 1e-4, name


# ----------------------------------------------------------------------------------------------------------
# structure
# ----------------------------------------------------------------------------------------------------------
_FORBIDDEN_CALLS = {"exp", "sqrt", "log", "exp_neg", "exp_neg_fast", "expm1", "power", "hypot"}


def _physics_in(fn_node):
    """Arithmetic of physics formulas inside a function body: divisions, powers, float constants other than 0
    and 1, calls of exp/sqrt/log."""
    found = []
    for node in ast.walk(fn_node):
        if isinstance(node, ast.BinOp) and isinstance(node.op, (ast.Div, ast.Pow)):
            found.append(f"line {node.lineno}: {type(node.op).__name__}")
        elif isinstance(node, ast.Constant) and isinstance(node.value, float) and node.value not in (0.0, 1.0):
            found.append(f"line {node.lineno}: constant {node.value!r}")
        elif isinstance(node, ast.Call):
            f = node.func
            name = f.attr if isinstance(f, ast.Attribute) else getattr(f, "id", "")
            if name in _FORBIDDEN_CALLS:
                found.append(f"line {node.lineno}: call {name}")
    return found


def _functions(path, only_class=None):
    tree = ast.parse(path.read_text())
    if only_class is not None:
        tree = next(n for n in tree.body if isinstance(n, ast.ClassDef) and n.name == only_class)
    return [n for n in ast.walk(tree) if isinstance(n, ast.FunctionDef)]


@pytest.mark.parametrize("module, only_class", [("walk_numba.py", None), ("walk_batch.py", None), ("walk.py", None),
                                                ("walk_bent.py", None), ("refractive.py", "BentSteps")])
def test_traversal_bodies_hold_no_physics_arithmetic(module, only_class):
    fns = _functions(TRANSPORT / module, only_class)
    assert len(fns) >= 3
    bad = {fn.name: f for fn in fns if (f := _physics_in(fn))}
    assert not bad, f"{module}: formulas re-typed outside the shared modules: {bad}"


def test_kernels_come_only_from_the_factory():
    """No module but the factory (kernels.py) and the one exponential (fastexp.py) compiles numba code; the
    marchers' modules are wrappers around the one walk."""
    def names(path):
        tree = ast.parse(path.read_text())
        return {n.id for n in ast.walk(tree) if isinstance(n, ast.Name)} | \
               {n.attr for n in ast.walk(tree) if isinstance(n, ast.Attribute) and isinstance(n.value, ast.Name)
                and n.value.id == "numba"} | \
               {a.name for n in ast.walk(tree) if isinstance(n, ast.ImportFrom) for a in n.names}

    for path in sorted(TRANSPORT.glob("*.py")):
        if path.name not in ("kernels.py", "fastexp.py"):
            assert not names(path) & {"njit", "jit", "generated_jit", "vectorize", "cfunc"}, path.name
    for name in ("march_numba.py", "refractive_numba.py"):
        assert "prange" not in names(TRANSPORT / name), name


def test_kernel_pieces_call_shared_formulas():
    """The formulas the walk calls are the very functions of the shared modules."""
    from flamespec.transport import walk_batch, walk_bent, walk_numba

    for name, mod in (("segment_update", rte), ("segment_update_thin", rte), ("add_background", rte),
                      ("trilinear", interp), ("mix", interp), ("table_interval", interp)):
        assert getattr(walk_numba, name) is getattr(mod, name), name
    # the straight stepper's samples (walk_batch.straight_sample, for the generic and the batched walks)
    for name, mod in (("segment_end", rte), ("segment_midpoint", rte), ("ray_at", grid)):
        assert getattr(walk_batch, name) is getattr(mod, name), name
    for name, mod in (("axis_cell", interp), ("trilinear", interp), ("slab_axis", grid), ("ray_at", grid),
                      ("segment_midpoint", rte), ("verlet_kick", verlet), ("verlet_drift", verlet), ("norm3", verlet),
                      ("chord_count", verlet), ("chord_fraction", verlet), ("chord_piece", verlet)):
        assert getattr(walk_bent, name) is getattr(mod, name), name
    assert walk_numba.segment_update_vec.fn is rte.segment_update
    assert walk_numba.segment_update_xyz.fn is rte.segment_update_thin
    src = inspect.getsource(walk)
    assert "rte.segment_update(" in src and "rte.segment_end(" in src and "rte.segment_midpoint(" in src
    src = inspect.getsource(refractive.BentSteps)
    assert "verlet.verlet_kick(" in src and "verlet.verlet_drift(" in src and "grid.ray_box_intersection(" in src
