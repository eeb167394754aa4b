"""`flamespec render --lineup`: each flame shown as a viewer adapted to it sees it, or one adaptation for all."""

import imageio.v3 as iio
import numpy as np
from cli_harness import run_cli


def _panels(capsys, tmp_path, mode):
    png = tmp_path / f"lu_{mode}.png"
    code, _, err = run_cli(capsys, ["render", "--lineup", "Na", "Li", "--resolution", "12", "--width", "12",
                                    "--height", "24", "--bins", "20", "--png", str(png), "--no-progress",
                                    "--lineup-adaptation", mode])
    assert code == 0, err
    rgb = np.asarray(iio.imread(png), dtype=float)[..., :3]
    return rgb[:, :12].max(), rgb[:, 12:].max()      # brightest 8-bit value of the Na and the Li panel


def test_each_flame_adapted_to_itself_and_shared_keeps_the_brightness_ratio(capsys, tmp_path):
    """With its own adaptation each panel's brightest pixel sits at the same viewer response (Naka-Rushton,
    P&P eq. 13: the flame's own adaptation luminance), so the dim Li flame is as visible as Na; with one shared
    adaptation the Li flame (far less luminous than the Na D lines at equal density) is the darker panel."""
    na_each, li_each = _panels(capsys, tmp_path, "each")
    na_shared, li_shared = _panels(capsys, tmp_path, "shared")
    assert li_shared < 0.8 * na_shared
    assert li_each > li_shared
    assert abs(li_each - na_each) < 0.25 * na_each
