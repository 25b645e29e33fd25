"""The interactive view: one self-contained, offline HTML file of a result (plotly, its JS embedded).

    res = ap.find_grasps(curve, mu=0.3)
    res.to_html("report.html")                     # or: antipodal grasps OBJ.json --html report.html
    plan.to_html("plan.html")                      # a plan: the fingers drawn too

The page shows the object (a 2-D curve, or a 3-D surface as a mesh), every critical pair as a
chord between its two contacts coloured by kind (max, saddle, min, degenerate; solid squeezing,
dashed expanding, dotted neither) with the outward normals, the non-isolated families, and, for a
plan, both fingers of every force-closure grasp (cyan feasible, purple not). Hovering a chord shows
its number, parameters, width, energy, Morse index, min friction and, for a plan, the wrench margin,
clearance and feasibility. Check boxes above the plot filter the pairs by kind and by force closure
(the legend toggles them too; a link can preset them: ``report.html#kinds=max,saddle&fc=yes``); a
table below lists every pair with the same numbers.

The page needs no network: plotly.js is written into it. plotly is an optional dependency
(``pip install 'antipodal[html]'``); importing :mod:`antipodal` does not import it, and drawing
without it raises :class:`ImportError` saying what to install.
"""

from __future__ import annotations

import html
import json
import math
import os
from collections.abc import Iterator
from pathlib import Path
from typing import TYPE_CHECKING, Any, Optional, Union

import numpy as np

from . import _optional
from ._report import fmt
from .errors import AntipodalError
from .results import CriticalPoint, Family, Family3D, GraspResult, Kind, register_html_view

if TYPE_CHECKING:
    from .feasibility import Plan, PlannedGrasp

__all__ = ["to_html", "require_plotly", "SURFACE_COLOR", "CURVE_COLOR"]

# the colours the page draws with (also what its browser test looks for in a screenshot)
KIND_COLORS = {"max": "#d62728", "saddle": "#2ca02c", "min": "#1f77b4", "degenerate": "#7f7f7f"}
KIND_ORDER: tuple[Kind, ...] = ("max", "saddle", "min", "degenerate")
CURVE_COLOR = "#000000"
SURFACE_COLOR = "#e0b070"
FAMILY_COLOR = "#d6278a"
# feasible, not: apart from every kind colour (and the surface), so that each reads on its own
FINGER_COLORS = {True: "#06b6d4", False: "#9333ea"}
PLOT_ID = "antipodal-plot"

PathLike = Union[str, "os.PathLike[str]"]


def require_plotly() -> Any:
    """plotly's graph_objects module, or a :class:`~antipodal.MissingDependencyError` (an
    ``ImportError``) that names ``pip install 'antipodal[html]'``."""
    _optional.require("plotly", "the HTML view")
    import plotly.graph_objects as go  # type: ignore[import-untyped]

    return go


def _object_of(res: GraspResult, obj: Any) -> Any:
    """The object to draw: ``obj`` when given, else the one the result describes."""
    if obj is not None:
        return obj
    from .formats import parse

    return parse(res.object, "the result's object")


def _is_3d(res: GraspResult) -> bool:
    return bool(res.critical_points and res.critical_points[0].points.shape[1] == 3) or res.object.get("type") in (
        "spherical_product",
        "superquadric",
    )


def _size(points: np.ndarray) -> float:
    return float(np.linalg.norm(points.max(axis=0) - points.min(axis=0))) or 1.0


