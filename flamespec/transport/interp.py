"""Interpolation formulas of the medium, written once for both back ends.

Coefficients at a point ``p`` (the model of :mod:`flamespec.transport.medium`):

1. ``T(p)`` and the absorber weights ``w_a(p)`` by trilinear interpolation between voxel centres; outside the
   centres (within half a voxel of the box faces) the nearest centre value is used on that axis (clamped index);
2. linear interpolation of the tables in ``T``:
   ``kappa_c(p) = sum_a w_a(p) kappa[a, T(p), c]`` and ``j_c(p) = sum_a w_a(p) emission[a, T(p), c]``
   (the mixture of P&P eq. 4: coefficients add over absorbers).

Every function here is pure arithmetic (numpy ufuncs): the numpy reference calls them on arrays, and the numba
kernels are compiled from the same function objects (:mod:`flamespec.transport.kernels`) for scalars.
:func:`table_interval` is the kernels' O(1) form of :func:`table_position` (same interval, same fraction
formula :func:`table_fraction`).
"""

from __future__ import annotations

import numpy as np

__all__ = ["voxel_coordinate", "axis_cell", "upper_node", "lerp", "mix", "mix_bound", "node_weights", "node_pair", "node_sum", "trilinear", "trilinear_field",
           "grid_cells", "table_inverse_spacing", "table_fraction", "node_fraction", "table_position", "table_guess", "table_interval", "table_interval_checked", "table_grid_map",
           "TABLE_GRID_GENERAL", "TABLE_GRID_UNIFORM_T", "TABLE_GRID_UNIFORM_INV_T"]

#: Kinds of table temperature grid returned by :func:`table_grid_map` (fast O(1) table index for the first
#: two; the index is always verified against the nodes, so the kind only decides how good the first guess is).
TABLE_GRID_GENERAL = 0
TABLE_GRID_UNIFORM_T = 1
TABLE_GRID_UNIFORM_INV_T = 2


def voxel_coordinate(x, lo, inv_h):
    """Continuous index coordinate along one axis: voxel centre ``i`` -> ``i`` (``(x - lo) / h - 1/2``).

    Parameters
    ----------
    x : float or ndarray
        World coordinate [m].
    lo : float
        Box lower bound on that axis [m].
    inv_h : float
        Inverse voxel spacing [m^-1].
    """
    return (x - lo) * inv_h - 0.5


def axis_cell(x, n):
    """Lower interpolation node and fraction along one axis with ``n`` nodes, clamped to the end nodes.

    Parameters
    ----------
    x : float or ndarray
        Continuous index coordinate.
    n : int
        Number of nodes (>= 1).

    Returns
    -------
    i0 : float or ndarray
        Lower node index, as a float (cast to int by the caller), in ``[0, max(n-2, 0)]``.
    f : float or ndarray
        Fraction in [0, 1]; the value is ``(1-f) v[i0] + f v[i0+1]`` (``v[min(i0+1, n-1)]``).
    """
    xc = np.minimum(np.maximum(x, 0.0), n - 1.0)
    i0 = np.minimum(np.floor(xc), max(n - 2, 0) * 1.0)
    return i0, xc - i0


def upper_node(i0, n):
    """Upper interpolation node ``min(i0 + 1, n - 1)`` (one node on an axis of one voxel)."""
    return np.minimum(i0 + 1, n - 1)


def lerp(a, b, f):
    """Linear interpolation ``a + f (b - a)`` written as ``(1-f) a + f b`` (exact at both ends)."""
    return (1.0 - f) * a + f * b


def mix(acc, w, a, b, f):
    """One absorber's term of a mixture coefficient: ``acc + w lerp(a, b, f)`` (weight times the table entry
    linear in T; coefficients add over absorbers, P&P eq. 4)."""
    return acc + w * lerp(a, b, f)


def mix_bound(acc, w, a, b):
    """Upper bound of :func:`mix` ``(acc, w, a, b, f)`` for every ``f`` in [0, 1] and ``w >= 0``:
    ``acc + w max(a, b)`` (a linear interpolation stays within its end values)."""
    return acc + w * np.maximum(a, b)


def node_weights(w, f, s):
    """The weights ``(s w (1-f), s w f)`` of the two table nodes in ``s * mix(0, w, a, b, f)``: a sample's
    absorber weight ``w``, table fraction ``f`` and a scale ``s`` (the segment length, so the channel loop gets
    optical depths and emitted radiance directly; P&P eqs. 3-4), computed once per sample instead of per channel."""
    sw = s * w
    return sw * (1.0 - f), sw * f


def node_pair(ga, gb, a, b):
    """``ga a + gb b``: :func:`node_sum` of a first absorber (nothing summed before it)."""
    return ga * a + gb * b


def node_sum(acc, ga, gb, a, b):
    """``acc + ga a + gb b``: the two table nodes ``a``, ``b`` with their weights from :func:`node_weights`
    (equal to ``acc + s mix(0, w, a, b, f)`` up to rounding)."""
    return acc + ga * a + gb * b


