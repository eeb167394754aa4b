"""A Volume checks each field once and copies only what someone else could still write: frozen arrays are shared,
the messages name the first bad voxel as before, and drop_empty keeps the checked fields."""

import numpy as np
import pytest

from flamespec.errors import ValidationError
from flamespec.optics.tables import absorber_fields
from flamespec.render.assemble import build_medium
from flamespec.render.pool_fires import pool_fire
from flamespec.render.volume import Volume

SHAPE = (3, 4, 5)
LO, HI = (0.0, 0.0, 0.0), (0.03, 0.04, 0.05)


def _frozen(a):
    a = np.array(a, dtype=float)
    a.flags.writeable = False
    return a


def test_frozen_fields_are_shared_and_writeable_ones_copied():
    T = _frozen(np.full(SHAPE, 1500.0))
    n = np.full(SHAPE, 1e18)                     # the caller can still write it: copied
    view = np.full(SHAPE, 2e18)[...]
    ro_view = view.view()
    ro_view.flags.writeable = False              # read-only, but its base is writeable: copied
    v = Volume(LO, HI, T, 101325.0, {"Na": n, "K": ro_view})
    assert v.temperature is T
    assert not np.shares_memory(v.number_density["Na"], n)
    assert not np.shares_memory(v.number_density["K"], view)
    n[0, 0, 0] = 0.0
    view[0, 0, 0] = 0.0
    assert v.number_density["Na"][0, 0, 0] == 1e18 and v.number_density["K"][0, 0, 0] == 2e18
    assert not any(a.flags.writeable for a in (v.temperature, v.number_density["Na"], v.number_density["K"]))


def test_pool_fire_hands_its_fields_over_without_copies():
    v = pool_fire(24)
    for a in (v.temperature, v.soot_volume_fraction, *v.number_density.values()):
        assert not a.flags.writeable and a.base is None and a.dtype == np.float64 and a.flags.c_contiguous


@pytest.mark.parametrize("field, value, message", [
    ("temperature", np.nan, r"'temperature': non-finite value nan at index \(1, 2, 3\)"),
    ("temperature", -1.0, r"'temperature': value -1.0 at index \(1, 2, 3\); expected >= 0 K"),
    ("soot", 1.5, r"'soot_volume_fraction': value 1.5 at index \(1, 2, 3\); expected 0 <= f_v <= 1"),
    ("soot", np.inf, r"'soot_volume_fraction': non-finite value inf at index \(1, 2, 3\)"),
    ("Na", -2.0, r"number_density\['Na'\]\": value -2.0 at index \(1, 2, 3\); expected >= 0 m\^-3"),
    ("pressure", 0.0, r"'pressure': value 0.0 at index \(1, 2, 3\); expected > 0 Pa"),
])
def test_first_bad_voxel_is_named(field, value, message):
    T, fv, n, p = np.full(SHAPE, 1000.0), np.zeros(SHAPE), np.ones(SHAPE), np.full(SHAPE, 1e5)
    target = {"temperature": T, "soot": fv, "Na": n, "pressure": p}[field]
    target[1, 2, 3] = value
    target[2, 3, 4] = value                      # a later bad voxel is not the one named
    with pytest.raises(ValidationError, match=message):
        Volume(LO, HI, T, p, {"Na": n}, fv)


def test_scalar_pressure_checked_once_with_the_same_message():
    with pytest.raises(ValidationError, match=r"'pressure': value -5.0 at index \(0, 0, 0\); expected > 0 Pa"):
        Volume(LO, HI, np.full(SHAPE, 1000.0), -5.0)
    with pytest.raises(ValidationError, match=r"number_density\['K'\]\": non-finite value nan at index \(0, 0, 0\)"):
        Volume(LO, HI, np.full(SHAPE, 1000.0), 1e5, {"K": np.nan})


