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
import os
import reprlib
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Optional, Union

import numpy as np

from . import _native, _progress
from ._checks import checked_call, finite, positive
from ._curve import BSplineCurve
from ._report import format_plan
from .errors import AntipodalError, ArgumentTypeError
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
    if isinstance(value, complex):
        raise AntipodalError(f"{name} must be a real number, got {value!r}")
    try:
        v = float(value)
    except (TypeError, ValueError, OverflowError):
        raise AntipodalError(f"{name} must be a number, got {reprlib.repr(value)}") from None
    if math.isnan(v) or (math.isinf(v) and not allow_inf) or v < lo or (strict and v <= lo):
        raise AntipodalError(f"{name} must be {'>' if strict else '>='} {lo:g} and finite, got {v}")
    return v


@dataclass(frozen=True)
class Gripper:
    """A parallel-jaw gripper.

    Parameters
    ----------
    min_opening, max_opening : float, optional
        The range of grasp widths (distance between the contacts) the jaws can hold (default
        0 and inf).
    radius : float or None, optional
        A round fingertip of this radius (default 0.01): a disc touching the object, its centre
        offset by the radius along the normal.
    box : (float, float), optional
        A flat fingertip (width, thickness) instead of a round one.
    finger_length : float, optional
        The finger's body beyond the tip (default 0: tip only).
    body_width : float, optional
        The body's width (default: the tip's).
    approach : sequence of float, optional
        None (each finger along its contact's outward normal), or a direction both fingers
        move along.
    cone_half_angle : float, optional
        With ``approach``: a cone of directions about it (radians), of which the member nearest
        the normal is used.
    tolerance : float, optional
        Tolerated penetration (default 1e-3 of the object's size).

    Attributes
    ----------
    The parameters, as given.

    Raises
    ------
    AntipodalError
        For a negative or non-finite size, ``max_opening < min_opening``, no fingertip, a zero
        approach direction or a cone without an axis.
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
            except (TypeError, ValueError, OverflowError):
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
        """The gripper as the native planner takes it.

        Returns
        -------
        dict
            The keyword arguments of :func:`antipodal._native.plan_grasps_2d` (``gripper=``).
        """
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
        """The gripper as JSON-ready data (the ``gripper`` of a plan's document).

        Returns
        -------
        dict
            The sizes given (``max_opening`` None when infinite; ``radius`` or ``box``).
        """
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
    certificate, margin and stability.

    Attributes
    ----------
    index : int
        The critical point's position in ``Plan.result.critical_points``.
    critical : CriticalPoint
        The critical point itself.
    feasible : bool
        Force closure (certified), not excluded, within the opening, and collision free.
    opening_ok, collision_free : bool
        The two gripper checks.
    clearance : float
        The smallest distance between a finger and the object (negative: penetration).
    tip_clearance, body_clearance : tuple
        Per finger, of the tip and of the body (None: no body).
    finger_gap : float
        The distance between the two fingers.
    blocked_by : tuple of str
        What blocks an infeasible grasp ('opening', 'tip 1', 'body 2', ...).
    margin : float
        The wrench margin (docs/force-closure.md).
    force_closure : bool
        The clarabel certificate's verdict.
    slack : float
        The certificate's slack.
    stability, stable : float, bool
        The grasp's stiffness measure and whether it is stable.
    fingers : tuple of dict
        The two finger placements: contact, normal, tip_center, axis, body_start, body_length,
        body_width.
    """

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
        """Builds a planned grasp from the native planner's record.

        Parameters
        ----------
        d : mapping
            One entry of the native plan's ``planned`` list.
        critical : CriticalPoint
            The critical point it plans.

        Returns
        -------
        PlannedGrasp
        """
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
        """The fields a plan adds to each critical point of the JSON document.

        Returns
        -------
        dict
            feasible, clearance, margin, opening_ok, collision_free, blocked_by, stable.
        """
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
        """The planned grasp in the frame ``pose`` maps the object into.

        Parameters
        ----------
        pose : Pose
            Where the object sits in the data's frame.

        Returns
        -------
        PlannedGrasp
            Its contact, fingers and approach axes mapped by ``pose``.
        """
        fingers = tuple(_finger_in_frame(f, pose) for f in self.fingers)
        return dataclasses.replace(self, critical=self.critical.in_frame(pose), fingers=(fingers[0], fingers[1]))

    def __repr__(self) -> str:
        return (
            f"PlannedGrasp(#{self.index + 1} {self.critical.kind}/{self.critical.grasp}, feasible={self.feasible}, "
            f"clearance={self.clearance:.4g}, margin={self.margin:.4g}, blocked_by={list(self.blocked_by)})"
        )


@dataclass(frozen=True, eq=False)
class Plan:
    """The answer of :func:`plan_grasps`.

    Attributes
    ----------
    result : GraspResult
        The search.
    grasps : list of PlannedGrasp
        Every critical point planned, in rank order (``feasible`` and ``best`` pick from it).
    gripper : Gripper
        The gripper planned for.
    rank : str
        The ranking keys.
    tolerance, error_bound : float
        The tolerated penetration and the tessellation's proven error bound.
    torque_scale : float
        The length dividing torques in the margin.
    origin : tuple of float
        The torque reference point.
    elapsed_s : float
        Wall time of the planning.
    extra : dict
        More of the planner's record (3-D).
    """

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
        """The planned grasp of one critical point.

        Parameters
        ----------
        index : int
            The critical point's position in ``result.critical_points``.

        Returns
        -------
        PlannedGrasp

        Raises
        ------
        AntipodalError
            When there is no such critical point.
        """
        for g in self.grasps:
            if g.index == index:
                return g
        raise AntipodalError(f"no critical point {index} (there are {len(self.grasps)})")

    def in_frame(self, pose: Pose) -> Plan:
        """The plan in the frame ``pose`` maps the object into.

        Parameters
        ----------
        pose : Pose
            Where the object sits in the data's frame.

        Returns
        -------
        Plan
            The result, every finger placement and the torque origin mapped (see
            :meth:`GraspResult.in_frame`).
        """
        res = self.result.in_frame(pose)
        grasps = [
            dataclasses.replace(g.in_frame(pose), critical=res.critical_points[g.index]) for g in self.grasps
        ]
        origin = tuple(float(v) for v in pose.apply(np.asarray(self.origin, dtype=float)))
        return dataclasses.replace(self, result=res, grasps=grasps, origin=origin)

    def to_html(self, path: Optional[Union[str, os.PathLike[str]]] = None, obj: Any = None) -> Union[str, Path]:
        """The interactive view of the plan: :meth:`GraspResult.to_html` with both fingers of every
        force-closure grasp drawn (cyan feasible, purple not) and the margins, clearances and
        feasibility in the hover text and the table.

        Parameters
        ----------
        path : str or path, optional
            Where to write the page. Default: return it as a string.
        obj : object, optional
            The object to draw (default: the one ``self.result.object`` describes).

        Returns
        -------
        str or Path
            The page, or ``path`` when given.

        Raises
        ------
        MissingDependencyError
            (an ``ImportError``) Without plotly: ``pip install 'antipodal[html]'``.
        """
        return self.result.to_html(path, obj=obj, plan=self)

    def to_dict(self) -> dict[str, Any]:
        """The plan's JSON document (what ``antipodal grasps --finger-radius R --json`` prints).

        Returns
        -------
        dict
            The result's document with per critical point "feasible", "clearance", "margin"
            (and a few more), plus "gripper", "ranking" (critical point indices in rank order)
            and "feasibility" (tolerance, tessellation error bound, torque scale and origin).
        """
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
    time_limit: Optional[float] = None,
    progress: _progress.Progress = None,
) -> Plan:
    """Every critical point of E with the gripper's fingers placed, force closure certified
    (clarabel), the wrench margin computed, and the grasps ranked (see the module docs).

    Parameters
    ----------
    obj : BSplineCurve, list of BSplineCurve, SphericalProduct or Superquadric
        The object (2-D: point contacts with friction; 3-D: soft fingers).
    mu : float, optional
        Friction coefficient, > 0 (default 0.3).
    gripper : Gripper, optional
        The gripper (default ``Gripper()``).
    rank : str, optional
        Comma-separated ranking keys among margin, min_friction, width, energy, stability,
        clearance; a leading '-' reverses one (default 'margin').
    kappa : float, optional
        Spring constant of E, > 0 (default 1).
    threads : int, optional
        Worker threads (None: all cores).
    torque_scale : float, optional
        The length dividing torques in the margin (default: the object's size; 3-D: its radius
        about the volume centroid).
    origin : sequence of float, optional
        The torque reference (default: the area centroid; 3-D: the volume centroid).
    feasible_first : bool, optional
        Rank the feasible grasps first (default True).
    gamma : float, optional
        3-D: torsional friction of the soft fingers, a length (default 0.1). The surface is
        tessellated with a proven error bound for the interference checks.
    pose : Pose, optional
        Where the object sits in the data's frame (e.g. ``Fit.pose``). The gripper's
        ``approach`` and ``origin`` are then given in the data's frame, and the plan comes back
        in it (contacts, normals, finger placements and approach axes; :meth:`Plan.in_frame`);
        widths, margins and gripper sizes are unchanged by a rigid motion.
    time_limit : float, optional
        Seconds for the search, as for :func:`antipodal.find_grasps` (an incomplete result is
        planned as it is, and says so).
    progress : callable or bool, optional
        A callable(done, total), or True for a tqdm bar; Ctrl-C interrupts the search
        (``KeyboardInterrupt``).

    Returns
    -------
    Plan
        ``grasps`` ranked, ``feasible``, ``best``, and the search's ``result``.

    Raises
    ------
    AntipodalError
        For bad input, and for an object that carries excluded intervals (not applied by the
        planner yet).
    ArgumentTypeError
        When ``gripper`` is not a Gripper or ``rank`` not a string.
    SolverError
        When the conic solver of a certificate fails on valid input.
    """
    _check_plannable(obj)
    if pose is not None:
        dim = _dimension(obj)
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
            time_limit=time_limit,
            progress=progress,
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
    dim = _dimension(obj)
    org = _origin(origin, dim)
    _check_approach(g, dim)
    control: dict[str, Any] = {
        "time_limit": _progress.time_limit(time_limit),
        "progress": _progress.callback(progress, "plan_grasps"),
    }
    if dim == 3:
        return _plan_3d(obj, mu_f, kappa_f, g, rank, threads, ts, org, feasible_first, gamma, control)  # type: ignore[arg-type]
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
        **control,
    )
    single = isinstance(obj, BSplineCurve) or (len(pieces) == 1 and pieces[0].closed)
    return _plan_of(d, mu_f, kappa_f, to_spec(pieces[0] if single else pieces), g, rank, None)


