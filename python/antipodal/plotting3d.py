"""The 3-D figures: a surface with its critical chords (the paper's Figs. 7-8), a fitted
surface over its points, and the grasps of a fit drawn on the original data in its frame.

Chords are coloured by kind (as in :mod:`antipodal.plotting`), solid for squeezing, dashed for
expanding, dotted when neither; contact points are marked and the outward normals drawn.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import TYPE_CHECKING, Any, Union

import numpy as np

from . import _optional
from .plotting import KIND_COLORS, KIND_MARKERS, kind_handles, status_text
from .results import GraspResult
from .surfaces import Surface3D

if TYPE_CHECKING:
    from matplotlib.figure import Figure

__all__ = [
    "draw_fingers_3d",
    "draw_surface",
    "save_fit_figure_3d",
    "save_grasps_on_data_figure",
    "save_surface_figure",
    "save_surface_plan_figure",
    "surface_figure",
]


def _pyplot() -> Any:
    return _optional.pyplot()


def _grid(obj: Surface3D, pose: Any = None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The surface's parameter grid, mapped by ``pose`` (object frame to data frame) if given."""
    x, y, z = obj.grid()
    if pose is None:
        return x, y, z
    w = pose.apply(np.stack([x, y, z], axis=-1))
    return w[..., 0], w[..., 1], w[..., 2]


