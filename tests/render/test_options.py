"""Options are checked once: the scene file, the CLI flags and the Python API meet the same rules, and a render
that cannot fit the machine is refused before anything is allocated."""

import dataclasses
import json

import numpy as np
import pytest

from flamespec.cli.main import main
from flamespec.errors import OptionError, ValidationError
from flamespec.optics.tables import SpectralOptions
from flamespec.render.options import (Budget, CameraSpec, DisplayOptions, RenderOptions, VolumeSpec, check_budget,
                                      estimate_render)
from flamespec.render import pipeline
from flamespec.render.flames import pool_fire
from flamespec.render.scene import scene_from_dict
from flamespec.transport.options import DEFAULT_CHORD_SAMPLES, DEFAULT_STEP_FRACTION, MarchOptions


def _cli(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


@pytest.mark.parametrize("field,value", [("bins", 0), ("bins", 2), ("bins", 2.5), ("bins", True),
                                         ("step_fraction", 0.0), ("step_fraction", 5.0), ("backend", "cuda"),
                                         ("cull_epsilon", 1.0), ("mode", "rgb"), ("spp", 0),
                                         ("refraction_chord_samples", 0), ("refraction_chord_samples", 2.5),
                                         ("wavelength_range_nm", (600.0, 500.0))])
def test_one_rule_for_python_and_scene_files(field, value):
    """The same value is refused by the Python type and by the scene reader, which names the table and key."""
    with pytest.raises(OptionError) as exc:
        RenderOptions(**{field: value})
    assert exc.value.field == field
    toml_value = list(value) if isinstance(value, tuple) else value
    with pytest.raises(ValidationError, match=rf"\[render\] {field} = "):
        scene_from_dict({"volume": {"example": "na-flame"}, "render": {field: toml_value}}, "s.toml")


def test_defaults_are_written_once():
    r = RenderOptions()
    assert r.step_fraction == DEFAULT_STEP_FRACTION == MarchOptions().step_fraction
    assert r.bins == SpectralOptions().bins and r.spectral == SpectralOptions()
    assert r.spectral.wavelength_range == SpectralOptions().wavelength_range   # nm -> m exactly (x / 1e9)
    assert r.march == MarchOptions()
    assert r.refraction_chord_samples == DEFAULT_CHORD_SAMPLES


def test_cull_epsilon_zero_means_off_in_one_place():
    assert SpectralOptions(cull_epsilon=0.0).cull_epsilon is None
    assert RenderOptions(cull_epsilon=0.0).spectral.cull_epsilon is None


def test_camera_and_volume_specs_check_their_values():
    with pytest.raises(OptionError, match="width"):
        CameraSpec(width=0)
    with pytest.raises(ValidationError, match="both position_m and look_at_m"):
        CameraSpec(position=(0.0, -1.0, 0.0))
    with pytest.raises(OptionError, match="resolution"):
        VolumeSpec(example="candle", resolution=1)
    with pytest.raises(OptionError, match="adaptation_luminance_cd_m2"):
        DisplayOptions(adaptation_luminance_cd_m2=-1.0)


def test_cli_flags_go_through_the_same_types(capsys, tmp_path):
    png = str(tmp_path / "x.png")
    code, _, err = _cli(capsys, "render", "--example", "na-flame", "--png", png, "--width", "0")
    assert code == 2 and "--width 0: expected an integer number of pixels" in err     # was silently ignored
    code, _, err = _cli(capsys, "render", "--example", "na-flame", "--png", png, "--bins", "2")
    assert code == 2 and "--bins 2" in err
    code, _, err = _cli(capsys, "render", "--example", "na-flame", "--png", png, "--step-fraction", "0")
    assert code == 2 and "--step-fraction 0" in err
    assert not (tmp_path / "x.png").exists()


def test_a_render_too_big_for_the_machine_is_refused_before_allocation(capsys, tmp_path):
    """--resolution 5000 used to allocate ~381 GiB; now the estimate is refused with the flag that raises it."""
    png = str(tmp_path / "big.png")
    code, _, err = _cli(capsys, "render", "--example", "na-flame", "--png", png, "--resolution", "4000")
    assert code == 2 and "GiB" in err and "--max-memory-gib" in err
    code, _, err = _cli(capsys, "render", "--example", "na-flame", "--png", png, "--resolution", "4000",
                        "--max-memory-gib", "1e9", "--max-minutes", "1e-6")
    assert code == 2 and "--max-minutes" in err
    assert not (tmp_path / "big.png").exists()


def test_memory_estimate_grows_with_the_grid_and_the_image():
    r = RenderOptions()
    small = estimate_render(64 ** 3, 256, 256, r)
    grown = estimate_render(128 ** 3, 256, 256, r).memory_bytes - small.memory_bytes
    assert grown >= (128 ** 3 - 64 ** 3) * 8 * 6          # at least T, p, weights and packed fields per cell
    assert estimate_render(64 ** 3, 512, 512, r).memory_bytes > small.memory_bytes
    check_budget(small)                                                  # a default render fits
    with pytest.raises(ValidationError, match="GiB"):
        check_budget(small, Budget(max_memory_bytes=1.0))


def test_scene_rewords_option_errors_with_table_and_key():
    with pytest.raises(ValidationError, match=r"s.toml: \[camera\] position_m = "):
        scene_from_dict({"volume": {"example": "na-flame"}, "camera": {"position_m": [0, 0], "look_at_m": [0, 0, 0]}},
                        "s.toml")
    with pytest.raises(ValidationError, match=r"\[volume\] resolution = 1: expected an integer"):
        scene_from_dict({"volume": {"example": "na-flame", "resolution": 1}}, "s.toml")
    s = scene_from_dict({"volume": {"example": "na-flame", "resolution": 8}, "render": {"cull_epsilon": 0}}, "s.toml")
    assert s.volume.resolution == 8 and s.render.spectral.cull_epsilon is None
    assert dataclasses.replace(s.render, bins=10).spectral.bins == 10    # replace() checks again


def test_render_json_records_the_references_it_used(capsys, tmp_path):
    code, out, err = _cli(capsys, "render", "--example", "na-flame", "--png", str(tmp_path / "na.png"), "--json",
                          "--resolution", "8", "--width", "8", "--height", "8", "--no-progress", "--bins", "10")
    assert code == 0, err
    refs = json.loads(out)["references"]
    assert "NIST ASD" in refs and "P&P 2006" in refs and "HITRAN2020" not in refs


def test_a_soot_only_scene_cites_no_line_databases():
    import numpy as np

    from flamespec.render.camera import auto_camera
    from flamespec.render.pipeline import render_volume
    from flamespec.render.volume import Volume

    T = np.full((4, 4, 4), 1800.0)
    v = Volume(np.zeros(3), np.full(3, 0.02), T, 101325.0, {}, soot_volume_fraction=np.full((4, 4, 4), 1e-7))
    res = render_volume(v, auto_camera(v, 4, 4), RenderOptions(mode="xyz", bins=10, backend="numpy"),
                        progress=False)
    assert "Dalzell & Sarofim 1969" in res.references and "P&P 2006" in res.references
    assert not {"NIST ASD", "HITRAN2020", "TIPS 2017"} & set(res.references)


def test_example_default_resolution_from_its_grid_error():
    """The pool fires default to 128 cells (grid error 37 % -> 11 % rel L2 from 64 to 128, docs/benchmarks.md §2),
    the laminar flames to 64; a given resolution always wins, and a volume file gets the fallback (unused)."""
    from flamespec.render.example_resolution import example_resolution

    assert VolumeSpec(example="pool-fire").resolution == 128
    assert VolumeSpec(example="bonfire-crosswind").resolution == 128
    assert VolumeSpec(example="na-flame").resolution == 64 == example_resolution("candle")
    assert VolumeSpec(example="pool-fire", resolution=40).resolution == 40
    assert VolumeSpec(file="flame.nc").resolution == 64


def test_refracted_render_takes_the_chord_samples_of_its_options():
    # the scene's [render] refraction_chord_samples reaches the bent march: 1 (a force lookup per sample) and the
    # default give different images, by far less than the default step's own error (2.6e-2 rel L2, docs/benchmarks.md
    # §2; measured here 3.6e-5 with the physical index at resolution 16)
    vol = pool_fire(16)
    cam = pipeline.auto_camera(vol, 8, 8)
    imgs = {}
    for k in (1, DEFAULT_CHORD_SAMPLES):
        opts = RenderOptions(mode="xyz", bins=10, refraction=True, refraction_chord_samples=k)
        imgs[k] = pipeline.render_volume(vol, cam, opts, progress=False).XYZ
    a, b = imgs[1], imgs[DEFAULT_CHORD_SAMPLES]
    assert np.all(np.isfinite(a)) and np.max(a) > 0
    assert 0 < np.linalg.norm(a - b) / np.linalg.norm(a) < 1e-3
