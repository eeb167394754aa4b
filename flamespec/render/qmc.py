"""Randomised quasi-Monte Carlo across passes: each pixel's k-th pass takes the k-th point of a Halton sequence,
shifted by a random vector of its own (Cranley-Patterson rotation).

For pass ``k`` and column ``i`` the uniform is ``frac(phi_{b_i}(k) + s_{p, i})`` with ``phi_b`` the radical
inverse in base ``b_i`` (coprime bases for the coordinates of one sample, e.g. 3 and 5: the Halton sequence; base 2
for a 1-D choice) and ``s_{p, i}`` uniform on [0, 1), drawn once per pixel ``p`` and seed.  Each sample is uniform (a rotation of any point by a uniform shift is uniform), so every
estimator stays unbiased; over the passes each pixel's samples are stratified (low discrepancy), and the variance of
the smooth part of the integrand falls faster than 1 / N.  Two renders with different seeds are independent
randomisations: their difference estimates the noise (:mod:`flamespec.render.noise`).

References
----------
Halton, J. H. (1960), On the efficiency of certain quasi-random sequences of points in evaluating
multi-dimensional integrals, Numerische Mathematik 2, 84-90; Cranley, R., Patterson, T. N. L. (1976), Randomization
of number theoretic methods for multiple integration, SIAM J. Numer. Anal. 13, 904-914; Pharr, Jakob & Humphreys
(2023), PBR 4th ed., §8.6 (Halton sampler, random digit permutations and shifts).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from flamespec.errors import ValidationError

__all__ = ["radical_inverse", "PassSequence"]


def radical_inverse(k: int, base: int) -> float:
    """``phi_b(k)``: the digits of ``k`` in base ``b`` mirrored about the radix point (k >= 0)."""
    if k < 0 or base < 2:
        raise ValidationError("radical_inverse needs k >= 0 and base >= 2")
    inv, f, k = 0.0, 1.0 / base, int(k)
    while k:
        k, d = divmod(k, base)
        inv += d * f
        f /= base
    return inv


@dataclass(frozen=True, eq=False)
class PassSequence:
    """The shifted Halton points of one pass: ``uniforms(pixels)`` -> (len(pixels), n_cols) in [0, 1).

    Parameters
    ----------
    index : int
        Pass number k (>= 0).
    shifts : ndarray (n_pixels, n_cols)
        Each pixel's rotation (uniform on [0, 1)), the same in every pass of a render.
    bases : tuple of int
        The radical-inverse base of each column.
    """

    index: int
    shifts: np.ndarray
    bases: tuple

    @classmethod
    def for_render(cls, index: int, n_pixels: int, bases, seed: int):
        """Pass ``index`` of a render of ``n_pixels`` pixels with the shifts of ``seed``."""
        bases = tuple(int(b) for b in bases)
        if not bases or min(bases) < 2:
            raise ValidationError("quasi-random columns need bases >= 2")
        rng = np.random.default_rng([int(seed), 0x9A17])
        return cls(int(index), rng.random((int(n_pixels), len(bases))), bases)

    def at(self, index: int) -> "PassSequence":
        """The same render's pass ``index`` (the shifts kept)."""
        return PassSequence(int(index), self.shifts, self.bases)

    def uniforms(self, pixels) -> np.ndarray:
        base = np.array([radical_inverse(self.index, b) for b in self.bases])
        u = np.mod(base + self.shifts[np.asarray(pixels)], 1.0)
        return np.minimum(u, np.nextafter(1.0, 0.0))