def _dimension(obj: Any) -> int:
    """3 for a surface, 2 for anything else (a curve, a list of pieces)."""
    return 3 if isinstance(obj, (SphericalProduct, Superquadric)) else 2


def _check_plannable(obj: Any) -> None:
    """Refuses an object carrying excluded intervals, which the planner does not apply."""
    if getattr(obj, "excluded", None):
        raise AntipodalError(
            "plan_grasps: the object carries excluded intervals, which grasp planning does not apply yet; "
            "pass list(obj) to plan without them, or use find_grasps"
        )


def _origin(origin: Any, dim: int) -> Optional[list[float]]:
    """The torque reference as a finite point of the object's dimension (None stays None)."""
    if origin is None:
        return None
    o = np.asarray(origin, dtype=float)
    if o.shape != (dim,) or not np.all(np.isfinite(o)):
        raise AntipodalError(f"origin must be a finite {dim}-D point, got {origin!r}")
    return [float(v) for v in o]


def _check_approach(g: Gripper, dim: int) -> None:
    """The gripper's approach direction, when given, has the object's dimension."""
    if g.approach is not None and len(g.approach) != dim:
        raise AntipodalError(f"the gripper's approach direction has {len(g.approach)} coordinates, the object {dim}")


def _plan_of(
    d: Mapping[str, Any],
    mu: float,
    kappa: float,
    spec: dict[str, Any],
    g: Gripper,
    rank: str,
    gamma: Optional[float],
) -> Plan:
    """A :class:`Plan` from the native planner's dict (``plan_grasps_2d`` / ``plan_grasps_3d``
    or a slot of ``plan_grasps_many``); ``gamma`` is given for a 3-D object, None in 2-D."""
    res = GraspResult.from_native(d["result"], mu, kappa, spec)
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
        extra={} if gamma is None else {"gamma": gamma, "triangles": int(d["triangles"])},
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
    control: dict[str, Any],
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
        **control,
    )
    return _plan_of(d, mu, kappa, surface_spec(obj), g, rank, gm)