def draw_surface(ax: Any, obj: Surface3D, res: GraspResult, normals: bool = True, pose: Any = None,
                 data: Any = None) -> None:
    """The surface (translucent), every critical chord, its contacts and normals.

    Parameters
    ----------
    ax : matplotlib 3-D Axes
        Where to draw.
    obj : SphericalProduct or Superquadric
        The object searched.
    res : GraspResult
        Its result (in the data's frame when ``pose`` is given: ``res.in_frame(pose)``).
    normals : bool, optional
        Draw the outward normals at the contacts (default True).
    pose : Pose, optional
        Draw the surface in the data's frame.
    data : array_like, shape (k, 3), optional
        Points drawn as a light scatter (the original data).
    """
    x, y, z = _grid(obj, pose)
    if data is not None:
        d = np.asarray(data, dtype=float)
        d = d[:: max(1, len(d) // 1500)]
        ax.scatter(d[:, 0], d[:, 1], d[:, 2], s=1.5, color="#555555", alpha=0.35, depthshade=False, label="data")
    ax.plot_surface(x, y, z, color="#c9d6e3", alpha=0.35, linewidth=0.2, edgecolor="#8fa3b8", shade=True, zorder=1)
    span = float(max(np.ptp(x), np.ptp(y), np.ptp(z)))
    for c in res.critical_points:
        color = KIND_COLORS.get(c.kind, "black")
        style = "--" if c.grasp == "expanding" else (":" if c.grasp is None else "-")
        p = c.points
        ax.plot(p[:, 0], p[:, 1], p[:, 2], ls=style, color=color, lw=2.0 if c.force_closure else 1.0, zorder=5)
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
    from matplotlib.ticker import MaxNLocator

    for axis in (ax.xaxis, ax.yaxis, ax.zaxis):  # few, small ticks: the default ones overlap
        axis.set_major_locator(MaxNLocator(nbins=4))
    ax.tick_params(labelsize=7, pad=0)
    ax.set_xlabel("x", labelpad=-2)
    ax.set_ylabel("y", labelpad=-2)
    ax.set_zlabel("z", labelpad=-2)
    handles, _ = ax.get_legend_handles_labels()
    ax.legend(handles=kind_handles(res.critical_points, 6.0) + handles, loc="upper left", fontsize=8, framealpha=0.85)


def surface_figure(obj: Surface3D, res: GraspResult) -> Figure:
    """The 3-D figure (two viewpoints, like the paper's Figs. 7 and 8), titled with the counts, the
    Morse sum and what the search proved (:func:`antipodal.plotting.status_text`).

    Parameters
    ----------
    obj : SphericalProduct or Superquadric
        The object searched.
    res : GraspResult
        Its result.

    Returns
    -------
    matplotlib.figure.Figure
        The figure (close it with ``matplotlib.pyplot.close`` when done).

    Raises
    ------
    MissingDependencyError
        (an ``ImportError``) Without matplotlib: ``pip install 'antipodal[plot]'``.
    """
    plt = _pyplot()
    fig: Figure = plt.figure(figsize=(11, 5.2))
    for k, (elev, azim) in enumerate(((22, -60), (8, 35))):
        ax = fig.add_subplot(1, 2, k + 1, projection="3d")
        draw_surface(ax, obj, res, normals=(k == 0))
        ax.view_init(elev=elev, azim=azim)
    counts = ", ".join(f"{res.count(kd)} {kd}" for kd in ("min", "saddle", "max", "degenerate") if res.count(kd))
    fig.suptitle(f"{len(res.critical_points)} critical pairs ({counts or 'none'}); Morse sum {res.morse_sum}, "
                 f"{status_text(res)}; mu = {res.mu:g}", fontsize=10)
    fig.tight_layout()
    return fig


def _save(fig: Any, path: Union[str, os.PathLike[str]]) -> Path:
    fig.tight_layout()
    out = Path(os.fspath(path))
    fig.savefig(out, dpi=110)
    _pyplot().close(fig)
    return out


def save_fit_figure_3d(fit: Any, data: Any, path: Union[str, os.PathLike[str]]) -> Path:
    """The fitted surface (in the data's frame) over its points, from two viewpoints: inliers
    grey, outliers (``fit.details["inliers"]`` false) red; the errors in the title.

    Parameters
    ----------
    fit : Fit
        A surface fit (:func:`antipodal.fit_superquadric` or :func:`antipodal.fit_spherical_product`).
    data : array_like, shape (k, 3)
        The points it was fitted to; without a ``details["inliers"]`` mask of length k, all
        are drawn as inliers.
    path : str or path
        The image file.

    Returns
    -------
    Path
        The file written.

    Raises
    ------
    MissingDependencyError
        (an ``ImportError``) Without matplotlib: ``pip install 'antipodal[plot]'``.
    """
    plt = _pyplot()
    pts = np.asarray(data, dtype=float)
    inl = np.asarray(fit.details.get("inliers", np.ones(len(pts), dtype=bool)), dtype=bool)
    if inl.shape != (len(pts),):
        inl = np.ones(len(pts), dtype=bool)
    x, y, z = _grid(fit.object, fit.pose)
    fig: Figure = plt.figure(figsize=(11, 5.2))
    step = max(1, len(pts) // 2500)
    for k, (elev, azim) in enumerate(((22, -60), (8, 35))):
        ax = fig.add_subplot(1, 2, k + 1, projection="3d")
        ax.plot_surface(x, y, z, color="#9ecae1", alpha=0.35, linewidth=0.2, edgecolor="#6b8fb0", shade=True)
        a, b = pts[inl][::step], pts[~inl]
        ax.scatter(a[:, 0], a[:, 1], a[:, 2], s=2, color="#333333", depthshade=False, label=f"{int(inl.sum())} inliers")
        if len(b):
            ax.scatter(b[:, 0], b[:, 1], b[:, 2], s=4, color="#d62728", depthshade=False, label=f"{len(b)} outliers")
        allp = np.vstack([pts[inl], np.stack([x.ravel(), y.ravel(), z.ravel()], axis=1)])
        lo, hi = allp.min(axis=0), allp.max(axis=0)
        ax.set_xlim(lo[0], hi[0])
        ax.set_ylim(lo[1], hi[1])
        ax.set_zlim(lo[2], hi[2])
        ax.set_box_aspect(tuple(np.maximum(hi - lo, 1e-9)))
        ax.view_init(elev=elev, azim=azim)
        if k == 0:
            ax.legend(loc="upper left", fontsize=8)
    kind = type(fit.object).__name__
    fig.suptitle(f"{kind} fit: Chamfer {fit.chamfer:.3g} ({100 * fit.chamfer_relative:.2g} % of size), Hausdorff "
                 f"{fit.hausdorff:.3g} ({100 * fit.hausdorff_relative:.2g} %), RMS {fit.rms:.3g}; coverage "
                 f"{100 * fit.details.get('coverage', 1.0):.0f} %", fontsize=10)
    return _save(fig, path)


def save_grasps_on_data_figure(obj: Surface3D, pose: Any, res: GraspResult, path: Union[str, os.PathLike[str]],
                               data: Any = None) -> Path:
    """The grasps of a fitted object drawn in the data's (world) frame over the original points:
    ``res`` in the data's frame (``find_grasps(obj, pose=pose)``), ``data`` (k, 3) or None.

    Parameters
    ----------
    obj : SphericalProduct or Superquadric
        The fitted object, in its own frame.
    pose : Pose
        Maps the object's frame onto the data's (``fit.pose``).
    res : GraspResult
        The grasps, in the data's frame.
    path : str or path
        The image file.
    data : array_like, shape (k, 3), optional
        The original points, drawn as a light scatter.

    Returns
    -------
    Path
        The file written.

    Raises
    ------
    MissingDependencyError
        (an ``ImportError``) Without matplotlib: ``pip install 'antipodal[plot]'``.
    """
    plt = _pyplot()
    fig: Figure = plt.figure(figsize=(11, 5.2))
    for k, (elev, azim) in enumerate(((22, -60), (8, 35))):
        ax = fig.add_subplot(1, 2, k + 1, projection="3d")
        draw_surface(ax, obj, res, normals=(k == 0), pose=pose, data=data)
        ax.view_init(elev=elev, azim=azim)
    fig.suptitle(f"{len(res.critical_points)} critical pairs in the data's frame; Morse sum {res.morse_sum}, "
                 f"{status_text(res)}; mu = {res.mu:g}", fontsize=10)
    return _save(fig, path)


def save_surface_figure(obj: Surface3D, res: GraspResult, path: Union[str, os.PathLike[str]]) -> Path:
    """Writes the 3-D figure (:func:`surface_figure`: two viewpoints, like the paper's Figs. 7 and 8).

    Parameters
    ----------
    obj : SphericalProduct or Superquadric
        The object searched.
    res : GraspResult
        Its result.
    path : str or path
        The image file.

    Returns
    -------
    Path
        The file written.

    Raises
    ------
    MissingDependencyError
        (an ``ImportError``) Without matplotlib: ``pip install 'antipodal[plot]'``.
    """
    fig = surface_figure(obj, res)
    out = Path(os.fspath(path))
    fig.savefig(out, dpi=110)
    _pyplot().close(fig)
    return out


def _frame(axis: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Two unit vectors completing ``axis`` to an orthonormal frame."""
    a = axis / np.linalg.norm(axis)
    e = np.zeros(3)
    e[int(np.argmin(np.abs(a)))] = 1.0
    u = np.cross(a, e)
    u /= np.linalg.norm(u)
    return u, np.cross(a, u)


def draw_fingers_3d(ax: Any, plan: Any, feasible_only: bool = False) -> None:
    """Both fingers of every force-closure grasp of a 3-D plan: the fingertip (a ball, or a square
    pad on the tangent plane) and the body (a cylinder along the finger axis), green when the grasp
    is feasible, red when not.

    Parameters
    ----------
    ax : matplotlib 3-D Axes
        Where to draw.
    plan : Plan
        A 3-D plan.
    feasible_only : bool, optional
        Draw only the feasible grasps (default False).
    """
    th = np.linspace(0.0, 2.0 * np.pi, 24)
    ph = np.linspace(0.0, np.pi, 12)
    for g in plan.grasps:
        if not g.force_closure or (feasible_only and not g.feasible):
            continue
        color = "tab:green" if g.feasible else "tab:red"
        for f in g.fingers:
            c = np.asarray(f["tip_center"], dtype=float)
            n = np.asarray(f["normal"], dtype=float)
            if plan.gripper.box is None:
                r = float(plan.gripper.radius)
                x = c[0] + r * np.outer(np.cos(th), np.sin(ph))
                y = c[1] + r * np.outer(np.sin(th), np.sin(ph))
                z = c[2] + r * np.outer(np.ones_like(th), np.cos(ph))
                ax.plot_surface(x, y, z, color=color, alpha=0.4, linewidth=0, shade=True, zorder=7)
            else:
                w, t = plan.gripper.box
                u, v = _frame(n)
                for s in (-0.5 * t, 0.5 * t):
                    q = np.array([c + s * n + 0.5 * w * (a * u + b * v)
                                  for a, b in ((-1, -1), (1, -1), (1, 1), (-1, 1), (-1, -1))])
                    ax.plot(q[:, 0], q[:, 1], q[:, 2], color=color, lw=1.2, zorder=7)
            length = float(f["body_length"])
            if length > 0:
                a = np.asarray(f["axis"], dtype=float)
                s0 = np.asarray(f["body_start"], dtype=float)
                rb = 0.5 * float(f["body_width"])
                u, v = _frame(a)
                h = np.array([0.0, length])
                ring = rb * (np.outer(np.cos(th), u) + np.outer(np.sin(th), v))
                pts = s0[None, None, :] + ring[:, None, :] + h[None, :, None] * a[None, None, :]
                ax.plot_surface(pts[..., 0], pts[..., 1], pts[..., 2], color=color, alpha=0.15, linewidth=0,
                                shade=True, zorder=7)


def save_surface_plan_figure(obj: Surface3D, plan: Any, path: Union[str, os.PathLike[str]]) -> Path:
    """Writes the 3-D figure of :func:`save_surface_figure` with the fingers of every
    force-closure grasp drawn (green feasible, red blocked or out of reach).

    Parameters
    ----------
    obj : SphericalProduct or Superquadric
        The object planned.
    plan : Plan
        Its plan.
    path : str or path
        The image file.

    Returns
    -------
    Path
        The file written.

    Raises
    ------
    MissingDependencyError
        (an ``ImportError``) Without matplotlib: ``pip install 'antipodal[plot]'``.
    """
    plt = _pyplot()
    fig: Figure = plt.figure(figsize=(11, 5.2))
    ends = [np.asarray(f["body_start"], dtype=float) + float(f["body_length"]) * np.asarray(f["axis"], dtype=float)
            for g in plan.grasps if g.force_closure for f in g.fingers]
    for k, (elev, azim) in enumerate(((22, -60), (8, 35))):
        ax = fig.add_subplot(1, 2, k + 1, projection="3d")
        draw_surface(ax, obj, plan.result, normals=False)
        draw_fingers_3d(ax, plan)
        if ends:
            e = np.array(ends)
            lo = np.minimum(np.array([ax.get_xlim()[0], ax.get_ylim()[0], ax.get_zlim()[0]]), e.min(axis=0))
            hi = np.maximum(np.array([ax.get_xlim()[1], ax.get_ylim()[1], ax.get_zlim()[1]]), e.max(axis=0))
            ax.set_xlim(lo[0], hi[0])
            ax.set_ylim(lo[1], hi[1])
            ax.set_zlim(lo[2], hi[2])
            ax.set_box_aspect(tuple(np.maximum(hi - lo, 1e-9)))
        ax.view_init(elev=elev, azim=azim)
    fc = sum(1 for g in plan.grasps if g.force_closure)
    fig.suptitle(f"{len(plan.feasible)} feasible of {fc} force-closure grasps (fingers: green feasible, red not); "
                 f"mu = {plan.result.mu:g}, tessellation error <= {plan.error_bound:.2g}", fontsize=10)
    fig.tight_layout()
    out = Path(os.fspath(path))
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return out