def test_drop_empty_keeps_the_checked_fields():
    v = Volume(LO, HI, _frozen(np.full(SHAPE, 1500.0)), 101325.0,
               {"Na": _frozen(np.full(SHAPE, 1e18)), "K": 0.0, "Cs": np.zeros(SHAPE)}, _frozen(np.zeros(SHAPE)))
    d = v.drop_empty()
    assert set(d.number_density) == {"Na"} and d.species == ("Na",)
    assert d.temperature is v.temperature and d.number_density["Na"] is v.number_density["Na"]
    assert d.soot_volume_fraction is v.soot_volume_fraction and dict(d.metadata) == dict(v.metadata)
    assert d.drop_empty() is d                   # nothing left to drop: the (immutable) volume itself


def test_soot_only_medium_shares_the_volume_fields():
    v = pool_fire(24)
    med, spectra = build_medium(v, "xyz")
    assert spectra.names == ("soot",)
    assert np.shares_memory(med.weights, v.soot_volume_fraction) and med.temperature is v.temperature
    np.testing.assert_array_equal(med.weights[0], v.soot_volume_fraction)


@pytest.mark.parametrize("metals", [("Na",), ("Na", "Ba")])
def test_ion_stages_are_written_into_the_weight_stack(metals):
    # the Saha split writes each stage into its row of the medium's weights (soot copied after them): the same
    # numbers as stacking the separately computed fields, with the rows' memory shared
    v = pool_fire(24)
    co2 = v.number_density["CO2"]
    nd = {**v.number_density, **{m: 1e18 / co2.max() * co2 for m in metals}}
    seeded = Volume(v.bounds_min, v.bounds_max, v.temperature, v.pressure, nd, v.soot_volume_fraction)
    med, spectra = build_medium(seeded, "spectral")
    assert spectra.names[-1] == "soot" and len(spectra.names) >= 1 + len(metals)
    fields, _ = absorber_fields(seeded.temperature, seeded.number_density, seeded.soot_volume_fraction)
    np.testing.assert_array_equal(med.weights, np.stack([fields[n] for n in spectra.names]))
    assert not med.weights.flags.writeable and med.weights.base is not None


def test_checked_ranges_are_the_fields_extremes():
    v = pool_fire(24)
    nd = {**v.number_density, "Na": np.zeros(v.shape), "K": 1e15}
    w = Volume(v.bounds_min, v.bounds_max, v.temperature, v.pressure, nd, v.soot_volume_fraction)
    assert w.temperature_range == (float(v.temperature.min()), float(v.temperature.max()))
    assert w.species == ("H2O", "CO2", "K")
    d = w.drop_empty()
    assert tuple(d.number_density) == ("H2O", "CO2", "K") and d.temperature_range == w.temperature_range


def test_a_rebuilt_volume_keeps_uniform_fields_as_zero_stride_views():
    """Rebuilding a Volume from another (seeding) keeps its uniform pressure and densities as broadcasts of their
    one value, not copies out to the grid; a field that only partly broadcasts is copied as before."""
    v = Volume(LO, HI, _frozen(np.full(SHAPE, 1500.0)), 101325.0, {"Na": 1e17})
    assert not any(v.pressure.strides) and not any(v.number_density["Na"].strides)
    w = Volume(v.bounds_min, v.bounds_max, v.temperature, v.pressure, dict(v.number_density), None)
    for a, b in ((w.pressure, v.pressure), (w.number_density["Na"], v.number_density["Na"])):
        assert not any(a.strides) and not a.flags.writeable
        np.testing.assert_array_equal(a, b)
    assert w.uniform_pressure == v.uniform_pressure
    row = np.broadcast_to(np.linspace(1e5, 2e5, v.shape[2]), v.shape)       # varies along z: a real field
    u = Volume(v.bounds_min, v.bounds_max, v.temperature, row, {"Na": np.broadcast_to(np.int64(3), v.shape)})
    assert u.pressure.flags.c_contiguous and u.pressure.flags.owndata
    np.testing.assert_array_equal(u.pressure, row)
    assert u.number_density["Na"].dtype == np.float64 and float(u.number_density["Na"].max()) == 3.0
    with pytest.raises(ValidationError, match="pressure"):
        Volume(v.bounds_min, v.bounds_max, v.temperature, np.broadcast_to(np.float64(-1.0), v.shape), {})
    with pytest.raises(ValidationError, match="shape"):
        Volume(v.bounds_min, v.bounds_max, v.temperature, np.broadcast_to(1e5, (1, 1, 1)), {})
