"""Level populations in local thermodynamic equilibrium: Boltzmann (Pegoraro & Parker 2006, eq. 10) and the Saha
ionisation balance.

Partition-function arguments (``Z``, ``Z_neutral``, ``Z_ion``) accept either a callable ``T -> Z``
(:class:`~flamespec.spectra.partition.PartitionFunction`) or the values Z(T) already evaluated (array_like,
broadcastable with ``T``).

References
----------
Pegoraro, V., Parker, S. G. (2006). Physically-Based Realistic Fire Rendering, eq. 10.
Saha, M. N. (1920). Ionization in the solar chromosphere. Phil. Mag. 40, 472.
Rybicki, G. B., Lightman, A. P. (1979). Radiative Processes in Astrophysics, Wiley, sec. 9.5, eq. (9.45).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from flamespec import constants as C
from flamespec.errors import ValidationError
from flamespec.spectra.partition import check_temperature, boltzmann_factor

__all__ = ["evaluate_partition", "boltzmann_fraction", "saha_ratio", "neutral_fraction_given_electron_density",
           "IonizationState", "ionization_equilibrium", "ionization_fractions", "ionization_equilibrium_from_pressure",
           "with_line_axis"]


def evaluate_partition(Z, T) -> np.ndarray:
    """Z(T) if ``Z`` is callable, else ``Z`` itself as a float array (values already evaluated at ``T``)."""
    if callable(Z):
        return np.asarray(Z(T), dtype=float)
    return np.asarray(Z, dtype=float)


def with_line_axis(a, ref) -> np.ndarray:
    """``a[..., None]`` when ``ref`` has a (line/level) axis, so temperatures broadcast against the last axis."""
    a = np.asarray(a, dtype=float)
    return a[..., None] if np.ndim(ref) > 0 else a


def boltzmann_fraction(E, g, T, Z) -> np.ndarray:
    """Fraction of the particles of a species in level i, N_i / N = g_i exp(-E_i / kT) / Z(T) (P&P eq. 10).

    Parameters
    ----------
    E : array_like
        Level energy above the ground level [J], >= 0; shape (n_levels,) (or scalar).
    g : array_like
        Statistical weight of the level(s), broadcast with ``E``.
    T : array_like
        Temperature [K] >= 0, any shape; broadcast as ``T[..., None]`` against the level axis of ``E``.
    Z : PartitionFunction or array_like
        Partition function (callable) or its values Z(T) (shape of ``T``), on the same energy zero as ``E``.

    Returns
    -------
    numpy.ndarray
        N_i/N, shape ``T.shape + E.shape``.  At T = 0: g_i/Z(0) for ground levels (E = 0), exactly 0 for excited
        levels; large E/kT underflows to 0 without warnings.

    References
    ----------
    Pegoraro & Parker (2006), eq. 10.
    """
    T = check_temperature(T)
    E = np.asarray(E, dtype=float)
    g = np.asarray(g, dtype=float)
    Zv = with_line_axis(evaluate_partition(Z, T), E)
    return g * boltzmann_factor(E, with_line_axis(T, E)) / Zv


def saha_ratio(T, Z_neutral, Z_ion, ionization_energy) -> np.ndarray:
    """The Saha function S(T) = n_e n_ion / n_neutral [m^-3] in LTE.

    S = 2 (Z_ion / Z_neutral) (2 pi m_e k T / h^2)^{3/2} exp(-chi / kT),

    the factor 2 being the spin degeneracy of the free electron; both partition functions are measured from the
    ground level of their own ion stage.  Evaluated as one exponential of a sum of logarithms, so there is no
    intermediate underflow; S(0) = 0 exactly, without warnings.

    Parameters
    ----------
    T : array_like
        Temperature [K] >= 0.
    Z_neutral, Z_ion : PartitionFunction or array_like
        Partition functions of the lower and the next ion stage (callables or values at ``T``).
    ionization_energy : float or array_like
        Ionisation energy chi of the lower stage [J] (minus any lowering of the potential), >= 0.

    Returns
    -------
    numpy.ndarray
        S(T) [m^-3], broadcast shape of the inputs.

    References
    ----------
    Saha, M. N. (1920), Phil. Mag. 40, 472; Rybicki & Lightman (1979), eq. (9.45).
    """
    T = check_temperature(T)
    chi = np.asarray(ionization_energy, dtype=float)
    if np.any(chi < 0):
        raise ValidationError("ionization_energy must be >= 0 J")
    Zn = evaluate_partition(Z_neutral, T)
    Zi = evaluate_partition(Z_ion, T)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore", under="ignore"):
        x = np.where(chi == 0.0, 0.0, chi / (C.k * T))
        log_S = (np.log(2.0 * Zi / Zn) + 1.5 * np.log(2.0 * np.pi * C.m_e * C.k * T / C.h**2) - x)
        return np.exp(log_S)


def neutral_fraction_given_electron_density(T, n_e, Z_neutral, Z_ion, ionization_energy) -> np.ndarray:
    """Fraction of a species left in the lower ion stage when the electron density is imposed,
    n_neutral / (n_neutral + n_ion) = 1 / (1 + S(T)/n_e).

    Parameters
    ----------
    T : array_like
        Temperature [K] >= 0.
    n_e : array_like
        Electron number density [m^-3] >= 0 (may be inf).
    Z_neutral, Z_ion, ionization_energy
        As in :func:`saha_ratio`.

    Returns
    -------
    numpy.ndarray
        Neutral fraction in [0, 1]: 1 where S = 0 (T = 0) or n_e = inf; 0 where n_e = 0 < S.

    References
    ----------
    Rybicki & Lightman (1979), eq. (9.45).
    """
    n_e = np.asarray(n_e, dtype=float)
    if np.any(n_e < 0):
        raise ValidationError("electron density must be >= 0 m^-3")
    S = saha_ratio(T, Z_neutral, Z_ion, ionization_energy)
    with np.errstate(divide="ignore", invalid="ignore"):
        f = 1.0 / (1.0 + S / n_e)
    return np.where(S == 0.0, 1.0, f)


class IonizationState(NamedTuple):
    """Result of :func:`ionization_equilibrium`.

    neutral_fraction : n_neutral / n_total of the species (lower ion stage)
    ion_fraction : n_ion / n_total (next stage); neutral_fraction + ion_fraction = 1
    electron_density : total n_e = ion_fraction n_total + n_e_background [m^-3]
    """

    neutral_fraction: np.ndarray
    ion_fraction: np.ndarray
    electron_density: np.ndarray


def ionization_equilibrium(T, n_total, Z_neutral, Z_ion, ionization_energy,
                           n_e_background=0.0) -> IonizationState:
    """Ionisation balance of one species (two stages) with charge neutrality and background electrons.

    With x = n_ion / n the ionised fraction, n = n_total, b = n_e_background and S the Saha function
    (:func:`saha_ratio`), charge balance n_e = x n + b turns the Saha equation n_e x / (1 - x) = S into

        n x^2 + (b + S) x - S = 0.

    Both fractions are taken from their cancellation-free root forms (the q = -(B + sign(B) sqrt(D))/2 form of the
    quadratic, with D = (b + S)^2 + 4 n S > 0):

        x = 2 S / (b + S + sqrt(D)),      1 - x = 2 (n + b) / (2 n + b + S + sqrt(D)),

    so that neither a tiny ionised fraction (cool flames) nor a tiny neutral fraction (hot plasma) loses digits.

    Parameters
    ----------
    T : array_like
        Temperature [K] >= 0.
    n_total : array_like
        Number density of the species, all stages [m^-3] >= 0.
    Z_neutral, Z_ion, ionization_energy
        As in :func:`saha_ratio` (partition functions callable or values, chi [J]).
    n_e_background : array_like, optional
        Electrons from other sources (other species, flame chemi-ionisation) [m^-3] >= 0.  Default 0
        (self-ionisation only).

    Returns
    -------
    IonizationState
        (neutral_fraction, ion_fraction, electron_density [m^-3]), broadcast shape of the inputs.  At S = 0
        (T = 0) the species is wholly neutral; with n_total = b = 0 and S > 0 wholly ionised (the limit).

    References
    ----------
    Saha (1920); Rybicki & Lightman (1979), eq. (9.45); Press, W. H. et al. (2007). Numerical Recipes, 3rd ed.,
    sec. 5.6, eqs. (5.6.4)-(5.6.5) (the stable quadratic roots).
    """
    n = np.asarray(n_total, dtype=float)
    b = np.asarray(n_e_background, dtype=float)
    if np.any(n < 0) or np.any(b < 0):
        raise ValidationError("number densities must be >= 0 m^-3")
    y, x = ionization_fractions(saha_ratio(T, Z_neutral, Z_ion, ionization_energy), n, b)
    return IonizationState(y, x, x * n + b)


def ionization_fractions(S, n_total, n_e_background=0.0, *, ion: bool = True):
    """(neutral fraction, ion fraction) of :func:`ionization_equilibrium` from the Saha function ``S`` already
    evaluated (:func:`saha_ratio`), without checking the densities (the caller has: n, b >= 0); the ion fraction is
    None with ``ion=False`` (not computed).  The root forms of :func:`ionization_equilibrium` (Press et al. 2007,
    eqs. 5.6.4-5.6.5)."""
    n = np.asarray(n_total, dtype=float)
    b = np.asarray(n_e_background, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        B = b + S
        sqrt_D = np.hypot(B, 2.0 * np.sqrt(n) * np.sqrt(S))
        x = 2.0 * S / (B + sqrt_D) if ion else None
        y = 2.0 * (n + b) / (2.0 * n + B + sqrt_D)
    zero = S == 0.0
    if ion:
        x = np.where(zero, 0.0, x)
    return np.where(zero, 1.0, y), x


def ionization_equilibrium_from_pressure(T, p, mole_fraction, Z_neutral, Z_ion, ionization_energy,
                                         n_e_background=0.0) -> IonizationState:
    """:func:`ionization_equilibrium` for a species at mole fraction X in an ideal gas at total pressure p:
    n_total = X p / (k T).

    Parameters
    ----------
    T : array_like
        Temperature [K] > 0 (the number density diverges at 0 K).
    p : array_like
        Total pressure [Pa] >= 0.
    mole_fraction : array_like
        Mole fraction X of the species (all ion stages) in [0, 1].
    Z_neutral, Z_ion, ionization_energy, n_e_background
        As in :func:`ionization_equilibrium`.

    Returns
    -------
    IonizationState

    References
    ----------
    Ideal-gas law n = p / (k T); Saha (1920); Rybicki & Lightman (1979), eq. (9.45).
    """
    T = check_temperature(T)
    if np.any(T == 0):
        raise ValidationError("ionization_equilibrium_from_pressure needs T > 0 K (n = X p / kT)")
    X = np.asarray(mole_fraction, dtype=float)
    if np.any(X < 0) or np.any(X > 1):
        raise ValidationError("mole_fraction must lie in [0, 1]")
    n_total = X * np.asarray(p, dtype=float) / (C.k * T)
    return ionization_equilibrium(T, n_total, Z_neutral, Z_ion, ionization_energy, n_e_background)
