"""The paper's figures (matplotlib, Agg backend; imported only when a figure is drawn).

- :func:`draw_object` (Fig. 4): the object with every critical chord, coloured by kind, dashed
  when expanding, contact points marked, outward normals as arrows, families as shaded bands;
- :func:`draw_regions` (Fig. 5): the force-closure regions F- and F+ in the contact space at mu,
  from the exact box classification ``curve.region_boxes(mu, depth)``, critical points marked;
- :func:`draw_energy` (Fig. 6): the energy landscape E(u1, u2) with the critical points.

:func:`write_figures` writes all three for an object and its :class:`GraspResult`.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any, Union

import numpy as np

from . import _optional
from ._curve import BSplineCurve
from .errors import AntipodalError
from .results import Family, GraspResult

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure
    from matplotlib.lines import Line2D

__all__ = [
    "KIND_COLORS",
    "draw_object",
    "draw_regions",
    "draw_energy",
    "save_object_figure",
    "save_regions_figure",
    "save_energy_figure",
    "write_figures",
    "draw_fit",
    "save_fit_figure",
]

KIND_COLORS = {"max": "#d62728", "saddle": "#2ca02c", "min": "#1f77b4", "degenerate": "#7f7f7f"}
KIND_MARKERS = {"max": "^", "saddle": "X", "min": "o", "degenerate": "s"}
KIND_ORDER = ("max", "saddle", "min", "degenerate")
# F- (squeezing) blues, F+ (expanding) oranges: (inside, straddling); the straddling boxes are a
# darker shade, drawn with an outline so that they show
REGION_COLORS = {"squeezing": ("#4a7fb5", "#0b2f57"), "expanding": ("#e08a3c", "#9a3d00")}

Obj = Union[BSplineCurve, Sequence[BSplineCurve]]


def _pyplot() -> Any:
    return _optional.pyplot()


def _pieces(obj: Obj) -> list[BSplineCurve]:
    return [obj] if isinstance(obj, BSplineCurve) else list(obj)


def _sample(curve: BSplineCurve, per_segment: int = 64) -> np.ndarray:
    lo, hi = curve.domain
    u = np.linspace(lo, hi, curve.n_segments * per_segment + 1)
    if curve.closed:
        u[-1] = lo  # close the loop exactly
    return curve.evaluate(u)


def _families(res: GraspResult) -> list[Family]:
    """The planar families (a 2-D result holds no other kind)."""
    return [f for f in res.families if isinstance(f, Family)]


def _scale(pieces: list[BSplineCurve]) -> float:
    pts = np.vstack([_sample(p, 8) for p in pieces])
    return float(np.linalg.norm(pts.max(axis=0) - pts.min(axis=0)))


def draw_object(ax: Axes, obj: Obj, res: GraspResult, normals: bool = True) -> None:
    """Fig. 4: the object, its critical chords, contact points, normals and families.

    Chords are coloured by kind (:data:`KIND_COLORS`), solid when squeezing, dashed when
    expanding, dotted when neither; families are shaded bands.

    Parameters
    ----------
    ax : matplotlib Axes
        Where to draw.
    obj : BSplineCurve or list of BSplineCurve
        The object searched.
    res : GraspResult
        Its result.
    normals : bool, optional
        Draw the outward normals at the contacts (default True).
    """
    pieces = _pieces(obj)
    scale = _scale(pieces)
    for k, p in enumerate(pieces):
        xy = _sample(p)
        ax.plot(xy[:, 0], xy[:, 1], color="black", lw=1.6, zorder=2, label="object" if k == 0 else None)
        cp = p.control_points
        cp = np.vstack([cp, cp[:1]]) if p.closed else cp
        ax.plot(cp[:, 0], cp[:, 1], color="0.65", lw=0.7, ls=":", marker=".", ms=3, zorder=1,
                label="control polygon" if k == 0 else None)
        if not p.closed:
            ends = p.evaluate(np.array(p.domain))
            ax.plot(ends[:, 0], ends[:, 1], "|", color="black", ms=9, zorder=2)

    for k, f in enumerate(_families(res)):
        s = f.samples if len(f.samples) >= 2 else np.vstack([f.start_params, f.end_params])
        a = pieces[f.pieces[0]].evaluate(s[:, 0])
        b = pieces[f.pieces[1]].evaluate(s[:, 1])
        band = np.vstack([a, b[::-1]])
        ax.fill(band[:, 0], band[:, 1], color="#d6278a", alpha=0.25, lw=0, zorder=1.5,
                label="family (arc of critical chords)" if k == 0 else None)
        for ends in (f.start_points, f.end_points):
            ax.plot(ends[:, 0], ends[:, 1], color="#d6278a", lw=1.0, zorder=1.6)

    for c in res.critical_points:
        color = KIND_COLORS.get(c.kind, "black")
        style = "--" if c.grasp == "expanding" else (":" if c.grasp is None else "-")
        fc = c.force_closure and not c.excluded
        ax.plot(c.points[:, 0], c.points[:, 1], ls=style, color=color, lw=1.8 if fc else 1.0,
                alpha=1.0 if fc else 0.5, zorder=3)
        ax.plot(c.points[:, 0], c.points[:, 1], ls="none", marker=KIND_MARKERS.get(c.kind, "o"), color=color,
                mec="black", mew=0.5, ms=7, zorder=4)
        if normals:
            ax.quiver(c.points[:, 0], c.points[:, 1], c.normals[:, 0], c.normals[:, 1], color=color,
                      angles="xy", scale_units="xy", scale=1.0 / (0.07 * scale), width=0.004, zorder=3.5)
    texts = []
    gmax, gmin = res.global_max, res.global_min
    labels = [(gmax, "global max"), (gmin, "global min")]
    if gmax is not None and gmax is gmin:
        labels = [(gmax, "global max = global min")]
    for best, text in labels:
        if best is not None:  # the label sits beyond the arrow at finger 1, on the side it points to
            n = best.normals[0]
            at = best.points[0] + 0.08 * scale * n
            ha = "left" if n[0] > 0.5 else ("right" if n[0] < -0.5 else "center")
            va = "bottom" if n[1] > 0.5 else ("top" if n[1] < -0.5 else "center")
            texts.append(ax.annotate(text, tuple(at), ha=ha, va=va, fontsize=8, zorder=5,
                                     color=KIND_COLORS.get(best.kind, "black"),
                                     bbox={"boxstyle": "round,pad=0.2", "fc": "white", "ec": "none", "alpha": 0.8}))
    ax.set_aspect("equal", adjustable="datalim")
    ax.margins(0.08)
    ax.grid(True, lw=0.3, alpha=0.5)
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    from matplotlib.lines import Line2D

    handles, _ = ax.get_legend_handles_labels()
    handles += kind_handles(res.critical_points)
    if any(c.grasp == "expanding" for c in res.critical_points):
        handles.append(Line2D([], [], color="0.3", ls="--", label="expanding grasp"))
    # beside the axes, so that it covers nothing (a family, a chord or a label)
    ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0, fontsize=8)
    fit_texts(ax, texts)


def kind_handles(points: Sequence[Any], marker_size: float = 7.0) -> list[Line2D]:
    """One legend entry per kind present: the kind's line with its contact marker."""
    from matplotlib.lines import Line2D

    kinds = {c.kind for c in points}
    return [Line2D([], [], color=KIND_COLORS[k], lw=1.8, marker=KIND_MARKERS[k], mec="black", mew=0.5, ms=marker_size,
                   label=k) for k in KIND_ORDER if k in kinds]