def _hover(k: int, c: CriticalPoint, res: GraspResult, g: Optional[PlannedGrasp]) -> str:
    """The hover text of critical pair ``k`` (HTML, plotly's subset)."""
    mf = "never (normals not opposed)" if not math.isfinite(c.min_friction) else fmt(c.min_friction, 4)
    notes = []
    if k == res.global_max_index:
        notes.append("global max")
    if k == res.global_min_index:
        notes.append("global min")
    if c.excluded:
        notes.append("excluded by a filter")
    if c.subset:
        notes.append(f"subset {c.subset}")
    lines = [
        f"<b>#{k + 1} {c.kind}</b>, {c.grasp or 'neither squeezing nor expanding'}" + (f" ({', '.join(notes)})" if notes else ""),
        "params " + ", ".join(fmt(v, 4) for v in c.params),
        f"width {fmt(c.width, 4)}, energy {fmt(c.energy, 4)}, Morse index {c.index}",
        f"min friction {mf}; force closure at mu = {res.mu:g}: {'yes' if c.force_closure else 'no'}",
    ]
    if g is not None:
        why = "" if g.feasible else " (" + ", ".join(_why_not(g)) + ")"
        lines.append(
            f"margin {fmt(g.margin, 4)}, clearance {fmt(g.clearance, 4)}, feasible: {'yes' if g.feasible else 'no'}{why}"
        )
    return "<br>".join(lines)


def _why_not(g: PlannedGrasp) -> list[str]:
    out = []
    if not g.force_closure:
        out.append("not force closure")
    if g.critical.excluded:
        out.append("excluded")
    if not g.opening_ok:
        out.append("outside the opening")
    if g.blocked_by:
        out.append("blocked: " + ", ".join(g.blocked_by))
    return out or ["not feasible"]


def _dash(c: CriticalPoint) -> str:
    return "dash" if c.grasp == "expanding" else ("dot" if c.grasp is None else "solid")


def _pairs(res: GraspResult, plan: Optional[Plan]) -> Iterator[tuple[int, CriticalPoint, str, Optional[PlannedGrasp], str, bool]]:
    """Per critical pair: its index, the point, its kind's colour, its planned grasp (or None),
    its hover text, and whether it is a grasp (force closure and not excluded)."""
    for k, c in enumerate(res.critical_points):
        g = plan.by_index(k) if plan is not None else None
        yield k, c, KIND_COLORS.get(c.kind, "#000000"), g, _hover(k, c, res, g), bool(c.force_closure and not c.excluded)


def _rank(kind: str) -> int:
    """The legend's order: the object first, then the kinds in the order max, saddle, min."""
    return 10 + (KIND_ORDER.index(kind) if kind in KIND_ORDER else len(KIND_ORDER))


def _meta(k: int, c: CriticalPoint) -> dict[str, Any]:
    """What the page's filters read of a trace (plotly keeps ``meta`` with the trace)."""
    return {"pair": k, "kind": c.kind, "fc": bool(c.force_closure and not c.excluded)}


# ---------------------------------------------------------------------------------------------
# 2-D


def _sample_curve(curve: Any, per_segment: int = 64) -> np.ndarray:
    lo, hi = curve.domain
    u = np.linspace(lo, hi, curve.n_segments * per_segment + 1)
    if curve.closed:
        u[-1] = lo
    return np.asarray(curve.evaluate(u), dtype=float)