def trilinear(v000, v100, v010, v110, v001, v101, v011, v111, fx, fy, fz):
    """Trilinear interpolation between the 8 corner values ``v[ix][iy][iz]`` of a cell.

    Parameters
    ----------
    v000 ... v111 : float or ndarray
        Field values at the corners; ``v100`` is at ``(i1, j0, k0)`` etc.
    fx, fy, fz : float or ndarray
        Fractions in [0, 1] along x, y, z.

    Returns
    -------
    float or ndarray
        The interpolated value (a convex combination: within the corners' min/max).
    """
    c00 = lerp(v000, v100, fx)
    c10 = lerp(v010, v110, fx)
    c01 = lerp(v001, v101, fx)
    c11 = lerp(v011, v111, fx)
    return lerp(lerp(c00, c10, fy), lerp(c01, c11, fy), fz)


def trilinear_field(field, i0, i1, j0, j1, k0, k1, fx, fy, fz):
    """:func:`trilinear` of ``field[ix, iy, iz]`` at node indices ``i0, i1, j0, j1, k0, k1`` (numpy use)."""
    return trilinear(field[i0, j0, k0], field[i1, j0, k0], field[i0, j1, k0], field[i1, j1, k0],
                     field[i0, j0, k1], field[i1, j0, k1], field[i0, j1, k1], field[i1, j1, k1], fx, fy, fz)


def grid_cells(grid, points):
    """Interpolation cells of world points on a grid: ``(i0, i1, j0, j1, k0, k1, fx, fy, fz)`` for
    :func:`trilinear_field` (node indices clamped to the end centres near the faces, see :func:`axis_cell`).

    Parameters
    ----------
    grid : GridSpec
    points : ndarray, shape (N, 3)
        World points [m].
    """
    p = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    inv_h = 1.0 / grid.spacing
    nx, ny, nz = grid.shape
    ix, fx = axis_cell(voxel_coordinate(p[:, 0], grid.bounds_min[0], inv_h[0]), nx)
    iy, fy = axis_cell(voxel_coordinate(p[:, 1], grid.bounds_min[1], inv_h[1]), ny)
    iz, fz = axis_cell(voxel_coordinate(p[:, 2], grid.bounds_min[2], inv_h[2]), nz)
    i0, j0, k0 = ix.astype(np.intp), iy.astype(np.intp), iz.astype(np.intp)
    return (i0, upper_node(i0, nx), j0, upper_node(j0, ny), k0, upper_node(k0, nz), fx, fy, fz)


def table_inverse_spacing(tgrid):
    """``1 / (tgrid[i+1] - tgrid[i])`` per table interval, computed once per table (so the fraction of
    :func:`table_fraction` is a multiplication, not a division on every sample)."""
    t = np.asarray(tgrid, dtype=np.float64)
    return 1.0 / (t[1:] - t[:-1])


def table_fraction(tgrid, inv_dt, i, T):
    """Fraction of ``T`` in the table interval ``[tgrid[i], tgrid[i+1]]`` (linear interpolation in T):
    ``(T - tgrid[i]) / (tgrid[i+1] - tgrid[i])`` with the inverse width ``inv_dt[i]`` of
    :func:`table_inverse_spacing` (within an ulp of the quotient; 0 at the lower node, 1 at the upper to rounding)."""
    return node_fraction(tgrid[i], inv_dt[i], T)


def node_fraction(t_lo, inv_width, T):
    """``(T - t_lo) / width`` as ``(T - t_lo) * inv_width``: the fraction of :func:`table_fraction` given the
    interval's lower node and inverse width."""
    return (T - t_lo) * inv_width


def table_position(tgrid, T, inv_dt=None):
    """Interval and fraction of ``T`` in an ascending grid (``T`` within the grid's range); the reference.

    Parameters
    ----------
    tgrid : ndarray, shape (nT,)
        Ascending temperature grid [K], nT >= 2.
    T : float or ndarray
        Temperature(s) [K] within ``[tgrid[0], tgrid[-1]]`` (guaranteed by :class:`Medium` validation:
        trilinear interpolation stays within the field's min/max).
    inv_dt : ndarray, shape (nT-1,), optional
        :func:`table_inverse_spacing` of ``tgrid`` (computed when None).

    Returns
    -------
    i : int or int ndarray
        Interval index in ``[0, nT-2]``.
    f : float or ndarray
        Fraction in [0, 1]: value = ``(1-f) table[i] + f table[i+1]``.
    """
    n = tgrid.shape[0]
    i = np.searchsorted(tgrid, T, side="right") - 1
    i = np.minimum(np.maximum(i, 0), n - 2)
    return i, table_fraction(tgrid, table_inverse_spacing(tgrid) if inv_dt is None else inv_dt, i, T)


def table_guess(kind, origin, inv_step, T):
    """O(1) first guess (a float, < 0 for none) of the table interval of ``T``: ``(T - T_0) / step`` on grids
    uniform in T (kind 1), ``(1/T_0 - 1/T) / step`` on grids uniform in 1/T (kind 2), -1 otherwise."""
    if kind == TABLE_GRID_UNIFORM_T:
        return (T - origin) * inv_step
    if kind == TABLE_GRID_UNIFORM_INV_T:
        return (origin - 1.0 / T) * inv_step
    return -1.0