def fit_texts(ax: Axes, texts: Sequence[Any]) -> None:
    """Grows the axes' data limits until every text in ``texts`` lies inside the axes (a label
    anchored near the object's border can otherwise fall outside them). The texts' extents join
    the data limits, so the equal aspect and the margins still apply."""
    if not texts:
        return
    fig = ax.figure
    for _ in range(5):
        fig.canvas.draw()
        box = ax.get_window_extent()
        ext = [t.get_window_extent() for t in texts]
        if all(e.x0 >= box.x0 and e.x1 <= box.x1 and e.y0 >= box.y0 and e.y1 <= box.y1 for e in ext):
            return
        inv = ax.transData.inverted()
        corners = np.vstack([inv.transform([(e.x0, e.y0), (e.x1, e.y1)]) for e in ext])
        ax.update_datalim(corners)
        ax.autoscale_view()


def contact_pad(n: float) -> float:
    """How far the contact-space figures show beyond the square [0, n]^2 (the torus is periodic):
    room for the markers on its border and for their periodic copies there."""
    return 0.04 * n


def periodic_copies(uv: np.ndarray, n: float) -> np.ndarray:
    """Every copy (u1 + i n, u2 + j n), i, j in {-1, 0, 1}, of the points ``uv`` (k, 2) that lies in
    the shown window [-pad, n + pad]^2 (a point near the square's border has copies across it)."""
    pad = contact_pad(n)
    pts = np.asarray(uv, dtype=float).reshape(-1, 2)
    shifts = np.array([(i, j) for i in (-1, 0, 1) for j in (-1, 0, 1)], dtype=float) * n
    out = (pts[:, None, :] + shifts[None, :, :]).reshape(-1, 2)
    inside = np.all((out >= -pad) & (out <= n + pad), axis=1)
    return out[inside]


