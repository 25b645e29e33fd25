#!/usr/bin/env python3
"""The 3-D fit figures of docs/fitting.md: meshes shipped in pybullet_data sampled to 2 000
points (seed 0), each fitted with a superquadric (and a spherical product where the mesh is a
closed star-shaped surface), drawn over the points, and the certified grasps of the
superquadric fit drawn on the data in its own (world) frame.

    python scripts/fit_figures.py [--out docs/figures]

``tests/test_fit3d.py::test_fit_figures_regenerate`` runs :func:`make_figures` the same way
into a temporary directory (it needs pybullet_data, trimesh and matplotlib).
"""

from __future__ import annotations

import argparse
import os
import warnings
from pathlib import Path

import antipodal as ap

#: (pybullet_data file, figure stem, whether a spherical product is fitted too)
MESHES = [("duck_vhacd.obj", "duck", False), ("soccerball.obj", "soccerball", True),
          ("random_urdfs/009/009.obj", "random009", False)]


def make_figures(out: os.PathLike[str] | str, count: int = 2000) -> list[Path]:
    """Writes the figures into ``out``; returns the files written."""
    import matplotlib

    matplotlib.use("Agg")
    import pybullet_data

    from antipodal.plotting3d import save_fit_figure_3d, save_grasps_on_data_figure

    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    written = []
    for name, stem, product in MESHES:
        pts = ap.read_points(os.path.join(pybullet_data.getDataPath(), name), count=count, seed=0)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", ap.FitWarning)
            fit = ap.fit_superquadric(pts)
            written.append(save_fit_figure_3d(fit, pts, out / f"fit3d-{stem}-superquadric.png"))
            res = ap.find_grasps(fit.object, mu=0.5, gamma=0.2, method="certified", pose=fit.pose)
            written.append(save_grasps_on_data_figure(fit.object, fit.pose, res, out / f"grasps3d-{stem}.png", pts))
            if product:
                sp = ap.fit_spherical_product(pts)
                written.append(save_fit_figure_3d(sp, pts, out / f"fit3d-{stem}-spherical-product.png"))
    return written


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--out", default=str(Path(__file__).resolve().parent.parent / "docs" / "figures"))
    args = p.parse_args()
    for f in make_figures(args.out):
        print(f"wrote {f}")


if __name__ == "__main__":
    main()