def _traces_2d(go: Any, obj: Any, res: GraspResult, plan: Optional[Plan]) -> list[Any]:
    from .pose import Pose

    pieces = [obj] if not isinstance(obj, (list, tuple)) else list(obj)
    pose: Optional[Pose] = res.pose
    curves = [_sample_curve(p) for p in pieces]
    if pose is not None:
        curves = [pose.apply(xy) for xy in curves]
    scale = _size(np.vstack(curves))
    traces: list[Any] = []
    for i, xy in enumerate(curves):
        traces.append(go.Scatter(x=xy[:, 0], y=xy[:, 1], mode="lines", line={"color": CURVE_COLOR, "width": 2.5},
                                 name="object" if len(curves) == 1 else f"object piece {i}", legendgroup="object", legendrank=1,
                                 showlegend=i == 0, hoverinfo="skip", meta={"role": "object"}))
    for k, f in enumerate(res.families):
        if not isinstance(f, Family):
            continue
        s = f.samples if len(f.samples) >= 2 else np.vstack([f.start_params, f.end_params])
        a = pieces[f.pieces[0]].evaluate(s[:, 0])
        b = pieces[f.pieces[1]].evaluate(s[:, 1])
        band = np.vstack([a, b[::-1], a[:1]])
        if pose is not None:
            band = pose.apply(band)
        text = (f"family F{k + 1}: {f.kind}, width {fmt(f.width_min, 4)}..{fmt(f.width_max, 4)}, {f.grasp or '-'}, "
                f"force closure {'yes' if f.force_closure else 'no'}")
        traces.append(go.Scatter(x=band[:, 0], y=band[:, 1], mode="lines", fill="toself", fillcolor="rgba(214,39,138,0.25)",
                                 line={"color": FAMILY_COLOR, "width": 1}, name="family (arc of critical chords)",
                                 legendgroup="family", showlegend=k == 0, hoverinfo="text", hovertext=text,
                                 meta={"role": "family"}))
    seen: set[str] = set()
    for k, c, color, g, text, fc in _pairs(res, plan):
        p, n = c.points, c.normals
        tip = p + 0.07 * scale * n
        # the chord with its contacts, then the two normals (one trace, broken by a gap)
        traces.append(go.Scatter(
            x=p[:, 0], y=p[:, 1], mode="lines+markers", name=c.kind, legendgroup=c.kind, showlegend=c.kind not in seen,
            legendrank=_rank(c.kind),
            line={"color": color, "width": 3 if fc else 1.5, "dash": _dash(c)}, opacity=1.0 if fc else 0.55,
            marker={"size": 10, "color": color, "symbol": _SYMBOLS_2D.get(c.kind, "circle"),
                    "line": {"color": "black", "width": 1}},
            hoverinfo="text", hovertext=[text, text], meta=_meta(k, c)))
        seen.add(c.kind)
        traces.append(go.Scatter(
            x=[p[0, 0], tip[0, 0], None, p[1, 0], tip[1, 0]], y=[p[0, 1], tip[0, 1], None, p[1, 1], tip[1, 1]],
            mode="lines", line={"color": color, "width": 1.5}, legendgroup=c.kind, showlegend=False, hoverinfo="skip",
            opacity=1.0 if fc else 0.55, meta=_meta(k, c)))
        if g is not None and g.force_closure:
            traces += _fingers_2d(go, plan, g, k, c)
    return traces


_SYMBOLS_2D = {"max": "triangle-up", "saddle": "x", "min": "circle", "degenerate": "square"}
_SYMBOLS_3D = {"max": "diamond", "saddle": "cross", "min": "circle", "degenerate": "square"}


def _disc(c: np.ndarray, r: float, n: int = 32) -> np.ndarray:
    t = np.linspace(0.0, 2.0 * np.pi, n + 1)
    return c[None, :] + r * np.c_[np.cos(t), np.sin(t)]


def _fingers_2d(go: Any, plan: Any, g: Any, k: int, c: CriticalPoint) -> list[Any]:
    color = FINGER_COLORS[bool(g.feasible)]
    out = []
    meta = _meta(k, c) | {"role": "finger"}
    name = "fingers (feasible)" if g.feasible else "fingers (not feasible)"
    for i, f in enumerate(g.fingers):
        n = np.asarray(f["normal"], dtype=float)
        a = np.asarray(f["axis"], dtype=float)
        tc = np.asarray(f["tip_center"], dtype=float)
        if plan.gripper.box is None:
            tip = _disc(tc, float(plan.gripper.radius))
        else:
            w, th = plan.gripper.box
            t = np.array([-n[1], n[0]])
            tip = np.array([tc + s * 0.5 * th * n + q * 0.5 * w * t for s, q in ((-1, -1), (-1, 1), (1, 1), (1, -1), (-1, -1))])
        shapes = [tip]
        length = float(f["body_length"])
        if length > 0:
            s0 = np.asarray(f["body_start"], dtype=float)
            b = np.array([-a[1], a[0]]) * 0.5 * float(f["body_width"])
            shapes.append(np.array([s0 - b, s0 + b, s0 + length * a + b, s0 + length * a - b, s0 - b]))
        for j, poly in enumerate(shapes):
            out.append(go.Scatter(x=poly[:, 0], y=poly[:, 1], mode="lines", fill="toself", line={"color": color, "width": 1},
                                  fillcolor=_rgba(color, 0.35), opacity=1.0, name=name,
                                  legendgroup="fingers-" + ("ok" if g.feasible else "no"), showlegend=False,
                                  hoverinfo="text", hovertext=f"finger {i + 1} of pair #{k + 1}", meta=meta))
    return out


