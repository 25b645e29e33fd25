"""The 3-D figure (the paper's Figs. 7-8): a surface with its critical chords.

Chords are coloured by kind (as in :mod:`antipodal.plotting`), solid for squeezing, dashed for
expanding, dotted when neither; contact points are marked and the outward normals drawn.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import TYPE_CHECKING, Any, Union

import numpy as np

from .plotting import KIND_COLORS, KIND_MARKERS
from .results import GraspResult
from .surfaces import Surface3D

if TYPE_CHECKING:
    from matplotlib.figure import Figure

__all__ = ["draw_surface", "save_surface_figure"]


def _pyplot() -> Any:
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    return plt


def draw_surface(ax: Any, obj: Surface3D, res: GraspResult, normals: bool = True) -> None:
    """The surface (translucent), every critical chord, its contacts and normals."""
    x, y, z = obj.grid()
    ax.plot_surface(x, y, z, color="#c9d6e3", alpha=0.35, linewidth=0.2, edgecolor="#8fa3b8", shade=True, zorder=1)
    span = float(max(np.ptp(x), np.ptp(y), np.ptp(z)))
    seen: set[str] = set()
    for c in res.critical_points:
        color = KIND_COLORS.get(c.kind, "black")
        style = "--" if c.grasp == "expanding" else (":" if c.grasp is None else "-")
        label = None
        if c.kind not in seen:
            seen.add(c.kind)
            label = c.kind
        p = c.points
        ax.plot(p[:, 0], p[:, 1], p[:, 2], ls=style, color=color, lw=2.0 if c.force_closure else 1.0, zorder=5,
                label=label)
        ax.scatter(p[:, 0], p[:, 1], p[:, 2], color=color, marker=KIND_MARKERS.get(c.kind, "o"), s=28,
                   edgecolors="black", linewidths=0.4, depthshade=False, zorder=6)
        if normals:
            q = c.normals * 0.12 * span
            ax.quiver(p[:, 0], p[:, 1], p[:, 2], q[:, 0], q[:, 1], q[:, 2], color=color, lw=0.8)
    for k, f in enumerate(res.families):
        for s in getattr(f, "samples", []):
            p = np.asarray(s["points"], dtype=float)
            ax.plot(p[:, 0], p[:, 1], p[:, 2], color="#d6278a", lw=0.8, alpha=0.6,
                    label="degenerate family" if k == 0 and s is f.samples[0] else None)
    pad = 0.15 * span  # room for the normal arrows
    lo = np.array([x.min(), y.min(), z.min()]) - pad
    hi = np.array([x.max(), y.max(), z.max()]) + pad
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_zlim(lo[2], hi[2])
    ax.set_box_aspect(tuple(np.maximum(hi - lo, 1e-9)))
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    ax.set_zlabel("z")
    ax.legend(loc="upper left", fontsize=8, framealpha=0.85)


def save_surface_figure(obj: Surface3D, res: GraspResult, path: Union[str, os.PathLike[str]]) -> Path:
    """Writes the 3-D figure (two viewpoints, like the paper's Figs. 7 and 8) to ``path``."""
    plt = _pyplot()
    fig: Figure = plt.figure(figsize=(11, 5.2))
    for k, (elev, azim) in enumerate(((22, -60), (8, 35))):
        ax = fig.add_subplot(1, 2, k + 1, projection="3d")
        draw_surface(ax, obj, res, normals=(k == 0))
        ax.view_init(elev=elev, azim=azim)
    counts = ", ".join(f"{res.count(kd)} {kd}" for kd in ("min", "saddle", "max", "degenerate") if res.count(kd))
    fig.suptitle(f"{len(res.critical_points)} critical pairs ({counts or 'none'}); Morse sum {res.morse_sum}, "
                 f"certified {res.certified}; mu = {res.mu:g}", fontsize=10)
    fig.tight_layout()
    out = Path(os.fspath(path))
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return out
