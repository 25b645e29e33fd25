"""Plain-text tables of results and plans: what ``antipodal grasps`` prints.

:func:`format_table` lays a :class:`~antipodal.GraspResult` out like the paper's Table I (saddles,
the certificate and the families included); :func:`format_plan` lists the grasps of a
:class:`~antipodal.Plan` in rank order with what makes each one feasible or not. Both are pure
functions of their argument. This module imports only the result types, so that both the CLI and
:mod:`antipodal.feasibility` (which re-exports :func:`format_plan`) can use it; a plan is
described here by the fields the table reads (:class:`PlanView`), not by importing
:mod:`antipodal.feasibility`.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any, Protocol, Union

import numpy as np

from .results import CriticalPoint, Family3D, GraspResult

__all__ = ["format_table", "format_plan", "fmt", "PlanView", "PlannedView"]


class PlannedView(Protocol):
    """What :func:`format_plan` reads of a :class:`~antipodal.PlannedGrasp`."""

    @property
    def index(self) -> int: ...
    @property
    def critical(self) -> CriticalPoint: ...
    @property
    def feasible(self) -> bool: ...
    @property
    def opening_ok(self) -> bool: ...
    @property
    def clearance(self) -> float: ...
    @property
    def margin(self) -> float: ...
    @property
    def force_closure(self) -> bool: ...
    @property
    def stability(self) -> float: ...
    @property
    def stable(self) -> bool: ...
    @property
    def blocked_by(self) -> tuple[str, ...]: ...


class _GripperView(Protocol):
    def to_dict(self) -> dict[str, Any]: ...


class PlanView(Protocol):
    """What :func:`format_plan` reads of a :class:`~antipodal.Plan`."""

    @property
    def gripper(self) -> _GripperView: ...
    @property
    def rank(self) -> str: ...
    @property
    def tolerance(self) -> float: ...
    @property
    def error_bound(self) -> float: ...
    @property
    def grasps(self) -> Sequence[PlannedView]: ...
    @property
    def feasible(self) -> Sequence[PlannedView]: ...


def fmt(v: float, digits: int = 3) -> str:
    """``v`` with ``digits`` decimals, never as a negative zero (-0.0004 prints 0.000, not -0.000)."""
    text = f"{v:.{digits}f}"
    if text.startswith("-") and float(text) == 0.0:
        return text[1:]
    return text


def _pt(x: Union[Sequence[float], np.ndarray]) -> str:
    return "(" + ", ".join(fmt(v) for v in x) + ")"


def _object_line(res: GraspResult) -> str:
    obj = res.object
    if obj["type"] == "spherical_product":
        shape = f"spherical product, m = {len(obj['profile']) - 3}, n = {len(obj['section'])}"
    elif obj["type"] == "superquadric":
        shape = f"superquadric, radii {tuple(obj['radii'])}, exponents {tuple(obj['exponents'])}"
    elif obj["type"] == "bspline_curve":
        n = len(obj["control_points"])
        shape = f"closed B-spline, {n} segments" if obj["closed"] else f"open B-spline, {n - 3} segments"
    else:
        shape = f"{len(obj['pieces'])} open B-spline pieces"
    return f"{shape}; mu = {res.mu:g}, kappa = {res.kappa:g}"


def format_table(res: GraspResult, title: str = "") -> str:
    """The result as a readable table, like the paper's Table I with saddles and the certificate.

    Parameters
    ----------
    res : GraspResult
        A search's result.
    title : str, optional
        A first line.

    Returns
    -------
    str
        The table (what ``antipodal grasps`` prints).
    """
    lines = []
    if title:
        lines.append(title)
    lines.append(_object_line(res))
    three_d = res.object["type"] in ("spherical_product", "superquadric")
    params_head, pw = ("(u1, v1, u2, v2)", 30) if three_d else ("(u1, u2)", 16)
    xw = 24 if three_d else 17
    head = (
        f"{'#':>2}  {'kind':<10} {'grasp':<10} {params_head:<{pw}} {'p(u1)':<{xw}} {'p(u2)':<{xw}} "
        f"{'energy':>8} {'width':>7} {'min mu':>7}  {'FC':<3} note"
    )
    lines += [head, "-" * len(head)]
    gmax, gmin = res.global_max_index, res.global_min_index
    for k, c in enumerate(res.critical_points):
        notes = []
        if k == gmax:
            notes.append("global max")
        if k == gmin:
            notes.append("global min")
        if c.excluded:
            notes.append("excluded")
        if c.subset is not None:
            notes.append(c.subset)
        if c.pieces != (0, 0) or res.object["type"] == "bspline_pieces":
            notes.append(f"pieces {c.pieces[0]},{c.pieces[1]}")
        lines.append(
            f"{k + 1:>2}  {c.kind:<10} {c.grasp or '-':<10} {_pt(c.params):<{pw}} {_pt(c.points[0]):<{xw}} "
            f"{_pt(c.points[1]):<{xw}} {fmt(c.energy, 4):>8} {fmt(c.width, 4):>7} {fmt(c.min_friction, 4):>7}  "
            f"{'yes' if c.force_closure else 'no':<3} {', '.join(notes)}".rstrip()
        )
    if not res.critical_points:
        lines.append("   (no isolated critical point)")
    counts = ", ".join(f"{res.count(k)} {k}" for k in ("min", "saddle", "max", "degenerate") if res.count(k))
    lines.append("")
    # `certified` means proved by subdivision; a multistart is never certified, only consistent
    p = res.proof
    if p.get("method") == "multistart":
        status = (
            f"NOT certified (multistart, no proof; Morse identity {'consistent' if res.morse_consistent else 'FAILS'})   "
        )
        boxes = ""
    else:
        how = "symmetry reduction" if p.get("method") == "reduction" else "subdivision"
        status = f"certified: {f'yes (proved by {how})' if res.certified else 'NO'}   "
        if p.get("stopped"):
            status = f"certified: NO ({p.get('reason') or p['stopped']})   "
        boxes = (
            f"boxes: {p.get('boxes_examined', 0)} examined, {p.get('unresolved_boxes', 0)} unresolved, "
            f"{p.get('singular_boxes', 0)} singular"
            + (f", {p['pairs_pruned']} pairs pruned" if p.get("pairs_pruned") else "")
            + "   "
        )
    lines.append(
        status
        + f"Morse sum: {res.morse_sum} ({counts or 'none'})"
        + (f" + families {res.morse_sum_families:+d}   " if res.families else "   ")
        + f"force-closure grasps: {len(res.grasps)}   "
        + boxes
        + f"time: {res.elapsed_s * 1e3:.2f} ms"
    )
    if res.families:
        lines.append(f"families (non-isolated critical sets): {len(res.families)}")
        for k, f in enumerate(res.families):
            if isinstance(f, Family3D):
                lines.append(
                    f"  F{k + 1}: {f.dimension}-dimensional set, {f.count} points, width {f.width_min:.4f}..{f.width_max:.4f}, "
                    + (f"Morse term {f.morse_term:+d} (proved)" if f.morse_term is not None else "Morse term unknown (not proved)")
                )
                continue
            lines.append(
                f"  F{k + 1}: {f.kind} from {_pt(f.start_params)} to {_pt(f.end_params)}, length {f.length:.4f}, "
                f"width {f.width_min:.4f}..{f.width_max:.4f}, {f.grasp or '-'}, FC {'yes' if f.force_closure else 'no'}, "
                + (f"Morse term {f.morse_term:+d} (proved)" if f.morse_term is not None else "Morse term unknown (not proved)")
            )
    else:
        lines.append("families (non-isolated critical sets): none")
    return "\n".join(lines)


def format_plan(plan: PlanView) -> str:
    """The ranked grasps as a table: rank, critical point number, feasibility and why not.

    Parameters
    ----------
    plan : Plan
        A plan from :func:`antipodal.plan_grasps`.

    Returns
    -------
    str
        The table, one line per grasp.
    """
    head = (
        f"{'rank':>4}  {'#':>2}  {'kind':<8} {'grasp':<10} {'width':>7} {'feasible':<8} "
        f"{'clearance':>9} {'margin':>8} {'stab.':>8}  note"
    )
    lines = [
        f"gripper: {plan.gripper.to_dict()}; rank by {plan.rank}; tolerance {plan.tolerance:.3g}, "
        f"tessellation error <= {plan.error_bound:.3g}",
        head,
        "-" * len(head),
    ]
    for r, g in enumerate(plan.grasps):
        c = g.critical
        notes = []
        if not g.force_closure:
            notes.append("not force closure")
        if c.excluded:
            notes.append("excluded")
        if not g.opening_ok:
            notes.append("outside opening")
        if g.blocked_by:
            notes.append("blocked: " + ", ".join(g.blocked_by))
        if g.stable:
            notes.append("stable")
        stab = "-" if math.isnan(g.stability) else fmt(g.stability, 4)
        lines.append(
            f"{r + 1:>4}  {g.index + 1:>2}  {c.kind:<8} {c.grasp or '-':<10} {fmt(c.width, 4):>7} "
            f"{'yes' if g.feasible else 'no':<8} {fmt(g.clearance, 4):>9} {fmt(g.margin, 4):>8} {stab:>8}  "
            f"{', '.join(notes)}".rstrip()
        )
    lines.append(f"feasible grasps: {len(plan.feasible)} of {len(plan.grasps)}")
    return "\n".join(lines)