def _rgba(color: str, alpha: float) -> str:
    r, g, b = (int(color[i : i + 2], 16) for i in (1, 3, 5))
    return f"rgba({r},{g},{b},{alpha})"


# ---------------------------------------------------------------------------------------------
# 3-D


def _grid_mesh(x: np.ndarray, y: np.ndarray, z: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Vertices (N, 3) and triangles (M, 3) of a (nu, nv) parameter grid."""
    nu, nv = x.shape
    verts = np.c_[x.ravel(), y.ravel(), z.ravel()]
    i, j = np.meshgrid(np.arange(nu - 1), np.arange(nv - 1), indexing="ij")
    a = (i * nv + j).ravel()
    b, c, d = a + 1, a + nv, a + nv + 1
    return verts, np.r_[np.c_[a, c, b], np.c_[b, c, d]]


def _sphere(c: np.ndarray, r: float, n: int = 10) -> tuple[np.ndarray, np.ndarray]:
    th, ph = np.meshgrid(np.linspace(0.0, np.pi, n), np.linspace(0.0, 2.0 * np.pi, 2 * n), indexing="ij")
    return _grid_mesh(c[0] + r * np.sin(th) * np.cos(ph), c[1] + r * np.sin(th) * np.sin(ph), c[2] + r * np.cos(th))


def _cylinder(s0: np.ndarray, axis: np.ndarray, length: float, r: float, n: int = 16) -> tuple[np.ndarray, np.ndarray]:
    from .plotting3d import _frame as frame

    u, v = frame(axis)
    t = np.linspace(0.0, 2.0 * np.pi, n)
    h = np.array([0.0, length])
    ring = r * (np.outer(np.cos(t), u) + np.outer(np.sin(t), v))
    pts = s0[None, None, :] + ring[None, :, :] + h[:, None, None] * axis[None, None, :]
    return _grid_mesh(pts[..., 0], pts[..., 1], pts[..., 2])


def _traces_3d(go: Any, obj: Any, res: GraspResult, plan: Optional[Plan]) -> list[Any]:
    x, y, z = obj.grid(40, 56)
    verts, tri = _grid_mesh(x, y, z)
    if res.pose is not None:
        verts = res.pose.apply(verts)
    scale = _size(verts)
    traces: list[Any] = [go.Mesh3d(
        x=verts[:, 0], y=verts[:, 1], z=verts[:, 2], i=tri[:, 0], j=tri[:, 1], k=tri[:, 2], color=SURFACE_COLOR,
        opacity=0.35, flatshading=False, lighting={"ambient": 0.75, "diffuse": 0.35, "specular": 0.05},
        name="object", showlegend=True, legendgroup="object", legendrank=1, hoverinfo="skip", meta={"role": "object"})]
    for k, f in enumerate(res.families):
        if not isinstance(f, Family3D):
            continue
        xs: list[Optional[float]] = []
        ys: list[Optional[float]] = []
        zs: list[Optional[float]] = []
        for s in f.samples:
            p = np.asarray(s["points"], dtype=float)
            xs += [p[0, 0], p[1, 0], None]
            ys += [p[0, 1], p[1, 1], None]
            zs += [p[0, 2], p[1, 2], None]
        text = f"degenerate set F{k + 1}: {f.dimension}-dimensional, {f.count} points, width {fmt(f.width_min, 4)}..{fmt(f.width_max, 4)}"
        traces.append(go.Scatter3d(x=xs, y=ys, z=zs, mode="lines", line={"color": FAMILY_COLOR, "width": 2},
                                   opacity=0.6, name="degenerate family", legendgroup="family", showlegend=k == 0,
                                   hoverinfo="text", hovertext=text, meta={"role": "family"}))
    seen: set[str] = set()
    for k, c, color, g, text, fc in _pairs(res, plan):
        p = c.points
        tip = p + 0.1 * scale * c.normals
        traces.append(go.Scatter3d(
            x=p[:, 0], y=p[:, 1], z=p[:, 2], mode="lines+markers", name=c.kind, legendgroup=c.kind, legendrank=_rank(c.kind),
            showlegend=c.kind not in seen, line={"color": color, "width": 7 if fc else 3, "dash": _dash(c)},
            marker={"size": 5, "color": color, "symbol": _SYMBOLS_3D.get(c.kind, "circle"),
                    "line": {"color": "black", "width": 1}},
            opacity=1.0 if fc else 0.6, hoverinfo="text", hovertext=[text, text], meta=_meta(k, c)))
        seen.add(c.kind)
        traces.append(go.Scatter3d(
            x=[p[0, 0], tip[0, 0], None, p[1, 0], tip[1, 0]], y=[p[0, 1], tip[0, 1], None, p[1, 1], tip[1, 1]],
            z=[p[0, 2], tip[0, 2], None, p[1, 2], tip[1, 2]], mode="lines", line={"color": color, "width": 3},
            legendgroup=c.kind, showlegend=False, hoverinfo="skip", meta=_meta(k, c)))
        if g is not None and g.force_closure:
            traces += _fingers_3d(go, plan, g, k, c)
    return traces


def _fingers_3d(go: Any, plan: Any, g: Any, k: int, c: CriticalPoint) -> list[Any]:
    from .plotting3d import _frame as frame

    color = FINGER_COLORS[bool(g.feasible)]
    meta = _meta(k, c) | {"role": "finger"}
    meshes: list[tuple[np.ndarray, np.ndarray]] = []
    for f in g.fingers:
        tc = np.asarray(f["tip_center"], dtype=float)
        if plan.gripper.box is None:
            meshes.append(_sphere(tc, float(plan.gripper.radius)))
        else:
            w, t = plan.gripper.box
            u, v = frame(np.asarray(f["normal"], dtype=float))
            n = np.asarray(f["normal"], dtype=float)
            corners = np.array([tc + s * 0.5 * t * n + 0.5 * w * (a * u + b * v)
                                for s in (-1, 1) for a, b in ((-1, -1), (1, -1), (1, 1), (-1, 1))])
            quads = [(0, 1, 2, 3), (4, 5, 6, 7), (0, 1, 5, 4), (1, 2, 6, 5), (2, 3, 7, 6), (3, 0, 4, 7)]
            tri = np.array([t3 for q in quads for t3 in ((q[0], q[1], q[2]), (q[0], q[2], q[3]))])
            meshes.append((corners, tri))
        length = float(f["body_length"])
        if length > 0:
            meshes.append(_cylinder(np.asarray(f["body_start"], dtype=float), np.asarray(f["axis"], dtype=float), length,
                                    0.5 * float(f["body_width"])))
    out = []
    for verts, tri in meshes:
        out.append(go.Mesh3d(x=verts[:, 0], y=verts[:, 1], z=verts[:, 2], i=tri[:, 0], j=tri[:, 1], k=tri[:, 2],
                             color=color, opacity=0.45, name="fingers", showlegend=False,
                             legendgroup="fingers-" + ("ok" if g.feasible else "no"),
                             hoverinfo="text", hovertext=f"finger of pair #{k + 1}", meta=meta))
    return out


# ---------------------------------------------------------------------------------------------
# the page


def _status(res: GraspResult) -> str:
    from .plotting import status_text

    return status_text(res)


def _summary(res: GraspResult, plan: Optional[Plan]) -> str:
    counts = ", ".join(f"{res.count(k)} {k}" for k in KIND_ORDER if res.count(k)) or "none"
    s = (f"{len(res.critical_points)} critical pairs ({counts}), {len(res.families)} families, "
         f"{len(res.grasps)} force-closure at mu = {res.mu:g}, kappa = {res.kappa:g}; {_status(res)}; "
         f"Morse sum {res.morse_sum}")
    if plan is not None:
        fc = sum(1 for g in plan.grasps if g.force_closure)
        s += f"; {len(plan.feasible)} feasible of {fc} force-closure grasps, ranked by {plan.rank}"
    return s


def _table(res: GraspResult, plan: Optional[Plan]) -> str:
    head = ["#", "kind", "grasp", "params", "width", "energy", "index", "min friction", "force closure"]
    if plan is not None:
        head += ["rank", "feasible", "margin", "clearance"]
    rank = {g.index: r for r, g in enumerate(plan.grasps)} if plan is not None else {}
    rows = []
    for k, c in enumerate(res.critical_points):
        cells = [str(k + 1), c.kind, c.grasp or "-", "(" + ", ".join(fmt(v, 4) for v in c.params) + ")", fmt(c.width, 4),
                 fmt(c.energy, 4), str(c.index), fmt(c.min_friction, 4) if math.isfinite(c.min_friction) else "never",
                 "yes" if c.force_closure and not c.excluded else "no"]
        if plan is not None:
            g = plan.by_index(k)
            cells += [str(rank[k] + 1), "yes" if g.feasible else "no", fmt(g.margin, 4), fmt(g.clearance, 4)]
        attrs = f'data-kind="{html.escape(c.kind)}" data-fc="{str(bool(c.force_closure and not c.excluded)).lower()}"'
        color = KIND_COLORS.get(c.kind, "#000")
        tds = "".join(f"<td>{html.escape(v)}</td>" for v in cells)
        rows.append(f'<tr {attrs} style="border-left: 6px solid {color}">{tds}</tr>')
    ths = "".join(f"<th>{html.escape(h)}</th>" for h in head)
    return f'<table id="antipodal-table"><thead><tr>{ths}</tr></thead><tbody>{"".join(rows)}</tbody></table>'


_HEAD_SCRIPT = """
window.antipodalErrors = [];
function antipodalRecord(msg) {
  window.antipodalErrors.push(String(msg));
  var el = document.getElementById('antipodal-errors');
  if (el) { el.textContent = window.antipodalErrors.join('\\n'); el.setAttribute('data-count', window.antipodalErrors.length); }
  document.documentElement.setAttribute('data-antipodal-errors', window.antipodalErrors.length);
}
window.onerror = function (msg, src, line, col) { antipodalRecord(msg + ' (' + src + ':' + line + ':' + col + ')'); };
window.addEventListener('unhandledrejection', function (e) { antipodalRecord('unhandled rejection: ' + (e.reason && e.reason.message || e.reason)); });
"""

# runs after Plotly.newPlot resolved: wires the filters, then marks the page as rendered
_POST_SCRIPT = """
var gd = document.getElementById('{plot_id}');
function antipodalFilter() {
  var kinds = {}, boxes = document.querySelectorAll('input[data-filter-kind]');
  boxes.forEach(function (b) { kinds[b.getAttribute('data-filter-kind')] = b.checked; });
  var fc = document.querySelector('input[name=antipodal-fc]:checked').value;
  var show = function (m) {
    if (!m || m.pair === undefined) { return true; }
    if (kinds[m.kind] === false) { return false; }
    return fc === 'all' || (fc === 'yes' ? m.fc : !m.fc);
  };
  var vis = gd.data.map(function (t) { return show(t.meta) ? true : false; });
  Plotly.restyle(gd, {visible: vis});
  document.querySelectorAll('#antipodal-table tbody tr').forEach(function (r) {
    var m = {pair: 0, kind: r.getAttribute('data-kind'), fc: r.getAttribute('data-fc') === 'true'};
    r.style.display = show(m) ? '' : 'none';
  });
  var shown = {};
  gd.data.forEach(function (t, i) { if (vis[i] && t.meta && t.meta.pair !== undefined) { shown[t.meta.pair] = true; } });
  document.getElementById('antipodal-shown').textContent = Object.keys(shown).length;
}
document.querySelectorAll('#antipodal-filters input').forEach(function (b) { b.addEventListener('change', antipodalFilter); });
window.antipodalFilter = antipodalFilter;
function antipodalReady() {
  // a link can preset the filters: page.html#kinds=max,saddle&fc=yes
  var hash = new URLSearchParams(window.location.hash.replace(/^#/, ''));
  if (hash.has('kinds')) {
    var want = hash.get('kinds').split(',');
    document.querySelectorAll('input[data-filter-kind]').forEach(function (b) {
      b.checked = want.indexOf(b.getAttribute('data-filter-kind')) >= 0;
    });
  }
  if (hash.has('fc')) {
    document.querySelectorAll('input[name=antipodal-fc]').forEach(function (b) { b.checked = b.value === hash.get('fc'); });
  }
  antipodalFilter();
  var rect = gd.getBoundingClientRect();
  var status = document.getElementById('antipodal-status');
  status.setAttribute('data-rendered', 'true');
  status.setAttribute('data-traces', gd.data.length);
  status.setAttribute('data-plot-rect', [rect.left, rect.top, rect.width, rect.height].map(Math.round).join(','));
  status.textContent = 'rendered ' + gd.data.length + ' traces';
}
// the page may still be parsing (the table comes after the plot): finish once it is all there
if (document.readyState === 'loading') { document.addEventListener('DOMContentLoaded', antipodalReady); } else { antipodalReady(); }
"""

_STYLE = """
body { font-family: system-ui, sans-serif; margin: 12px 18px; color: #222; }
h1 { font-size: 18px; margin: 0 0 4px 0; }
p.summary { margin: 0 0 8px 0; font-size: 13px; }
#antipodal-filters { font-size: 13px; margin-bottom: 6px; }
#antipodal-filters label { margin-right: 10px; }
#antipodal-filters .swatch { display: inline-block; width: 10px; height: 10px; margin-right: 3px; }
#antipodal-table { border-collapse: collapse; font-size: 12px; margin-top: 10px; }
#antipodal-table th, #antipodal-table td { padding: 2px 8px; border-bottom: 1px solid #ddd; text-align: right; }
#antipodal-errors { color: #b00; white-space: pre; }
#antipodal-status { color: #888; font-size: 11px; }
"""


def _filters(res: GraspResult) -> str:
    kinds = [k for k in KIND_ORDER if res.count(k)] or list(KIND_ORDER[:3])
    boxes = "".join(
        f'<label><input type="checkbox" data-filter-kind="{k}" checked>'
        f'<span class="swatch" style="background:{KIND_COLORS[k]}"></span>{k} ({res.count(k)})</label>'
        for k in kinds
    )
    radios = "".join(
        f'<label><input type="radio" name="antipodal-fc" value="{v}"{" checked" if v == "all" else ""}>{text}</label>'
        for v, text in (("all", "all pairs"), ("yes", "force closure only"), ("no", "not force closure"))
    )
    return (f'<div id="antipodal-filters">kinds: {boxes} &nbsp; | &nbsp; {radios} &nbsp; | &nbsp; '
            f'showing <span id="antipodal-shown">{len(res.critical_points)}</span> of {len(res.critical_points)} pairs</div>')


def _figure(go: Any, obj: Any, res: GraspResult, plan: Optional[Plan], title: str) -> Any:
    three_d = _is_3d(res)
    traces = _traces_3d(go, obj, res, plan) if three_d else _traces_2d(go, obj, res, plan)
    if plan is not None and any(g.force_closure for g in plan.grasps):
        # legend entries of the fingers (the meshes themselves carry none)
        for ok in (True, False):
            if any(g.force_closure and g.feasible == ok for g in plan.grasps):
                name = "fingers (feasible)" if ok else "fingers (not feasible)"
                group = "fingers-" + ("ok" if ok else "no")
                if three_d:
                    traces.append(go.Scatter3d(x=[None], y=[None], z=[None], mode="markers", name=name, legendgroup=group,
                                               marker={"color": FINGER_COLORS[ok], "size": 8}, hoverinfo="skip",
                                               meta={"role": "legend"}))
                else:
                    traces.append(go.Scatter(x=[None], y=[None], mode="markers", name=name, legendgroup=group,
                                             marker={"color": FINGER_COLORS[ok], "size": 12, "symbol": "circle"},
                                             hoverinfo="skip", meta={"role": "legend"}))
    fig = go.Figure(data=traces)
    layout: dict[str, Any] = {
        "title": {"text": html.escape(title), "x": 0.5, "font": {"size": 14}},
        "template": "plotly_white",
        "hovermode": "closest",
        "margin": {"l": 40, "r": 20, "t": 50, "b": 40},
        "legend": {"groupclick": "togglegroup", "itemsizing": "constant"},
        "height": 720,
    }
    if three_d:
        layout["scene"] = {"aspectmode": "data", "xaxis": {"title": {"text": "x"}}, "yaxis": {"title": {"text": "y"}},
                           "zaxis": {"title": {"text": "z"}}, "camera": {"eye": {"x": 1.5, "y": -1.5, "z": 0.9}}}
    else:
        layout["xaxis"] = {"title": {"text": "x"}, "zeroline": False}
        layout["yaxis"] = {"title": {"text": "y"}, "scaleanchor": "x", "scaleratio": 1, "zeroline": False}
    fig.update_layout(**layout)
    return fig


def to_html(
    res: GraspResult,
    path: Optional[PathLike] = None,
    obj: Any = None,
    plan: Optional[Plan] = None,
    title: Optional[str] = None,
) -> Union[str, Path]:
    """The interactive view of a result (or of a plan) as one self-contained, offline HTML page.

    Parameters
    ----------
    res : GraspResult
        The result to show.
    path : str or path, optional
        Where to write the page (its folder is created). Default: return it as a string.
    obj : BSplineCurve, list of BSplineCurve, SphericalProduct or Superquadric, optional
        The object to draw. Default: the one ``res.object`` describes.
    plan : Plan, optional
        A plan of this result (``plan.result is res``): its fingers, margins, clearances and
        feasibility are then shown.
    title : str, optional
        The page's title (default "Antipodal grasps", "... and gripper plan" for a plan).

    Returns
    -------
    str or Path
        The page, or ``path`` when given.

    Raises
    ------
    MissingDependencyError
        (an ``ImportError``) Without plotly: ``pip install 'antipodal[html]'``.
    AntipodalError
        When ``plan`` is the plan of another result.
    """
    go = require_plotly()
    import plotly.io as pio  # type: ignore[import-untyped]

    if plan is not None and plan.result is not res:
        raise AntipodalError("plan is the plan of another result: pass plan.result as the result (or call plan.to_html)")
    obj = _object_of(res, obj)
    title = title or ("Antipodal grasps" + (" and gripper plan" if plan is not None else ""))
    fig = _figure(go, obj, res, plan, title)
    div = pio.to_html(fig, include_plotlyjs=True, full_html=False, div_id=PLOT_ID, post_script=_POST_SCRIPT,
                      config={"displaylogo": False, "responsive": True})
    page = "\n".join([
        "<!DOCTYPE html>",
        '<html lang="en"><head><meta charset="utf-8">',
        f"<title>{html.escape(title)}</title>",
        f"<script>{_HEAD_SCRIPT}</script>",
        f"<style>{_STYLE}</style>",
        "</head><body>",
        f"<h1>{html.escape(title)}</h1>",
        f'<p class="summary">{html.escape(_summary(res, plan))}</p>',
        _filters(res),
        # before the plot: its script's promise can resolve before the parser gets further
        '<div id="antipodal-status" data-rendered="false">not rendered</div>',
        '<div id="antipodal-errors" data-count="0"></div>',
        div,
        _table(res, plan),
        f'<script type="application/json" id="antipodal-result">{_json_for_script(res, plan)}</script>',
        "</body></html>",
    ])
    if path is None:
        return page
    out = Path(os.fspath(path))
    if not out.parent.exists():
        out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(page, encoding="utf-8")
    return out


def _json_for_script(res: GraspResult, plan: Optional[Plan]) -> str:
    """The result's JSON document, safe inside a <script> element (for who wants the numbers)."""
    doc = plan.to_dict() if plan is not None else res.to_dict()
    return json.dumps(doc, allow_nan=False).replace("</", "<\\/")


register_html_view(to_html)  # GraspResult.to_html