@checked_call
def certify(
    points: Any, normals: Any, mu: float, gamma: Optional[float] = None, torque_scale: float = 1.0
) -> dict[str, Any]:
    """The clarabel force-closure certificate of two contacts given as plain data.

    Parameters
    ----------
    points, normals : array_like, shape (2, 2) or (2, 3)
        The contacts and their outward unit normals: point contacts with friction in 2-D, soft
        fingers in 3-D.
    mu : float
        Friction coefficient.
    gamma : float, optional
        3-D only (required there): torsional friction, |tau_n| <= gamma f_n.
    torque_scale : float, optional
        The length dividing torques (default 1).

    Returns
    -------
    dict
        force_closure (bool), slack, rank_sigma, iterations, witness (the internal contact
        forces).

    Raises
    ------
    AntipodalError
        For shapes that disagree, or ``gamma`` given in 2-D / missing in 3-D.
    SolverError
        When the conic solver fails.
    """
    p, n = _contacts(points, normals)
    mu_f, ts = finite(mu, "mu"), finite(torque_scale, "torque_scale")
    if p.shape == (2, 2):
        if gamma is not None:
            raise AntipodalError("gamma (torsional friction) applies to 3-D soft fingers only")
        return dict(_native.certify_2d(p.tolist(), n.tolist(), mu_f, ts))
    if gamma is None:
        raise AntipodalError("3-D contacts need gamma, the torsional friction coefficient (a length)")
    return dict(_native.certify_soft_3d(p.tolist(), n.tolist(), mu_f, finite(gamma, "gamma"), ts))


