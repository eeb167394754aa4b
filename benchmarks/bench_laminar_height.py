"""How much of a seeded laminar flame's image is lost through the volume's top face, against the box height.

For each metal the flame is built once in a tall reference box (``--ref`` flame lengths, default 4 L_f) at a fixed
voxel size (the lineup's default: 1.5 L_f / 48 cells), its medium (spectral tables) built once, and the same side
view rendered through the reference box and through the box cut at each height H (the grid's lower H / dz cells,
so the voxels are identical).  Printed per metal and height:

* ``lost``: 1 - sum(Y_cut) / sum(Y_ref), the fraction of the image's luminance lost by cutting the box at H;
* ``edge``: the brightest pixel of the image rows within two voxels below the top face, over the image's brightest
  pixel (how visible the flat cut is);
* ``png edge / peak``: the same rows' largest 8-bit sRGB value of the displayed image (default display: the viewer
  adapted to the cut image's flame), and the image's largest.

Usage: ``python benchmarks/bench_laminar_height.py [Li Na ...] [--ref 4]`` (defaults: the lineup's metals).
"""

from __future__ import annotations

import argparse
import os
import time

import numpy as np

from flamespec.render.assemble import build_medium
from flamespec.render.camera import auto_camera
from flamespec.render.laminar_flames import seeded_flame
from flamespec.render.pipeline import display
from flamespec.transport.grid import GridSpec
from flamespec.transport.march import render_image
from flamespec.transport.medium import Medium

L_F = 0.05           # default flame length [m]
CELLS_PER_1P5 = 48   # the lineup's default resolution over the old 1.5 L_f box
CUTS = (1.5, 2.0, 2.5, 3.0, 3.5)


def measure(metal: str, ref: float, width: int = 48, height: int = 192):
    dz = 1.5 * L_F / CELLS_PER_1P5
    n_ref = int(round(ref * L_F / dz))
    t0 = time.process_time()
    vol = seeded_flame(metal, CELLS_PER_1P5, height=ref * L_F)   # resolution: cells per 1.5 L_f
    assert vol.shape[2] == n_ref
    t_vol = time.process_time() - t0
    t0 = time.process_time()
    med, spectra = build_medium(vol)
    t_tab = time.process_time() - t0
    cam = auto_camera(vol, width, height)
    t0 = time.process_time()
    Y_ref = spectra.radiance_to_XYZ(render_image(med, cam, progress=False), "spectral")[..., 1]
    t_march = time.process_time() - t0
    rows = []
    for h in CUTS:
        k = int(round(h * L_F / dz))
        g = med.grid
        hi = np.array(g.bounds_max, dtype=float)
        hi[2] = g.bounds_min[2] + k * dz
        cut = Medium(GridSpec(g.bounds_min, hi, (g.shape[0], g.shape[1], k)),
                     np.ascontiguousarray(med.temperature[..., :k]),
                     np.ascontiguousarray(med.weights[..., :k]), med.tables)
        XYZ = spectra.radiance_to_XYZ(render_image(cut, cam, progress=False), "spectral")
        Y = XYZ[..., 1]
        rgb = np.round(255 * display(XYZ))
        # image rows of the top face: project z = H and z = H - 2 dz at the flame axis (y = 0) through the camera
        z_img = _row_of(cam, hi[2]), _row_of(cam, hi[2] - 2 * dz)
        top = slice(min(z_img), max(z_img) + 1)
        edge = Y[top].max() / Y.max()
        T_top = float(med.temperature[..., k - 1].max())
        rows.append((h, 1.0 - Y.sum() / Y_ref.sum(), edge, int(rgb[top].max()), int(rgb.max()), T_top))
    return rows, (t_vol, t_tab, t_march), vol.shape


def _row_of(cam, z: float) -> int:
    """Image row (0 = top) of the point (0, 0, z) seen by the auto camera (looking along +y, up = z)."""
    p = np.asarray(cam.position, dtype=float)
    la = np.asarray(cam.look_at, dtype=float)
    d = np.linalg.norm(la - p)
    half = d * np.tan(np.deg2rad(cam.fov_y_deg) / 2.0)   # half of the image height at the look-at plane
    v = (z - la[2]) / half                              # -1 (bottom) .. 1 (top)
    return int(np.clip(round((1.0 - v) * 0.5 * cam.height - 0.5), 0, cam.height - 1))


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("metals", nargs="*", default=["Li", "Na", "K", "Ca", "Sr", "Ba", "Cu", "B"])
    ap.add_argument("--ref", type=float, default=4.0, help="reference box height in flame lengths")
    a = ap.parse_args(argv)
    print(f"# reference box {a.ref} L_f, voxel 1.5 L_f / {CELLS_PER_1P5}; load {os.getloadavg()[0]:.1f}")
    print("metal | H/L_f | lost | edge/peak | png edge / peak | T_max top layer [K]")
    for m in a.metals:
        rows, (tv, tt, tm), shape = measure(m, a.ref)
        for h, lost, edge, pe, pp, T in rows:
            print(f"{m} | {h:.1f} | {lost:.3e} | {edge:.3e} | {pe} / {pp} | {T:.0f}", flush=True)
        print(f"# {m}: grid {shape}, CPU volume {tv:.1f} s, tables {tt:.1f} s, march {tm:.1f} s; "
              f"load {os.getloadavg()[0]:.1f}", flush=True)


if __name__ == "__main__":
    main()