def _mark_contact_space(ax: Axes, res: GraspResult, n: float) -> None:
    """Critical points at (u1, u2) (filled) and at the swapped (u2, u1) (hollow), each with its
    periodic copies in the window (:func:`periodic_copies`)."""
    for kind in KIND_ORDER:
        pts = np.array([c.params for c in res.critical_points if c.kind == kind]).reshape(-1, 2)
        if not len(pts):
            continue
        color, marker = KIND_COLORS[kind], KIND_MARKERS[kind]
        filled, hollow = periodic_copies(pts, n), periodic_copies(pts[:, ::-1], n)
        ax.scatter(filled[:, 0], filled[:, 1], marker=marker, s=60, c=color, edgecolors="black", linewidths=0.6,
                   zorder=5, label=f"{kind} ({len(pts)})", gid=f"critical-{kind}")
        ax.scatter(hollow[:, 0], hollow[:, 1], marker=marker, s=60, facecolors=(1.0, 1.0, 1.0, 0.75), edgecolors=color,
                   linewidths=1.5, zorder=5, gid=f"critical-{kind}-swapped")
    label: str | None = f"family ({len(res.families)})"
    shifts = [(i * n, j * n) for i in (-1, 0, 1) for j in (-1, 0, 1)]
    for f in _families(res):
        s = f.samples if len(f.samples) >= 2 else np.vstack([f.start_params, f.end_params])
        for run in _contact_runs(s, n):
            for dx, dy in shifts:  # the axes clip the copies to the window
                ax.plot(run[:, 0] + dx, run[:, 1] + dy, color="#d6278a", lw=2.5, zorder=4, label=label)
                label = None
                ax.plot(run[:, 1] + dx, run[:, 0] + dy, color="#d6278a", lw=2.5, alpha=0.5, zorder=4)


def _contact_runs(samples: np.ndarray, n: float) -> list[np.ndarray]:
    """A family's samples wrapped to [0, n), ordered u1 > u2, cut where they jump across the square."""
    s = np.mod(samples, n)
    s = np.where((s[:, 0] < s[:, 1])[:, None], s[:, ::-1], s)
    jumps = np.flatnonzero(np.max(np.abs(np.diff(s, axis=0)), axis=1) > 0.25 * n) + 1
    return [run for run in np.split(s, jumps) if len(run) >= 2]


def _contact_axes(ax: Axes, n: float) -> None:
    """The window [-pad, n + pad]^2 with the square [0, n]^2 outlined and the diagonal drawn."""
    from matplotlib.patches import Rectangle

    pad = contact_pad(n)
    ax.plot([-pad, n + pad], [-pad, n + pad], color="0.4", lw=0.8, ls="--", zorder=4)
    ax.add_patch(Rectangle((0.0, 0.0), n, n, fill=False, ec="0.2", lw=0.9, zorder=4.5))
    ax.set_xlim(-pad, n + pad)
    ax.set_ylim(-pad, n + pad)
    ax.set_xticks(np.arange(0, n + 1))
    ax.set_yticks(np.arange(0, n + 1))
    ax.set_aspect("equal")
    ax.set_xlabel("$u_1$")
    ax.set_ylabel("$u_2$")


def _closed_single(obj: Obj) -> BSplineCurve:
    pieces = _pieces(obj)
    if len(pieces) != 1 or not pieces[0].closed:
        raise AntipodalError("contact-space figures need one closed curve")
    return pieces[0]


