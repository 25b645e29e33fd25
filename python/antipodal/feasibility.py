"""From antipodal points to executable grasps: a parallel-jaw gripper, interference checks,
force-closure certificates (clarabel SOCP) with wrench margins, and ranking.

    import antipodal as ap
    g = ap.Gripper(min_opening=0.0, max_opening=1.5, radius=0.02, finger_length=0.1)
    plan = ap.plan_grasps(curve, mu=0.3, gripper=g, rank="margin")
    plan.grasps[0].feasible, plan.grasps[0].clearance, plan.grasps[0].margin

``plan.grasps`` holds every critical point of E, ranked (feasible first, then by the keys of
``rank``: comma-separated names among margin, min_friction, width, energy, stability, clearance,
a leading '-' reversing one). A grasp is feasible when the clarabel certificate says force
closure, no filter excluded it, its width is within the jaws' opening and neither finger
penetrates the object by more than the tolerance. See the Rust docs of ``wrench``,
``collision`` and ``ranking`` for the exact definitions of margin, clearance and stability.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any, Optional, Union

import numpy as np

from . import _native
from ._checks import checked_call, positive
from ._curve import BSplineCurve
from ._report import format_plan
from .errors import AntipodalError, ArgumentTypeError, solver_errors
from .formats import Object2D, to_spec
from .pose import Pose
from .results import CriticalPoint, GraspResult
from .solve import _pieces, _pose, _threads
from .surfaces import SphericalProduct, Superquadric, Surface3D, surface_spec

__all__ = [
    "Gripper",
    "PlannedGrasp",
    "Plan",
    "plan_grasps",
    "certify",
    "margin",
    "format_plan",
    "draw_fingers",
    "save_plan_figure",
]


def _num(value: Any, name: str, *, lo: float = 0.0, strict: bool = False, allow_inf: bool = False) -> float:
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise AntipodalError(f"{name} must be a number, got {value!r}") from None
    if math.isnan(v) or (math.isinf(v) and not allow_inf) or v < lo or (strict and v <= lo):
        raise AntipodalError(f"{name} must be {'>' if strict else '>='} {lo:g} and finite, got {v}")
    return v


@dataclass(frozen=True)
class Gripper:
    """A parallel-jaw gripper.

    ``min_opening`` / ``max_opening``: the range of grasp widths (distance between the contacts)
    the jaws can hold. Fingertips: round of ``radius`` (a disc touching the object, its centre
    offset by the radius along the normal), or ``box=(width, thickness)``. ``finger_length``:
    the body beyond the tip (0: tip only), ``body_width`` (default: the tip's width).
    ``approach``: None (each finger along its contact's outward normal), a direction (both
    fingers along it), or with ``cone_half_angle`` (radians) a cone about it, of which the
    member nearest the normal is used. ``tolerance``: tolerated penetration (default 1e-3 of the
    object's size).
    """

    min_opening: float = 0.0
    max_opening: float = math.inf
    radius: Optional[float] = 0.01
    box: Optional[tuple[float, float]] = None
    finger_length: float = 0.0
    body_width: Optional[float] = None
    approach: Optional[tuple[float, ...]] = None
    cone_half_angle: Optional[float] = None
    tolerance: Optional[float] = None

    def __post_init__(self) -> None:
        lo = _num(self.min_opening, "min_opening")
        hi = _num(self.max_opening, "max_opening", allow_inf=True)
        if hi < lo:
            raise AntipodalError(f"max_opening ({hi}) must not be below min_opening ({lo})")
        if self.box is None:
            if self.radius is None:
                raise AntipodalError("a gripper needs a fingertip: radius=... or box=(width, thickness)")
            _num(self.radius, "radius", strict=True)
        else:
            try:
                w, t = self.box
            except (TypeError, ValueError):
                raise AntipodalError(f"box must be (width, thickness), got {self.box!r}") from None
            _num(w, "box width", strict=True)
            _num(t, "box thickness", strict=True)
        _num(self.finger_length, "finger_length")
        if self.body_width is not None:
            _num(self.body_width, "body_width", strict=True)
        if self.tolerance is not None:
            _num(self.tolerance, "tolerance", strict=True)
        if self.approach is not None:
            a = np.asarray(self.approach, dtype=float)
            if a.shape not in ((2,), (3,)) or not np.all(np.isfinite(a)) or not np.any(a):
                raise AntipodalError(f"approach must be a non-zero 2-D or 3-D direction, got {self.approach!r}")
        if self.cone_half_angle is not None:
            if self.approach is None:
                raise AntipodalError("cone_half_angle needs an approach direction (the cone's axis)")
            h = _num(self.cone_half_angle, "cone_half_angle")
            if h > math.pi:
                raise AntipodalError(f"cone_half_angle must be in [0, pi], got {h}")

    def native_kwargs(self) -> dict[str, Any]:
        """The keyword arguments of :func:`antipodal._native.plan_grasps_2d`."""
        kw: dict[str, Any] = {
            "min_opening": float(self.min_opening),
            "max_opening": float(self.max_opening),
            "finger_length": float(self.finger_length),
            "body_width": None if self.body_width is None else float(self.body_width),
            "approach": None if self.approach is None else [float(v) for v in self.approach],
            "cone_half_angle": None if self.cone_half_angle is None else float(self.cone_half_angle),
            "tolerance": None if self.tolerance is None else float(self.tolerance),
        }
        if self.box is None:
            kw.update(tip="round", radius=float(self.radius))  # type: ignore[arg-type]
        else:
            kw.update(tip="box", width=float(self.box[0]), thickness=float(self.box[1]))
        return kw

    def to_dict(self) -> dict[str, Any]:
        d: dict[str, Any] = {
            "min_opening": self.min_opening,
            "max_opening": None if math.isinf(self.max_opening) else self.max_opening,
            "finger_length": self.finger_length,
        }
        if self.box is None:
            d["radius"] = self.radius
        else:
            d["box"] = list(self.box)
        for k in ("body_width", "approach", "cone_half_angle", "tolerance"):
            v = getattr(self, k)
            if v is not None:
                d[k] = list(v) if k == "approach" else v
        return d


def _finite(v: Any) -> Optional[float]:
    if v is None:
        return None
    f = float(v)
    return f if math.isfinite(f) else None


_FINGER_POINTS = ("contact", "tip_center", "body_start")
_FINGER_VECTORS = ("normal", "axis")


def _finger_in_frame(f: Mapping[str, Any], pose: Pose) -> dict[str, Any]:
    out = dict(f)
    for k in _FINGER_POINTS:
        out[k] = pose.apply(np.asarray(f[k], dtype=float)).tolist()
    for k in _FINGER_VECTORS:
        out[k] = pose.apply_vector(np.asarray(f[k], dtype=float)).tolist()
    return out


@dataclass(frozen=True, eq=False)
class PlannedGrasp:
    """A critical point with its gripper opening check, interference check, clarabel
    certificate, margin and stability. ``critical`` is the critical point itself, ``index`` its
    position in ``Plan.result.critical_points``; ``fingers`` the two finger placements (dicts:
    contact, normal, tip_center, axis, body_start, body_length, body_width)."""

    index: int
    critical: CriticalPoint
    feasible: bool
    opening_ok: bool
    collision_free: bool
    clearance: float
    tip_clearance: tuple[float, float]
    body_clearance: tuple[Optional[float], Optional[float]]
    finger_gap: float
    blocked_by: tuple[str, ...]
    margin: float
    force_closure: bool
    slack: float
    stability: float
    stable: bool
    fingers: tuple[dict[str, Any], dict[str, Any]]

    @classmethod
    def from_native(cls, d: Mapping[str, Any], critical: CriticalPoint) -> PlannedGrasp:
        body = d["body_clearance"]
        return cls(
            index=int(d["index"]),
            critical=critical,
            feasible=bool(d["feasible"]),
            opening_ok=bool(d["opening_ok"]),
            collision_free=bool(d["collision_free"]),
            clearance=float(d["clearance"]),
            tip_clearance=(float(d["tip_clearance"][0]), float(d["tip_clearance"][1])),
            body_clearance=(_finite(body[0]), _finite(body[1])),
            finger_gap=float(d["finger_gap"]),
            blocked_by=tuple(str(b) for b in d["blocked_by"]),
            margin=float(d["margin"]),
            force_closure=bool(d["certificate"]["force_closure"]),
            slack=float(d["certificate"]["slack"]),
            stability=float(d["stability"]),
            stable=bool(d["stable"]),
            fingers=(dict(d["fingers"][0]), dict(d["fingers"][1])),
        )

    def to_dict(self) -> dict[str, Any]:
        """The fields the CLI adds to each critical point of the JSON document."""
        return {
            "feasible": self.feasible,
            "clearance": self.clearance,
            "margin": self.margin,
            "opening_ok": self.opening_ok,
            "collision_free": self.collision_free,
            "blocked_by": list(self.blocked_by),
            "stable": self.stable,
        }

    def in_frame(self, pose: Pose) -> PlannedGrasp:
        """The planned grasp with its contact, fingers and approach axes mapped by ``pose``."""
        fingers = tuple(_finger_in_frame(f, pose) for f in self.fingers)
        return dataclasses.replace(self, critical=self.critical.in_frame(pose), fingers=(fingers[0], fingers[1]))

    def __repr__(self) -> str:
        return (
            f"PlannedGrasp(#{self.index + 1} {self.critical.kind}/{self.critical.grasp}, feasible={self.feasible}, "
            f"clearance={self.clearance:.4g}, margin={self.margin:.4g}, blocked_by={list(self.blocked_by)})"
        )


@dataclass(frozen=True, eq=False)
class Plan:
    """The answer of :func:`plan_grasps`: the search ``result`` and every critical point
    planned and ranked in ``grasps``."""

    result: GraspResult
    grasps: list[PlannedGrasp]
    gripper: Gripper
    rank: str
    tolerance: float
    error_bound: float
    torque_scale: float
    origin: tuple[float, ...]
    elapsed_s: float = 0.0
    extra: dict[str, Any] = field(default_factory=dict)

    @property
    def feasible(self) -> list[PlannedGrasp]:
        """The feasible grasps, in rank order."""
        return [g for g in self.grasps if g.feasible]

    @property
    def best(self) -> Optional[PlannedGrasp]:
        """The first feasible grasp, or None."""
        f = self.feasible
        return f[0] if f else None

    def by_index(self, index: int) -> PlannedGrasp:
        """The planned grasp of critical point ``index``."""
        for g in self.grasps:
            if g.index == index:
                return g
        raise AntipodalError(f"no critical point {index} (there are {len(self.grasps)})")

    def in_frame(self, pose: Pose) -> Plan:
        """The plan in the frame ``pose`` maps the object into: the result, every finger
        placement and the torque origin mapped (see :meth:`GraspResult.in_frame`)."""
        res = self.result.in_frame(pose)
        grasps = [
            dataclasses.replace(g.in_frame(pose), critical=res.critical_points[g.index]) for g in self.grasps
        ]
        origin = tuple(float(v) for v in pose.apply(np.asarray(self.origin, dtype=float)))
        return dataclasses.replace(self, result=res, grasps=grasps, origin=origin)

    def to_dict(self) -> dict[str, Any]:
        """The result's JSON document with per critical point "feasible", "clearance", "margin"
        (and a few more), plus "gripper", "ranking" (critical point indices in rank order) and
        "feasibility" (tolerance, tessellation error bound, torque scale and origin)."""
        doc = self.result.to_dict()
        for g in self.grasps:
            doc["critical_points"][g.index].update(g.to_dict())
        doc["gripper"] = self.gripper.to_dict()
        doc["ranking"] = [g.index for g in self.grasps]
        doc["feasibility"] = {
            "rank": self.rank,
            "tolerance": self.tolerance,
            "error_bound": self.error_bound,
            "torque_scale": self.torque_scale,
            "origin": list(self.origin),
            **self.extra,
        }
        return doc


@checked_call
@solver_errors()
def plan_grasps(
    obj: Union[Object2D, Sequence[BSplineCurve], Surface3D],
    mu: float = 0.3,
    gripper: Optional[Gripper] = None,
    rank: str = "margin",
    *,
    kappa: float = 1.0,
    threads: Optional[int] = None,
    torque_scale: Optional[float] = None,
    origin: Optional[Sequence[float]] = None,
    feasible_first: bool = True,
    gamma: float = 0.1,
    pose: Optional[Pose] = None,
) -> Plan:
    """Finds every critical point of E, places the gripper's fingers at each, certifies force
    closure (clarabel), computes the wrench margin and ranks them (see the module docs).

    2-D objects: point contacts with friction ``mu``; ``torque_scale``: the length dividing
    torques in the margin (default: the object's size); ``origin``: the torque reference
    (default: the area centroid). 3-D objects (:class:`SphericalProduct`,
    :class:`Superquadric`): soft fingers with torsional friction ``gamma`` (a length), the
    surface tessellated with a proven error bound, the margin about the volume centroid
    (``origin`` a 3-D point to override) with the object's radius about it as the default
    ``torque_scale``.

    ``pose``: where the object sits in the data's frame (e.g. ``Fit.pose``). The gripper's
    ``approach`` and ``origin`` are then given in the data's frame, and the plan comes back in it
    (contacts, normals, finger placements and approach axes; :meth:`Plan.in_frame`); widths,
    margins and gripper sizes are unchanged by a rigid motion.
    """
    if getattr(obj, "excluded", None):
        raise AntipodalError(
            "plan_grasps: the object carries excluded intervals, which grasp planning does not apply yet; "
            "pass list(obj) to plan without them, or use find_grasps"
        )
    if pose is not None:
        dim = 3 if isinstance(obj, (SphericalProduct, Superquadric)) else 2
        p = _pose(pose, dim)
        g0 = Gripper() if gripper is None else gripper
        g_obj = g0
        if isinstance(g0, Gripper) and g0.approach is not None and len(g0.approach) == dim:
            a = p.inverse().apply_vector(np.asarray(g0.approach, dtype=float))
            g_obj = dataclasses.replace(g0, approach=tuple(float(v) for v in a))
        org_obj = origin
        if origin is not None:
            o = np.asarray(origin, dtype=float)
            if o.shape == (dim,):
                org_obj = [float(v) for v in p.inverse().apply(o)]
        plan = plan_grasps(
            obj,
            mu,
            g_obj,
            rank,
            kappa=kappa,
            threads=threads,
            torque_scale=torque_scale,
            origin=org_obj,
            feasible_first=feasible_first,
            gamma=gamma,
        )
        return dataclasses.replace(plan.in_frame(p), gripper=g0)
    mu_f = positive(mu, "mu")
    kappa_f = positive(kappa, "kappa")
    g = Gripper() if gripper is None else gripper
    if not isinstance(g, Gripper):
        raise ArgumentTypeError(f"gripper must be an antipodal.Gripper, got {type(g).__name__}")
    if not isinstance(rank, str):
        raise ArgumentTypeError(f"rank must be a string such as 'margin' or 'stability,-width', got {rank!r}")
    ts = None if torque_scale is None else positive(torque_scale, "torque_scale")
    dim = 3 if isinstance(obj, (SphericalProduct, Superquadric)) else 2
    org = None
    if origin is not None:
        o = np.asarray(origin, dtype=float)
        if o.shape != (dim,) or not np.all(np.isfinite(o)):
            raise AntipodalError(f"origin must be a finite {dim}-D point, got {origin!r}")
        org = [float(v) for v in o]
    if g.approach is not None and len(g.approach) != dim:
        raise AntipodalError(f"the gripper's approach direction has {len(g.approach)} coordinates, the object {dim}")
    if dim == 3:
        return _plan_3d(obj, mu_f, kappa_f, g, rank, threads, ts, org, feasible_first, gamma)  # type: ignore[arg-type]
    pieces = _pieces(obj)  # type: ignore[arg-type]
    d = _native.plan_grasps_2d(
        [p.native for p in pieces],
        mu_f,
        kappa=kappa_f,
        threads=_threads(threads),
        rank=rank,
        torque_scale=ts,
        origin=org,
        feasible_first=bool(feasible_first),
        gripper=g.native_kwargs(),
    )
    single = isinstance(obj, BSplineCurve) or (len(pieces) == 1 and pieces[0].closed)
    spec = to_spec(pieces[0] if single else pieces)
    res = GraspResult.from_native(d["result"], mu_f, kappa_f, spec)
    grasps = [PlannedGrasp.from_native(p, res.critical_points[int(p["index"])]) for p in d["planned"]]
    return Plan(
        result=res,
        grasps=grasps,
        gripper=g,
        rank=rank,
        tolerance=float(d["tolerance"]),
        error_bound=float(d["error_bound"]),
        torque_scale=float(d["torque_scale"]),
        origin=(float(d["origin"][0]), float(d["origin"][1])),
        elapsed_s=float(d["elapsed_s"]),
    )


def _plan_3d(
    obj: Surface3D,
    mu: float,
    kappa: float,
    g: Gripper,
    rank: str,
    threads: Optional[int],
    ts: Optional[float],
    org: Optional[list[float]],
    feasible_first: bool,
    gamma: float,
) -> Plan:
    gm = _num(gamma, "gamma")
    d = _native.plan_grasps_3d(
        obj.native,
        mu,
        gamma=gm,
        kappa=kappa,
        threads=_threads(threads),
        rank=rank,
        torque_scale=ts,
        origin=org,
        feasible_first=bool(feasible_first),
        gripper=g.native_kwargs(),
    )
    res = GraspResult.from_native(d["result"], mu, kappa, surface_spec(obj))
    grasps = [PlannedGrasp.from_native(p, res.critical_points[int(p["index"])]) for p in d["planned"]]
    return Plan(
        result=res,
        grasps=grasps,
        gripper=g,
        rank=rank,
        tolerance=float(d["tolerance"]),
        error_bound=float(d["error_bound"]),
        torque_scale=float(d["torque_scale"]),
        origin=tuple(float(v) for v in d["origin"]),
        elapsed_s=float(d["elapsed_s"]),
        extra={"gamma": gm, "triangles": int(d["triangles"])},
    )


@checked_call
@solver_errors()
def certify(
    points: Any, normals: Any, mu: float, gamma: Optional[float] = None, torque_scale: float = 1.0
) -> dict[str, Any]:
    """The clarabel force-closure certificate of two contacts given as plain data: (2, 2) points
    and outward unit normals (point contacts with friction), or (2, 3) with ``gamma`` (soft
    fingers, torsion |tau_n| <= gamma f_n). Returns force_closure, slack, rank_sigma, iterations,
    witness (the internal contact forces)."""
    p = np.asarray(points, dtype=float)
    n = np.asarray(normals, dtype=float)
    if p.shape != n.shape or p.shape not in ((2, 2), (2, 3)):
        raise AntipodalError(f"points and normals must both be (2, 2) or (2, 3) arrays, got {p.shape} and {n.shape}")
    if p.shape == (2, 2):
        if gamma is not None:
            raise AntipodalError("gamma (torsional friction) applies to 3-D soft fingers only")
        return dict(_native.certify_2d(p.tolist(), n.tolist(), float(mu), float(torque_scale)))
    if gamma is None:
        raise AntipodalError("3-D contacts need gamma, the torsional friction coefficient (a length)")
    return dict(_native.certify_soft_3d(p.tolist(), n.tolist(), float(mu), float(gamma), float(torque_scale)))


@checked_call
@solver_errors()
def margin(
    points: Any,
    normals: Any,
    mu: float,
    gamma: Optional[float] = None,
    torque_scale: float = 1.0,
    origin: Optional[Any] = None,
) -> float:
    """The wrench margin of two contacts: exact in 2-D, the cross-polytope radius for 3-D soft
    fingers (``gamma`` given)."""
    p = np.asarray(points, dtype=float)
    n = np.asarray(normals, dtype=float)
    if p.shape != n.shape or p.shape not in ((2, 2), (2, 3)):
        raise AntipodalError(f"points and normals must both be (2, 2) or (2, 3) arrays, got {p.shape} and {n.shape}")
    dim = p.shape[1]
    o = np.zeros(dim) if origin is None else np.asarray(origin, dtype=float)
    if o.shape != (dim,):
        raise AntipodalError(f"origin must have {dim} coordinates, got {o.shape}")
    if dim == 2:
        if gamma is not None:
            raise AntipodalError("gamma (torsional friction) applies to 3-D soft fingers only")
        return float(_native.margin_2d(p.tolist(), n.tolist(), float(mu), float(torque_scale), o.tolist()))
    if gamma is None:
        raise AntipodalError("3-D contacts need gamma, the torsional friction coefficient (a length)")
    return float(
        _native.margin_soft_3d(p.tolist(), n.tolist(), float(mu), float(gamma), float(torque_scale), o.tolist())
    )


def draw_fingers(ax: Any, plan: Plan, feasible_only: bool = False) -> None:
    """Draws both fingers of every force-closure grasp: tip (disc or pad) and body, green when
    feasible, red when not."""
    from . import _optional

    _optional.require("matplotlib", "drawing the fingers")
    from matplotlib.patches import Circle, Polygon

    for g in plan.grasps:
        if not g.force_closure or (feasible_only and not g.feasible):
            continue
        color = "tab:green" if g.feasible else "tab:red"
        alpha = 0.35 if g.feasible else 0.5
        style = {"facecolor": color, "edgecolor": color, "alpha": alpha, "lw": 0.8, "zorder": 4}
        for f in g.fingers:
            n = np.asarray(f["normal"], dtype=float)
            t = np.array([-n[1], n[0]])
            a = np.asarray(f["axis"], dtype=float)
            b = np.array([-a[1], a[0]])
            c = np.asarray(f["tip_center"], dtype=float)
            if plan.gripper.box is None:
                ax.add_patch(Circle(tuple(c), float(plan.gripper.radius), **style))  # type: ignore[arg-type]
            else:
                w, th = plan.gripper.box
                corners = [c + s * 0.5 * th * n + q * 0.5 * w * t for s, q in ((-1, -1), (-1, 1), (1, 1), (1, -1))]
                ax.add_patch(Polygon(np.array(corners), closed=True, **style))
            length = float(f["body_length"])
            if length > 0:
                s = np.asarray(f["body_start"], dtype=float)
                hw = 0.5 * float(f["body_width"])
                body = [s - hw * b, s + hw * b, s + length * a + hw * b, s + length * a - hw * b]
                ax.add_patch(Polygon(np.array(body), closed=True, **style))


def save_plan_figure(obj: Any, plan: Plan, path: Any) -> Any:
    """The object with its grasps (as :func:`antipodal.plotting.save_object_figure`) and the
    fingers of every force-closure grasp drawn on it."""
    from . import plotting

    if isinstance(obj, (SphericalProduct, Superquadric)):
        from .plotting3d import save_surface_plan_figure

        return save_surface_plan_figure(obj, plan, path)
    plt = plotting._pyplot()
    fig, ax = plt.subplots(figsize=(7, 7))
    plotting.draw_object(ax, obj, plan.result)
    draw_fingers(ax, plan)
    ax.autoscale_view()
    ax.set_title(
        f"{len(plan.feasible)} feasible of {sum(1 for g in plan.grasps if g.force_closure)} force-closure grasps "
        "(fingers: green feasible, red blocked)",
        fontsize=9,
    )
    return plotting._save(fig, path)