def _array(value: Any, name: str) -> np.ndarray:
    try:
        return np.asarray(value, dtype=float)
    except (TypeError, ValueError, OverflowError):
        raise AntipodalError(f"{name} must be an array of numbers, got {reprlib.repr(value)}") from None


def _contacts(points: Any, normals: Any) -> tuple[np.ndarray, np.ndarray]:
    """Two contacts' points and normals as float arrays of one shape, (2, 2) or (2, 3)."""
    p, n = _array(points, "points"), _array(normals, "normals")
    if p.shape != n.shape or p.shape not in ((2, 2), (2, 3)):
        raise AntipodalError(f"points and normals must both be (2, 2) or (2, 3) arrays, got {p.shape} and {n.shape}")
    return p, n


@checked_call
def margin(
    points: Any,
    normals: Any,
    mu: float,
    gamma: Optional[float] = None,
    torque_scale: float = 1.0,
    origin: Optional[Any] = None,
) -> float:
    """The wrench margin of two contacts: exact in 2-D, the cross-polytope radius for 3-D soft
    fingers (docs/force-closure.md).

    Parameters
    ----------
    points, normals : array_like, shape (2, 2) or (2, 3)
        The contacts and their outward unit normals.
    mu : float
        Friction coefficient.
    gamma : float, optional
        3-D only (required there): torsional friction.
    torque_scale : float, optional
        The length dividing torques (default 1).
    origin : array_like, optional
        The torque reference point (default: the origin).

    Returns
    -------
    float
        The margin (0 when not force closure).

    Raises
    ------
    AntipodalError
        For shapes that disagree, or ``gamma`` given in 2-D / missing in 3-D.
    """
    p, n = _contacts(points, normals)
    mu_f, ts = finite(mu, "mu"), finite(torque_scale, "torque_scale")
    dim = p.shape[1]
    o = np.zeros(dim) if origin is None else _array(origin, "origin")
    if o.shape != (dim,):
        raise AntipodalError(f"origin must have {dim} coordinates, got {o.shape}")
    if dim == 2:
        if gamma is not None:
            raise AntipodalError("gamma (torsional friction) applies to 3-D soft fingers only")
        return float(_native.margin_2d(p.tolist(), n.tolist(), mu_f, ts, o.tolist()))
    if gamma is None:
        raise AntipodalError("3-D contacts need gamma, the torsional friction coefficient (a length)")
    return float(
        _native.margin_soft_3d(p.tolist(), n.tolist(), mu_f, finite(gamma, "gamma"), ts, o.tolist())
    )


def draw_fingers(ax: Any, plan: Plan, feasible_only: bool = False) -> None:
    """Draws both fingers of every force-closure grasp of a 2-D plan: tip (disc or pad) and
    body, green when feasible, red when not.

    Parameters
    ----------
    ax : matplotlib Axes
        Where to draw.
    plan : Plan
        A 2-D plan.
    feasible_only : bool, optional
        Draw only the feasible grasps (default False).

    Raises
    ------
    MissingDependencyError
        (an ``ImportError``) Without matplotlib (``pip install 'antipodal[plot]'``).
    """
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
    """Writes the object with its grasps and the fingers of every force-closure grasp.

    Parameters
    ----------
    obj : BSplineCurve, list of BSplineCurve, SphericalProduct or Superquadric
        The object planned.
    plan : Plan
        Its plan.
    path : str or path
        The image file (the format from its extension).

    Returns
    -------
    Path
        The file written.

    Raises
    ------
    MissingDependencyError
        (an ``ImportError``) Without matplotlib (``pip install 'antipodal[plot]'``).
    """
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