def draw_regions(ax: Axes, curve: BSplineCurve, res: GraspResult, mu: float, depth: int = 7) -> None:
    """Fig. 5: the force-closure regions F- (squeezing) and F+ (expanding) at mu in contact space,
    from the exact box classification :meth:`BSplineCurve.region_boxes`, critical points marked.

    Parameters
    ----------
    ax : matplotlib Axes
        Where to draw.
    curve : BSplineCurve
        A closed curve.
    res : GraspResult
        Its result.
    mu : float
        The friction coefficient of the regions.
    depth : int, optional
        Subdivision depth of the classification (default 7).

    Raises
    ------
    AntipodalError
        For anything but one closed curve.
    """
    from matplotlib.collections import PolyCollection
    from matplotlib.patches import Patch

    boxes = curve.region_boxes(mu, depth)
    n = float(curve.n_segments)
    boxes = _window_boxes(boxes, n)
    handles: list[Any] = []
    for col, sense, sym in ((4, "squeezing", "$F^-$"), (5, "expanding", "$F^+$")):
        inside, edge = REGION_COLORS[sense]
        for state, color, what in ((1.0, inside, "inside"), (0.5, edge, "boundary (straddling boxes)")):
            sel = boxes[boxes[:, col] == state]
            if len(sel):
                x0, x1, y0, y1 = sel[:, 0], sel[:, 1], sel[:, 2], sel[:, 3]
                verts = np.stack([np.c_[x0, y0], np.c_[x1, y0], np.c_[x1, y1], np.c_[x0, y1]], axis=1)
                # straddling boxes are thin (a box's width at this depth): an outline of their own
                # colour keeps them visible at any resolution
                lw = 0.0 if state == 1.0 else 1.3
                ax.add_collection(PolyCollection(list(verts), facecolors=color, edgecolors=color, linewidths=lw,
                                                 zorder=1 if state == 1.0 else 1.2, gid=f"{sense}-{what.split()[0]}"))
                handles.append(Patch(color=color, label=f"{sym} {sense}: {what}"))
        if not np.any(boxes[:, col] > 0):
            handles.append(Patch(facecolor="white", edgecolor=inside, label=f"{sym} {sense}: empty at this $\\mu$"))
    _contact_axes(ax, n)
    ax.grid(True, lw=0.3, color="0.5", alpha=0.4)
    _mark_contact_space(ax, res, n)
    pts, labels = ax.get_legend_handles_labels()
    handles += pts
    ax.legend(handles, [str(h.get_label()) for h in handles[: len(handles) - len(pts)]] + labels, loc="upper left",
              bbox_to_anchor=(1.02, 1.0), fontsize=8, borderaxespad=0.0)
    ax.set_title(f"Force-closure regions, $\\mu$ = {mu:g} (filled: critical points $u_1 > u_2$, hollow: swapped;\n"
                 "the contact space is periodic: points near the border are marked again across it)", fontsize=9)


def _window_boxes(boxes: np.ndarray, n: float) -> np.ndarray:
    """The region boxes and their periodic copies that meet the window [-pad, n + pad]^2."""
    pad = contact_pad(n)
    out = []
    for i in (-1, 0, 1):
        for j in (-1, 0, 1):
            b = boxes.copy()
            b[:, 0:2] += i * n
            b[:, 2:4] += j * n
            keep = (b[:, 1] > -pad) & (b[:, 0] < n + pad) & (b[:, 3] > -pad) & (b[:, 2] < n + pad)
            out.append(b[keep])
    return np.vstack(out)


