"""``flamespec compile``: the kernels a render uses are compiled (or loaded) ahead of time, after which a render of
that kind has nothing left to compile."""

import json

import pytest

pytest.importorskip("numba")

from cli_harness import run_cli  # noqa: E402

from flamespec.cli import cmd_compile  # noqa: E402
from flamespec.spectra.deposit import deposit_kernels_ready  # noqa: E402
from flamespec.transport.compile_kernels import VARIANTS  # noqa: E402
from flamespec.transport.march import kernels_need_compiling  # noqa: E402


def test_compile_xyz_job_leaves_a_render_nothing_to_compile(capsys):
    code, out, err = run_cli(capsys, ["compile", "--jobs", "1", "--only", "xyz", "spectral", "--json"])
    assert code == 0, err
    doc = json.loads(out)
    assert set(doc["jobs"]) == {"xyz", "spectral"} and doc["processes"] == 1
    assert all(s >= 0 for s in doc["jobs"].values()) and doc["wall_s"] >= max(doc["jobs"].values())
    assert not kernels_need_compiling(3) and not kernels_need_compiling(80) and deposit_kernels_ready()


def test_every_march_variant_is_a_job_or_compiled_by_a_render():
    by_renders = {"straight (xyz)", "straight (spectral)", "interval (xyz)", "interval, transmittance (xyz)"}
    assert set(cmd_compile.MARCH_ONLY.values()) | by_renders == set(VARIANTS)


@pytest.mark.parametrize("argv", [["compile", "--jobs", "0"], ["compile", "--only", "nothing"]])
def test_bad_arguments_are_refused(capsys, argv):
    code, out, err = run_cli(capsys, argv)
    assert code == 2 and out == "" and "error" in err and "Traceback" not in err