def table_interval(tg, inv_dt, kind, origin, inv_step, T):
    """Interval ``i`` and fraction of a scalar ``T`` in the ascending grid ``tg``: the result of
    :func:`table_position` (largest ``i <= nT-2`` with ``tg[i] <= T``, or 0), found from the O(1) guess
    :func:`table_guess` stepped to the verified interval, by binary search on general grids (the kernels' form)."""
    n = tg.shape[0]
    g = table_guess(kind, origin, inv_step, T)
    if g >= 0.0:
        i = int(min(g, n - 2.0))
        while i > 0 and tg[i] > T:
            i -= 1
        while i < n - 2 and tg[i + 1] <= T:
            i += 1
    else:
        i = np.searchsorted(tg, T, side="right") - 1
        i = min(max(i, 0), n - 2)
    return i, table_fraction(tg, inv_dt, i, T)


def table_interval_checked(tg, inv_dt, kind, origin, inv_step, T):
    """Branch-free form of :func:`table_interval` for a scalar ``T`` (the batched kernel's lanes): the O(1) guess
    :func:`table_guess` clamped to ``[0, nT-2]``, moved at most one node down and one up, its fraction
    (:func:`table_fraction`), and whether it is verified to be :func:`table_interval`'s interval
    (``tg[i] <= T < tg[i+1]``, the first interval when ``T < tg[1]``, the last when ``T >= tg[nT-2]``).  On
    uniform grids the guess is off by at most one node (:func:`table_grid_map`), so it always verifies; where it
    does not (general grids), the caller takes :func:`table_interval`.  The four nodes around the guess are read
    at once and the step and the check are chosen from them (one round of table reads instead of three; the same
    interval and the fraction of :func:`table_fraction`, bit for bit)."""
    n = tg.shape[0]
    g = int(min(max(table_guess(kind, origin, inv_step, T), 0.0), n - 2.0))
    # the four nodes around the guess, read at once (no read waits for another): the step down, or else up,
    # and the verification are decided from them
    # (unsigned indices, all in range: the kernels emit no wrap-around code for them)
    t_m = tg[np.uint64(max(g - 1, 0))]
    t_0 = tg[np.uint64(g)]
    t_1 = tg[np.uint64(g + 1)]
    t_2 = tg[np.uint64(min(g + 2, n - 1))]
    down = (g > 0) & (t_0 > T)
    up = (g < n - 2) & (t_1 <= T)   # never with ``down`` (t_1 > t_0 > T)
    i = g - down + up
    t_lo = t_m if down else (t_1 if up else t_0)    # tg[i]
    t_hi = t_0 if down else (t_2 if up else t_1)    # tg[i + 1]
    ok = ((i == 0) | (t_lo <= T)) & ((i == n - 2) | (t_hi > T))
    return i, node_fraction(t_lo, inv_dt[np.uint64(i)], T), ok


def table_grid_map(tgrid) -> tuple:
    """Detect a temperature grid uniform in ``T`` or in ``1/T``, for an O(1) first guess of the table interval.

    For ``kind == TABLE_GRID_UNIFORM_T`` the interval of ``T`` is about ``floor((T - origin) * inv_step)``; for
    ``TABLE_GRID_UNIFORM_INV_T`` (the grids of :func:`flamespec.optics.tables.temperature_nodes`) about
    ``floor((origin - 1/T) * inv_step)``; for ``TABLE_GRID_GENERAL`` no formula (binary search).  The guess is
    used only as a starting point: :func:`table_interval` steps to the interval :func:`table_position` returns
    (a grid is classified uniform only when every node is within 1e-6 of a step of its uniform position, so the
    guess is off by at most one interval).

    Parameters
    ----------
    tgrid : array_like, shape (nT,)
        Strictly ascending temperature grid [K], nT >= 2.

    Returns
    -------
    kind : int
        One of ``TABLE_GRID_GENERAL``, ``TABLE_GRID_UNIFORM_T``, ``TABLE_GRID_UNIFORM_INV_T``.
    origin : float
        ``T_0`` [K] (uniform in T) or ``1/T_0`` [K^-1] (uniform in 1/T); 0 for a general grid.
    inv_step : float
        Inverse node spacing, [K^-1] or [K]; 0 for a general grid.
    """
    t = np.asarray(tgrid, dtype=np.float64).reshape(-1)
    n = t.size
    idx = np.arange(n)
    tol = 1e-6
    if n >= 2:
        step = (t[-1] - t[0]) / (n - 1)
        if step > 0 and np.all(np.abs((t - t[0]) / step - idx) <= tol):
            return TABLE_GRID_UNIFORM_T, float(t[0]), float(1.0 / step)
        if t[0] > 0:
            u = 1.0 / t
            ustep = (u[0] - u[-1]) / (n - 1)
            if ustep > 0 and np.all(np.abs((u[0] - u) / ustep - idx) <= tol):
                return TABLE_GRID_UNIFORM_INV_T, float(u[0]), float(1.0 / ustep)
    return TABLE_GRID_GENERAL, 0.0, 0.0