def draw_energy(fig: Figure, ax: Axes, curve: BSplineCurve, res: GraspResult, kappa: float = 1.0,
                resolution: int = 241) -> None:
    """Fig. 6: the grasping energy E(u1, u2) on the contact space, with the critical points.

    Parameters
    ----------
    fig : matplotlib Figure
        The figure (for the colour bar).
    ax : matplotlib Axes
        Where to draw.
    curve : BSplineCurve
        A closed curve.
    res : GraspResult
        Its result.
    kappa : float, optional
        Spring constant of E (default 1).
    resolution : int, optional
        Grid points per axis (default 241).
    """
    n = float(curve.n_segments)
    pad = contact_pad(n)
    u = np.linspace(-pad, n + pad, resolution)
    g1, g2 = np.meshgrid(u, u)
    e = curve.energy(np.mod(g1.ravel(), n), np.mod(g2.ravel(), n), kappa).reshape(g1.shape)
    cs = ax.contourf(g1, g2, e, levels=24, cmap="viridis", zorder=0)
    ax.contour(g1, g2, e, levels=cs.levels, colors="white", linewidths=0.3, alpha=0.5, zorder=0.5)
    fig.colorbar(cs, ax=ax, label=f"E = $\\kappa$/2 |p($u_1$) - p($u_2$)|$^2$,  $\\kappa$ = {kappa:g}", shrink=0.85)
    _contact_axes(ax, n)
    _mark_contact_space(ax, res, n)
    # below the axes: inside them it would cover part of the landscape
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.09), ncol=4, fontsize=8, frameon=False)
    ax.set_title("Grasping energy (filled: critical points $u_1 > u_2$, hollow: swapped;\n"
                 "the contact space is periodic: points near the border are marked again across it)", fontsize=9)


def _save(fig: Figure, path: Union[str, os.PathLike[str]]) -> Path:
    out = Path(path)
    if out.parent and not out.parent.exists():
        out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=130, bbox_inches="tight")
    _pyplot().close(fig)
    return out


def status_text(res: GraspResult) -> str:
    """What the result proves, in words: "certified (proved)" only for a completed proof (a
    subdivision or a symmetry reduction); a multistart is "not certified (multistart)", with what
    its Morse check said."""
    if res.proof.get("method") == "multistart":
        morse = "consistent" if res.morse_consistent else "fails"
        return f"not certified (multistart; Morse identity {morse})"
    return "certified (proved)" if res.certified else "not certified (the proof is incomplete)"


def _subtitle(res: GraspResult) -> str:
    cert = status_text(res)
    return (f"{len(res.critical_points)} critical points ({res.count('max')} max, {res.count('saddle')} saddle, "
            f"{res.count('min')} min), {len(res.families)} families, {len(res.grasps)} force-closure at "
            f"$\\mu$ = {res.mu:g}; {cert}, Morse sum {res.morse_sum}")


def save_object_figure(obj: Obj, res: GraspResult, path: Union[str, os.PathLike[str]]) -> Path:
    """Writes Fig. 4 (the object with its grasps).

    Parameters
    ----------
    obj : BSplineCurve or list of BSplineCurve
        The object searched.
    res : GraspResult
        Its result.
    path : str or path
        The image file (format from the extension; missing directories are made).

    Returns
    -------
    Path
        The file written.

    Raises
    ------
    MissingDependencyError
        (an ``ImportError``) Without matplotlib: ``pip install 'antipodal[plot]'``.
    """
    fig, ax = _pyplot().subplots(figsize=(7.5, 7.0))
    draw_object(ax, obj, res)
    ax.set_title("Antipodal grasps (solid: squeezing, dashed: expanding, dotted: neither)\n" + _subtitle(res),
                 fontsize=9)
    return _save(fig, path)


def save_regions_figure(curve: BSplineCurve, res: GraspResult, path: Union[str, os.PathLike[str]],
                        depth: int = 7) -> Path:
    """Writes Fig. 5 (the force-closure regions at the result's mu).

    Parameters
    ----------
    curve : BSplineCurve
        A closed curve.
    res : GraspResult
        Its result.
    path : str or path
        The image file.
    depth : int, optional
        Subdivision depth of the classification (default 7).

    Returns
    -------
    Path
        The file written.

    Raises
    ------
    MissingDependencyError
        (an ``ImportError``) Without matplotlib: ``pip install 'antipodal[plot]'``.
    """
    fig, ax = _pyplot().subplots(figsize=(9.5, 6.5))
    draw_regions(ax, curve, res, res.mu, depth)
    return _save(fig, path)


