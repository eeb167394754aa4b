"""The velocity-Verlet step of the ray equation, written once for both back ends.

In the parameter ``t`` with ``dt = ds / n`` the ray equation ``d/ds (n dr/ds) = grad n`` (Born & Wolf,
section 3.2) becomes ``dr/dt = P``, ``dP/dt = D(r)`` with ``P = n dr/ds`` and ``D = n grad n`` (Sharma, Kumar &
Ghatak 1982, eqs. 5-7), integrated by velocity Verlet (Verlet 1967), second order in the step ``h``:

    P_half = P + (h/2) D(r),   r' = r + h P_half,   P' = P_half + (h/2) D(r').

A Verlet chord of ``k h`` (``chord_samples = k``) is sampled by the RTE at ``k`` equal pieces (:func:`chord_count`,
:func:`chord_fraction`, :func:`chord_piece`): the samples keep the spacing ``~ds`` of the ``k = 1`` march while D is
looked up once per ``k`` samples; the path is then the Verlet polygon of step ``k h`` (global error O((k h)^2)).

Pure arithmetic, one component at a time (scalars in the numba kernels) or element-wise on arrays (the numpy
reference); the kernels are compiled from these function objects (:mod:`flamespec.transport.kernels`).
"""

from __future__ import annotations

import numpy as np

__all__ = ["parameter_step", "optical_direction", "verlet_kick", "verlet_drift", "norm3", "unit3", "chord_count",
           "chord_fraction", "chord_piece"]


def parameter_step(ds, n):
    """Step ``h = ds / n`` in the parameter ``t`` (``dt = ds / n``) whose chords are ~``ds`` long (Sharma et al.
    1982, eq. 5)."""
    return ds / n


def optical_direction(n, d):
    """Optical direction vector ``P = n dr/ds = n d`` of a ray with unit direction ``d`` (Sharma et al. 1982)."""
    return n * d


def verlet_kick(P, D, h):
    """Half kick of velocity Verlet: ``P + (h/2) D`` (Verlet 1967; Sharma et al. 1982, eq. 7)."""
    return P + 0.5 * h * D


def verlet_drift(r, P_half, h):
    """Drift of velocity Verlet: ``r + h P_half`` (Verlet 1967)."""
    return r + h * P_half


def norm3(x, y, z):
    """Euclidean length ``sqrt(x^2 + y^2 + z^2)`` of a vector given by components (chord lengths)."""
    return np.sqrt(x * x + y * y + z * z)


def unit3(x, y, z):
    """The unit vector along ``(x, y, z)`` (exit directions ``P / |P|``)."""
    n = norm3(x, y, z)
    return x / n, y / n, z / n


def chord_count(tf, k):
    """Pieces left of a chord of ``k`` pieces cut at the fraction ``tf`` in [0, 1] of its length (at the box face):
    those that begin before the face, ``max(1, ceil(tf k))``; the last of them is cut at the face."""
    return np.maximum(1.0, np.ceil(tf * k))


def chord_fraction(j, m):
    """Fraction ``j / m`` of a chord's length at the end of its ``j``-th of ``m`` equal pieces (the piece ends
    ``r + (j/m) (r' - r)``, :func:`flamespec.transport.grid.ray_at`)."""
    return j / m


def chord_piece(length, m):
    """Length of each of the ``m`` equal pieces of a chord of ``length`` [m]."""
    return length / m
