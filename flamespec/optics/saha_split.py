"""The Saha split of an element's density field into its neutral and singly ionised stage, voxel by voxel.

:func:`saha_split` is the step of :func:`flamespec.optics.tables.absorber_fields` that turns each seeded element's
total density into the weights of its two ion stages: the partition functions interpolated in 1/T from a table,
the Saha function (:func:`flamespec.spectra.populations.saha_ratio`) and the charge balance's root forms
(:func:`flamespec.spectra.populations.ionization_fractions`).

References
----------
Saha, M. N. (1920), Phil. Mag. 40, 472; Rybicki & Lightman (1979), eq. (9.45); Press et al. (2007),
eqs. 5.6.4-5.6.5 (the root forms).
"""

from __future__ import annotations

import numpy as np

from flamespec import constants as C
from flamespec.backend import DEFAULT_BACKEND, resolve_backend
from flamespec.errors import ValidationError
from flamespec.spectra.partition import check_temperature
from flamespec.spectra.populations import ionization_fractions, saha_ratio

__all__ = ["saha_split"]


def saha_split(T, n, sp, Tn, inv_Tn, background, with_ion: bool, out_neutral=None, out_ion=None):
    """Densities of the neutral and (``with_ion``) the ion stage, ``n x_neutral`` and ``n x_ion``, of
    :func:`~flamespec.spectra.populations.ionization_equilibrium` with the partition functions interpolated in 1/T
    from the nodes ``Tn`` (``np.interp``'s numbers; compiled, both tables in one pass, where numba is installed:
    :mod:`flamespec.optics.interp_numba`).  Every step is voxel by voxel, so a 3-D field is done one x-plane at a
    time into the two result arrays (``out_*`` or new; the same numbers as on the whole field, without a dozen
    whole-field temporaries: at 256^3 each is 62 MB); the results are read-only (a medium shares them).

    With numba, a 3-D field with a scalar background is split in one compiled pass
    (:func:`flamespec.optics.saha_numba.split_3d`: the same steps, S as r th^1.5 exp(-x) instead of exp of a sum
    of logarithms and sqrt(B^2 + c^2) for hypot where safe, so within ~1e-14 relative of this numpy path, the
    reference; tested to <= 1e-13)."""
    Zn_nodes = sp.partition(Tn)[::-1]
    Zi_nodes = np.asarray(sp.ion_partition(Tn))[::-1]
    if np.any(n < 0) or np.any(np.asarray(background) < 0):
        raise ValidationError("number densities must be >= 0 m^-3")
    neutral = np.empty(T.shape) if out_neutral is None else out_neutral
    ion = (np.empty(T.shape) if out_ion is None else out_ion) if with_ion else None
    if T.ndim == 3 and np.ndim(background) == 0 and resolve_backend(DEFAULT_BACKEND) == "numba":
        from flamespec.optics import saha_numba
        check_temperature(T)
        chi = float(sp.ionization_energy)
        if chi < 0:
            raise ValidationError("ionization_energy must be >= 0 J")
        saha_numba.split_3d(T, n, np.ascontiguousarray(inv_Tn), np.ascontiguousarray(Zn_nodes, dtype=float),
                            np.ascontiguousarray(Zi_nodes, dtype=float), chi, C.k, 2.0 * np.pi * C.m_e * C.k,
                            C.h**2, float(background), neutral, neutral if ion is None else ion, ion is not None)
        return _read_only(neutral, ion)
    interp = interp_pair_function()

    def split(Ti, ni, out_neutral, out_ion):
        zn, zi = interp(1.0 / np.maximum(Ti, 1e-300), inv_Tn, Zn_nodes, Zi_nodes)
        y, x = ionization_fractions(saha_ratio(Ti, zn, zi, sp.ionization_energy), ni, background,
                                    ion=out_ion is not None)
        np.multiply(ni, y, out=out_neutral)
        if out_ion is not None:
            np.multiply(ni, x, out=out_ion)

    if T.ndim == 3:
        for i in range(T.shape[0]):
            split(T[i], n[i], neutral[i], None if ion is None else ion[i])
    else:
        split(T, n, neutral, ion)
    return _read_only(neutral, ion)


def _read_only(*arrays):
    for a in arrays:
        if a is not None:
            a.flags.writeable = False
    return arrays


def interp_pair_function():
    """``(x, xp, fp1, fp2) -> (np.interp(x, xp, fp1), np.interp(x, xp, fp2))``: compiled where numba is installed."""
    if resolve_backend(DEFAULT_BACKEND) == "numba":
        from flamespec.optics import interp_numba
        return interp_numba.interp_pair
    return lambda x, xp, fp1, fp2: (np.interp(x, xp, fp1), np.interp(x, xp, fp2))