def save_energy_figure(curve: BSplineCurve, res: GraspResult, path: Union[str, os.PathLike[str]]) -> Path:
    """Writes Fig. 6 (the energy landscape).

    Parameters
    ----------
    curve : BSplineCurve
        A closed curve.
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
    fig, ax = _pyplot().subplots(figsize=(8.0, 6.5))
    draw_energy(fig, ax, curve, res, res.kappa)
    return _save(fig, path)


def write_figures(obj: Obj, res: GraspResult, out_dir: Union[str, os.PathLike[str]]) -> list[Path]:
    """Writes the object figure, and for one closed curve the region and energy figures too.

    Parameters
    ----------
    obj : BSplineCurve or list of BSplineCurve
        The object searched.
    res : GraspResult
        Its result.
    out_dir : str or path
        The directory (made when missing).

    Returns
    -------
    list of Path
        The files written: fig4_grasps.png, and for a closed curve fig5_regions.png and
        fig6_energy.png.

    Raises
    ------
    MissingDependencyError
        (an ``ImportError``) Without matplotlib: ``pip install 'antipodal[plot]'``.
    """
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    paths = [save_object_figure(obj, res, out / "fig4_grasps.png")]
    pieces = _pieces(obj)
    if len(pieces) == 1 and pieces[0].closed:
        curve = _closed_single(obj)
        paths.append(save_regions_figure(curve, res, out / "fig5_regions.png"))
        paths.append(save_energy_figure(curve, res, out / "fig6_energy.png"))
    return paths


def draw_fit(ax: Axes, fit: Any, data: np.ndarray, image: Any = None, pixel_size: float = 1.0) -> None:
    """The fit over its data in the data's frame.

    Draws the samples (and the image they came from, when given), the fitted curve, and its
    error band (the curve offset by +-hausdorff along its normals, shaded).

    Parameters
    ----------
    ax : matplotlib Axes
        Where to draw.
    fit : Fit
        The fit.
    data : ndarray, shape (n, 2)
        The samples it was fitted to.
    image : array_like, optional
        The mask image the samples came from.
    pixel_size : float, optional
        Data units per pixel of ``image`` (default 1).
    """
    if image is not None:
        rows, cols = np.shape(image)[:2]
        h = 0.5 * pixel_size
        ax.imshow(image, cmap="gray", extent=(-h, cols * pixel_size - h, rows * pixel_size - h, -h), alpha=0.35)
    pieces = fit.object if isinstance(fit.object, list) else [fit.object]
    for k, c in enumerate(pieces):
        lo, hi = c.domain
        u = np.linspace(lo, hi, 64 * c.n_segments + 1)
        p = fit.pose.apply(c.evaluate(u))
        n = fit.pose.apply_vector(c.normal(u))
        outer, inner = p + fit.hausdorff * n, p - fit.hausdorff * n
        band = np.r_[outer, inner[::-1]]
        ax.fill(band[:, 0], band[:, 1], color="#ff7f0e", alpha=0.25, lw=0,
                label=f"error band $\\pm$ Hausdorff {fit.hausdorff:.3g}" if k == 0 else None)
        ax.plot(p[:, 0], p[:, 1], "-", color="#d62728", lw=1.2, label="fitted B-spline" if k == 0 else None)
    ax.plot(data[:, 0], data[:, 1], ".", color="k", ms=1.5, label=f"data ({len(data)} points)")
    ax.set_aspect("equal")
    if image is not None:
        if not ax.yaxis_inverted():
            ax.invert_yaxis()
    ax.legend(loc="best", fontsize=8, framealpha=0.85)
    ax.set_title(
        f"{fit.segments} segments; Hausdorff {fit.hausdorff:.3g} ({100 * fit.hausdorff_relative:.2g} % of size), "
        f"RMS {fit.rms:.3g}, Chamfer {fit.chamfer:.3g}",
        fontsize=9,
    )


def save_fit_figure(
    fit: Any, data: np.ndarray, path: Union[str, os.PathLike[str]], image: Any = None, pixel_size: float = 1.0
) -> Path:
    """Writes the fit drawn over its data (:func:`draw_fit`).

    Parameters
    ----------
    fit : Fit
        The fit.
    data : ndarray, shape (n, 2)
        The samples it was fitted to.
    path : str or path
        The image file.
    image : array_like, optional
        The mask image the samples came from.
    pixel_size : float, optional
        Data units per pixel of ``image`` (default 1).

    Returns
    -------
    Path
        The file written.

    Raises
    ------
    MissingDependencyError
        (an ``ImportError``) Without matplotlib: ``pip install 'antipodal[plot]'``.
    """
    fig, ax = _pyplot().subplots(figsize=(7.5, 7.0))
    draw_fit(ax, fit, data, image, pixel_size)
    return _save(fig, path)
