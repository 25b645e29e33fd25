"""Result objects of the grasp search: critical points, families, and the whole result.

The string-valued fields are :data:`typing.Literal` types (:data:`Kind`, :data:`GraspSense`,
:data:`Method`, :data:`Subset`, :data:`IndexMethod`, :data:`ProofMethod`): plain strings at run
time, so JSON documents and comparisons such as ``c.kind == "max"`` are unchanged, and checked
by a type checker. Reading a record with a value outside its type is an
:class:`~antipodal.AntipodalError`.

Every array a result holds is read-only (``arr.flags.writeable`` is False): the dataclasses are
frozen, and so is what they hold. Copy an array (``np.array(c.points)``) to change it.
"""

from __future__ import annotations

import dataclasses
import json
import os
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, Literal, Optional, cast, get_args

import numpy as np
import numpy.typing as npt

from .errors import AntipodalError

__all__ = [
    "CriticalPoint",
    "Family",
    "Family3D",
    "GraspResult",
    "TrustResult",
    "Kind",
    "GraspSense",
    "Method",
    "Subset",
    "IndexMethod",
    "ProofMethod",
]

if TYPE_CHECKING:
    from .pose import Pose

FloatArray = npt.NDArray[np.float64]

#: The Morse type of a critical point: 'min' (index 0), 'saddle', 'max' (index 2 in 2-D, 4 in
#: 3-D), or 'degenerate' (a singular Hessian).
Kind = Literal["min", "saddle", "max", "degenerate"]
#: The sense of an antipodal grasp: the fingers push towards each other ('squeezing') or apart
#: ('expanding'); None (not a value of this type) when the normals point the same way.
GraspSense = Literal["squeezing", "expanding"]
#: How a result was searched: 'subdivision' (every 2-D curve), 'multistart' or 'certified' (3-D).
Method = Literal["subdivision", "multistart", "certified"]
#: The paper's subsets of the 3-D contact space (Sec. V-B), D21 (both fingers off the poles)
#: to D26 (both on poles).
Subset = Literal["D21", "D22", "D23", "D24", "D25", "D26"]
#: How a 3-D point's Morse index was obtained.
IndexMethod = Literal["hessian", "sign_pattern", "flagged"]
#: The search behind a result's ``proof`` record ('reduction': a superquadric's symmetry reduction).
ProofMethod = Literal["subdivision", "multistart", "reduction"]

def _literal(value: Any, allowed: Any, name: str) -> Any:
    """`value` when it is one of the Literal type `allowed`'s strings, else an AntipodalError."""
    options = get_args(allowed)
    if value not in options:
        raise AntipodalError(f"{name} must be one of {', '.join(map(repr, options))}, got {value!r}")
    return value


def _sense(value: Any) -> Optional[GraspSense]:
    return None if value is None else cast(GraspSense, _literal(value, GraspSense, "grasp"))


def _frozen(value: Any, shape: Optional[tuple[int, ...]] = None) -> FloatArray:
    """A read-only float64 copy of `value` (reshaped to `shape` when given)."""
    a = np.array(value, dtype=np.float64)
    if shape is not None:
        a = a.reshape(shape)
    a.setflags(write=False)
    return a


def _freeze_fields(obj: Any, *names: str) -> None:
    """Replaces the named array fields of a frozen dataclass by read-only copies."""
    for name in names:
        v = getattr(obj, name)
        if v is not None:
            object.__setattr__(obj, name, _frozen(v))


# The HTML view (antipodal.interactive) draws these types, so it imports this module; it registers
# its renderer here (the package's __init__ imports it), and GraspResult.to_html calls it without
# this module importing it back.
_HTML_VIEW: Optional[Callable[..., str | Path]] = None


def register_html_view(render: Callable[..., str | Path]) -> None:
    """Sets the function :meth:`GraspResult.to_html` calls (``antipodal.interactive.to_html``)."""
    global _HTML_VIEW
    _HTML_VIEW = render


def _arr(value: Any, shape: tuple[int, ...]) -> FloatArray:
    return _frozen(value, shape)


def _opt_float(value: Any) -> Optional[float]:
    return None if value is None else float(value)


@dataclass(frozen=True, eq=False)
class CriticalPoint:
    """One critical point of the grasping energy off the diagonal: an antipodal point grasp.

    Built by the searches (:func:`antipodal.find_grasps`, :func:`antipodal.multistart`); read
    one back from its JSON record with :meth:`from_dict`. Arrays are read-only.

    Attributes
    ----------
    params : ndarray, shape (2,) or (4,)
        (u1, u2) on a curve, with u1 > u2 on one closed curve; (u1, v1, u2, v2) on a surface.
    points, normals : ndarray, shape (2, d)
        The contact points and outward unit normals, row k for finger k (d = 2 or 3).
    energy : float
        E = kappa/2 |p1 - p2|^2.
    width : float
        |p1 - p2|, the gripper opening.
    index : int
        The Morse index (number of negative Hessian eigenvalues).
    kind : Kind
        'min' | 'saddle' | 'max' | 'degenerate'.
    grasp : GraspSense or None
        'squeezing' | 'expanding', or None when the normals point the same way.
    min_friction : float
        The smallest mu making it force closure (inf when none does).
    force_closure : bool
        Force closure at the mu of the search.
    pieces : tuple of int
        The pieces the two fingers touch ((0, 0) on one closed curve).
    certified : bool
        Proved to be the only critical point in its box (Krawczyk; 3-D pole pair: its
        neighbourhood resolved). False for a multistart point and for a record that does not say.
    excluded : bool
        A width or interval filter removed it from the grasps.
    subset : Subset or None
        3-D only: 'D21'..'D26'.
    index_method : IndexMethod or None
        3-D only: 'hessian' | 'sign_pattern' | 'flagged'.
    local_degree : int or None
        3-D only: the point's term in the Morse identity ((-1)**index at a Morse point; at a
        spherical product's pole pair, where E is only C1, the local degree of grad E computed
        in the pole charts, which can be 0 or -2; None when unknown).
    hessian : ndarray, shape (2, 2), or None
        2-D: the Hessian of E in (u1, u2) at the point (None when the record has none; the 3-D
        solver's Hessian is in its chart coordinates and is not carried).
    residual : float or None
        How well the point solves the critical-point equations: |grad E| in 2-D, and in 3-D
        max(|d x n1|, |d x n2|) with d the unit chord (eqs. 3-5). None when the record has none.
    """

    params: FloatArray
    points: FloatArray
    normals: FloatArray
    energy: float
    width: float
    index: int
    kind: Kind
    grasp: Optional[GraspSense]
    min_friction: float
    force_closure: bool
    pieces: tuple[int, int] = (0, 0)
    certified: bool = False
    excluded: bool = False
    subset: Optional[Subset] = None
    index_method: Optional[IndexMethod] = None
    local_degree: Optional[int] = None
    hessian: Optional[FloatArray] = None
    residual: Optional[float] = None

    def __post_init__(self) -> None:
        _freeze_fields(self, "params", "points", "normals", "hessian")

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> CriticalPoint:
        """Reads a critical point from its record.

        Parameters
        ----------
        d : mapping
            A critical point as the native solvers return it or as :meth:`to_dict` writes it
            (``min_friction`` None stands for infinity).

        Returns
        -------
        CriticalPoint

        Raises
        ------
        AntipodalError
            When ``kind``, ``grasp``, ``subset`` or ``index_method`` is not one of its values.
        KeyError
            When a required field is missing. A missing ``certified`` reads as False: a record
            that does not say it was proved is not taken as proved.
        """
        pieces = d.get("pieces", (0, 0))
        dim = len(d["points"][0])  # 2 (planar) or 3 (surface: params are (u1, v1, u2, v2))
        mf = d["min_friction"]
        hess = d.get("hessian")
        subset, im = d.get("subset"), d.get("index_method")
        return cls(
            params=_arr(d["params"], (2 * (dim - 1),)),
            points=_arr(d["points"], (2, dim)),
            normals=_arr(d["normals"], (2, dim)),
            energy=float(d["energy"]),
            width=float(d["width"]),
            index=int(d["index"]),
            kind=cast(Kind, _literal(d["kind"], Kind, "kind")),
            grasp=_sense(d["grasp"]),
            min_friction=float("inf") if mf is None else float(mf),
            force_closure=bool(d["force_closure"]),
            pieces=(int(pieces[0]), int(pieces[1])),
            certified=bool(d.get("certified", False)),
            excluded=bool(d.get("excluded", False)),
            subset=None if subset is None else cast(Subset, _literal(subset, Subset, "subset")),
            index_method=None if im is None else cast(IndexMethod, _literal(im, IndexMethod, "index_method")),
            local_degree=None if d.get("local_degree") is None else int(d["local_degree"]),
            hessian=None if hess is None else _arr(hess, (len(hess), len(hess))),
            residual=_opt_float(d.get("residual")),
        )

    def to_dict(self) -> dict[str, Any]:
        """The JSON record of the point.

        Returns
        -------
        dict
            The fields as plain Python values (``min_friction`` None when infinite; ``hessian``
            and ``residual`` only when known), the form :meth:`from_dict` reads.
        """
        mf = self.min_friction
        extra: dict[str, Any] = {}
        if self.subset is not None:  # 3-D
            extra = {"subset": self.subset, "index_method": self.index_method, "local_degree": self.local_degree}
        known: dict[str, Any] = {}
        if self.hessian is not None:
            known["hessian"] = self.hessian.tolist()
        if self.residual is not None:
            known["residual"] = self.residual
        return extra | {
            "params": self.params.tolist(),
            "pieces": list(self.pieces),
            "points": self.points.tolist(),
            "normals": self.normals.tolist(),
            "energy": self.energy,
            "width": self.width,
            "index": self.index,
            "kind": self.kind,
            "grasp": self.grasp,
            # JSON has no infinity: a grasp that is never force closure has min_friction null
            "min_friction": mf if np.isfinite(mf) else None,
            "force_closure": self.force_closure,
            "certified": self.certified,
            "excluded": self.excluded,
        } | known

    def in_frame(self, pose: Pose) -> CriticalPoint:
        """The same critical point in the frame ``pose`` maps the object into.

        Parameters
        ----------
        pose : Pose
            Where the object sits in the data's frame.

        Returns
        -------
        CriticalPoint
            ``points`` mapped by ``pose`` and ``normals`` rotated; parameters, energy, width,
            Hessian and the classification do not change under a rigid motion.
        """
        return dataclasses.replace(self, points=pose.apply(self.points), normals=pose.apply_vector(self.normals))

    def __repr__(self) -> str:
        at = ", ".join(f"{p:.4f}" for p in self.params)
        sub = f"{self.subset}, " if self.subset else ""
        return (
            f"CriticalPoint({sub}{self.kind}, {self.grasp}, params=({at}), "
            f"energy={self.energy:.4g}, width={self.width:.4g}, force_closure={self.force_closure})"
        )


@dataclass(frozen=True, eq=False)
class Family:
    """A non-isolated set of critical chords on a curve: an arc in contact space (for instance
    every chord between two parallel straight edges). Arrays are read-only.

    Attributes
    ----------
    kind : str
        'arc'.
    pieces : tuple of int
        The pieces of the two fingers.
    start_params, end_params : ndarray, shape (2,)
        (u1, u2) at the two ends of the arc.
    start_points, end_points : ndarray, shape (2, 2)
        The contact points at the two ends.
    length : float
        The arc's length in contact space (parameter units).
    width_min, width_max : float
        The smallest and largest gripper opening along it.
    grasp : GraspSense or None
        The grasp sense at the middle of the arc.
    force_closure : bool
        Force closure at the mu of the search (at the middle of the arc).
    samples : ndarray, shape (k, 2)
        (u1, u2) parameters along the arc.
    morse_term : int or None
        Its term in the Morse identity when the arc is proved (exactly straight, parallel
        edges: the local degree of grad E round it, -1, 0 or 1), else None.
    proof : str
        How it was proved, or why its term is unknown.
    closed_loop : bool
        Whether the arc closes on itself.
    """

    kind: str
    pieces: tuple[int, int]
    start_params: FloatArray
    start_points: FloatArray
    end_params: FloatArray
    end_points: FloatArray
    length: float
    width_min: float
    width_max: float
    grasp: Optional[GraspSense]
    force_closure: bool
    samples: FloatArray = field(default_factory=lambda: np.zeros((0, 2)))
    morse_term: Optional[int] = None
    proof: str = ""
    closed_loop: bool = False

    def __post_init__(self) -> None:
        _freeze_fields(self, "start_params", "start_points", "end_params", "end_points", "samples")

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> Family:
        """Reads an arc from its record.

        Parameters
        ----------
        d : mapping
            An arc as the native solver returns it or as :meth:`to_dict` writes it.

        Returns
        -------
        Family
        """
        pieces = d.get("pieces", (0, 0))
        samples = np.asarray(d.get("samples", []), dtype=np.float64).reshape(-1, 2)
        return cls(
            kind=str(d.get("kind", "arc")),
            pieces=(int(pieces[0]), int(pieces[1])),
            start_params=_arr(d["start"]["params"], (2,)),
            start_points=_arr(d["start"]["points"], (2, 2)),
            end_params=_arr(d["end"]["params"], (2,)),
            end_points=_arr(d["end"]["points"], (2, 2)),
            length=float(d["length"]),
            width_min=float(d["width_min"]),
            width_max=float(d["width_max"]),
            grasp=_sense(d.get("grasp")),
            force_closure=bool(d.get("force_closure", False)),
            samples=samples,
            morse_term=None if d.get("morse_term") is None else int(d["morse_term"]),
            proof=str(d.get("proof", "")),
            closed_loop=bool(d.get("closed_loop", False)),
        )

    def to_dict(self) -> dict[str, Any]:
        """The JSON record of the arc.

        Returns
        -------
        dict
            The form :meth:`from_dict` reads.
        """
        return {
            "kind": self.kind,
            "pieces": list(self.pieces),
            "start": {"params": self.start_params.tolist(), "points": self.start_points.tolist()},
            "end": {"params": self.end_params.tolist(), "points": self.end_points.tolist()},
            "length": self.length,
            "width_min": self.width_min,
            "width_max": self.width_max,
            "grasp": self.grasp,
            "force_closure": self.force_closure,
            "closed_loop": self.closed_loop,
            "samples": self.samples.tolist(),
            "morse_term": self.morse_term,
            "proof": self.proof,
        }

    def in_frame(self, pose: Pose) -> Family:
        """The arc in the frame ``pose`` maps the object into.

        Parameters
        ----------
        pose : Pose
            Where the object sits in the data's frame.

        Returns
        -------
        Family
            The end points mapped by ``pose`` (``samples`` are parameters and do not change).
        """
        return dataclasses.replace(
            self, start_points=pose.apply(self.start_points), end_points=pose.apply(self.end_points)
        )


@dataclass(frozen=True, eq=False)
class Family3D:
    """A non-isolated set of critical pairs on a surface (for instance every diameter of a sphere).

    Attributes
    ----------
    kind : str
        'degenerate_set'.
    dimension : int
        The set's dimension (the Hessian's nullity).
    count : int
        How many converged points fell on it.
    width_min, width_max : float
        The smallest and largest width seen.
    grasp : GraspSense or None
        The grasp sense of its first point.
    force_closure : bool
        Force closure at mu (of its first point).
    samples : list of dict
        A few of its points, each {params: [u1, v1, u2, v2], points: [[x, y, z], [x, y, z]]}.
    morse_term : int or None
        Its term in the Morse identity when proved (0 for a circle that a rotation of the
        surface maps onto itself, 1 for every diameter of a sphere; docs/families.md), else None.
    """

    kind: str
    dimension: int
    count: int
    width_min: float
    width_max: float
    grasp: Optional[GraspSense]
    force_closure: bool
    samples: list[dict[str, Any]] = field(default_factory=list)
    morse_term: Optional[int] = None

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> Family3D:
        """Reads a set from its record.

        Parameters
        ----------
        d : mapping
            A set as the native solver returns it or as :meth:`to_dict` writes it.

        Returns
        -------
        Family3D
        """
        return cls(
            kind=str(d.get("kind", "degenerate_set")),
            dimension=int(d["dimension"]),
            count=int(d["count"]),
            width_min=float(d["width_min"]),
            width_max=float(d["width_max"]),
            grasp=_sense(d.get("grasp")),
            force_closure=bool(d.get("force_closure", False)),
            samples=[{"params": list(s["params"]), "points": [list(p) for p in s["points"]]} for s in d.get("samples", [])],
            morse_term=None if d.get("morse_term") is None else int(d["morse_term"]),
        )

    def to_dict(self) -> dict[str, Any]:
        """The JSON record of the set.

        Returns
        -------
        dict
            The form :meth:`from_dict` reads.
        """
        return {
            "kind": self.kind,
            "dimension": self.dimension,
            "count": self.count,
            "width_min": self.width_min,
            "width_max": self.width_max,
            "grasp": self.grasp,
            "force_closure": self.force_closure,
            "samples": self.samples,
            "morse_term": self.morse_term,
        }

    def in_frame(self, pose: Pose) -> Family3D:
        """The set in the frame ``pose`` maps the object into.

        Parameters
        ----------
        pose : Pose
            Where the object sits in the data's frame.

        Returns
        -------
        Family3D
            The sample points mapped by ``pose``.
        """
        samples = [dict(s, points=pose.apply(np.asarray(s["points"], dtype=float)).tolist()) for s in self.samples]
        return dataclasses.replace(self, samples=samples)


def _proof(d: Mapping[str, Any]) -> dict[str, Any]:
    """The ``proof`` record of a native or JSON result (older documents: from the box counts)."""
    p = d.get("proof")
    if p is None:
        method = "multistart" if d.get("method") == "multistart" else "subdivision"
        p = {"method": method, "boxes_examined": d.get("boxes_examined", 0),
             "unresolved_boxes": d.get("unresolved_boxes", 0), "singular_boxes": 0}
    stopped = p.get("stopped")
    return {
        "method": str(p["method"]),
        "boxes_examined": int(p["boxes_examined"]),
        "unresolved_boxes": int(p["unresolved_boxes"]),
        "singular_boxes": int(p["singular_boxes"]),
        "pairs_pruned": int(p.get("pairs_pruned", 0)),
        "stopped": None if stopped is None else str(stopped),
        "reason": None if stopped is None else _STOP_REASONS.get(str(stopped), str(stopped)),
    }


#: What ``proof['reason']`` says for each value of ``proof['stopped']``.
_STOP_REASONS = {
    "time_limit": "the time limit was reached before the search finished; the result is incomplete",
    "cancelled": "the search was cancelled before it finished; the result is incomplete",
}


@dataclass(frozen=True, eq=False)
class GraspResult:
    """Every critical point of E found on an object, with the completeness certificate.

    Returned by :func:`antipodal.find_grasps`; ``to_json()`` is the document ``antipodal grasps
    --json`` prints.

    Attributes
    ----------
    critical_points : list of CriticalPoint
        Every isolated critical point, sorted by (pieces, params).
    families : list of Family or Family3D
        Arcs of critical chords (2-D) or non-isolated sets (3-D).
    certified : bool
        Proved complete by subdivision, everywhere: True only when the search was a subdivision
        (``proof['method'] == 'subdivision'``: every 2-D curve, a spherical product or a
        superquadric with ``method='certified'``), every box was resolved, every family is
        proved with its term, and the Morse identity holds. A multistart result is never
        certified.
    morse_sum : int
        The sum of the local degrees of the isolated points; the identity reads
        ``morse_sum + morse_sum_families == morse_expected``.
    mu, kappa : float
        The friction coefficient and the spring constant of the search.
    object : dict
        The object's description in the file format (:func:`antipodal.to_spec`).
    global_max_index, global_min_index : int or None
        Indices into ``critical_points`` of :attr:`global_max` and :attr:`global_min`.
    unresolved_boxes, boxes_examined : int
        Two numbers of ``proof``, repeated.
    elapsed_s : float
        Wall time of the native search.
    threads : int
        Worker threads used (the result does not depend on it).
    method : Method
        'subdivision' (2-D), 'multistart' or 'certified' (3-D).
    morse_expected : int or None
        What the identity demands (0 for a closed curve, 1 for a sphere-like surface; None for
        open pieces, where no identity applies).
    subsets : list of dict
        3-D: how each of the paper's subsets D21..D26 was searched, {subset, how, found}.
    pose : Pose or None
        None while points are in the object's own frame, else the pose that mapped them into
        the data's frame (see :meth:`in_frame`).
    morse_sum_families : int
        The sum of the families' proved terms (2-D arcs, 3-D circles and spheres).
    morse_consistent : bool
        The Morse identity held with nothing degenerate and every family's term proved: what a
        multistart can check (consistent, not proved: pairs can be missing in cancelling couples).
    proof : dict
        The search's record {method, boxes_examined, unresolved_boxes, singular_boxes,
        pairs_pruned, stopped, reason}, the same in 2-D and 3-D (``pairs_pruned``: segment or
        patch pairs proved free of critical points by a bounding-volume test and not subdivided;
        ``stopped``: None, or 'time_limit' when the search ran out of its ``time_limit``,
        ``reason`` then saying so).
    starts, rounds : int or None
        3-D multistart: the Newton starts run and the rounds of starts (1 + extra rounds added
        when the Morse check failed); None for a subdivision.
    """

    critical_points: list[CriticalPoint]
    families: list[Family | Family3D]
    certified: bool
    morse_sum: int
    mu: float
    kappa: float
    object: dict[str, Any]
    global_max_index: Optional[int] = None
    global_min_index: Optional[int] = None
    unresolved_boxes: int = 0
    boxes_examined: int = 0
    elapsed_s: float = 0.0
    threads: int = 1
    method: Method = "subdivision"
    morse_expected: Optional[int] = None
    subsets: list[dict[str, Any]] = field(default_factory=list)
    pose: Optional[Pose] = None
    morse_sum_families: int = 0
    morse_consistent: bool = False
    proof: dict[str, Any] = field(default_factory=dict)
    starts: Optional[int] = None
    rounds: Optional[int] = None

    @classmethod
    def from_native(cls, d: Mapping[str, Any], mu: float, kappa: float, obj: dict[str, Any]) -> GraspResult:
        """Builds the result from a search's record.

        Parameters
        ----------
        d : mapping
            The dict the native searches return (``_native.find_grasps_2d`` / ``_3d``), or the
            document :meth:`to_dict` writes.
        mu, kappa : float
            The friction coefficient and spring constant of the search.
        obj : dict
            The object's description (:func:`antipodal.to_spec`).

        Returns
        -------
        GraspResult
        """
        gmax, gmin = d.get("global_max"), d.get("global_min")
        starts, rounds = d.get("starts"), d.get("rounds")
        return cls(
            critical_points=[CriticalPoint.from_dict(c) for c in d["critical_points"]],
            families=[Family3D.from_dict(f) if "dimension" in f else Family.from_dict(f) for f in d.get("families", [])],
            certified=bool(d["certified"]),
            morse_sum=int(d["morse_sum"]),
            mu=float(mu),
            kappa=float(kappa),
            object=obj,
            global_max_index=None if gmax is None else int(gmax),
            global_min_index=None if gmin is None else int(gmin),
            unresolved_boxes=int(d.get("unresolved_boxes", _proof(d)["unresolved_boxes"])),
            boxes_examined=int(d.get("boxes_examined", _proof(d)["boxes_examined"])),
            elapsed_s=float(d.get("elapsed_s", 0.0)),
            threads=int(d.get("threads", 1)),
            method=cast(Method, _literal(d.get("method", "subdivision"), Method, "method")),
            morse_expected=None if d.get("morse_expected") is None else int(d["morse_expected"]),
            subsets=[
                {"subset": str(s["subset"]), "how": str(s["how"]), "found": int(s["found"])}
                for s in d.get("subsets", [])
            ],
            morse_sum_families=int(d.get("morse_sum_families", 0)),
            morse_consistent=bool(d.get("morse_consistent", d["certified"])),
            proof=_proof(d),
            starts=None if starts is None else int(starts),
            rounds=None if rounds is None else int(rounds),
        )

    def in_frame(self, pose: Pose) -> GraspResult:
        """The result in the frame ``pose`` maps the object into (the data's frame).

        Parameters
        ----------
        pose : Pose
            Where the object sits in the data's frame (e.g. ``Fit.pose``).

        Returns
        -------
        GraspResult
            Every contact point mapped by ``pose``, normals rotated; ``object`` stays the
            object's own description and ``pose`` records the map (composed with any earlier one).
        """
        return dataclasses.replace(
            self,
            critical_points=[c.in_frame(pose) for c in self.critical_points],
            families=[f.in_frame(pose) for f in self.families],
            pose=pose if self.pose is None else pose @ self.pose,
        )

    @property
    def grasps(self) -> list[CriticalPoint]:
        """The force-closure critical points at mu that no width or interval filter excluded."""
        return [c for c in self.critical_points if c.force_closure and not c.excluded]

    @property
    def global_max(self) -> Optional[CriticalPoint]:
        """The force-closure, not excluded, critical point of largest energy: the paper's
        maximal grasp (None when there is none)."""
        i = self.global_max_index
        return None if i is None else self.critical_points[i]

    @property
    def global_min(self) -> Optional[CriticalPoint]:
        """The force-closure, not excluded, critical point of smallest energy (None when there
        is none). It need not be a local minimum of E (``global_min.kind`` says what it is);
        the paper's minimal grasp over the whole force-closure region can lie on the region's
        boundary: :func:`antipodal.trust` with ``maximize=False`` searches for it."""
        i = self.global_min_index
        return None if i is None else self.critical_points[i]

    def count(self, kind: Kind) -> int:
        """How many critical points are of one kind.

        Parameters
        ----------
        kind : {'min', 'saddle', 'max', 'degenerate'}
            The Morse type.

        Returns
        -------
        int

        Raises
        ------
        AntipodalError
            When ``kind`` is not one of the four.
        """
        _literal(kind, Kind, "kind")
        return sum(1 for c in self.critical_points if c.kind == kind)

    def to_dict(self) -> dict[str, Any]:
        """The JSON document of the result.

        Returns
        -------
        dict
            The shape ``antipodal grasps --json`` prints (``result.schema.json`` in the
            package's data); :meth:`from_native` reads it back.
        """
        native: dict[str, Any] = {}
        if self.starts is not None:
            native["starts"] = self.starts
        if self.rounds is not None:
            native["rounds"] = self.rounds
        return {
            "object": self.object,
            "mu": self.mu,
            "kappa": self.kappa,
            "certified": self.certified,
            "morse_sum": self.morse_sum,
            "unresolved_boxes": self.unresolved_boxes,
            "boxes_examined": self.boxes_examined,
            "critical_points": [c.to_dict() for c in self.critical_points],
            "families": [f.to_dict() for f in self.families],
            "global_max": self.global_max_index,
            "global_min": self.global_min_index,
            "elapsed_s": self.elapsed_s,
            "threads": self.threads,
            "method": self.method,
            "morse_expected": self.morse_expected,
            "subsets": [dict(s) for s in self.subsets],
            "morse_sum_families": self.morse_sum_families,
            "morse_consistent": self.morse_consistent,
            "proof": dict(self.proof),
        } | native | ({} if self.pose is None else {"pose": self.pose.to_dict()})

    def to_json(self, indent: Optional[int] = 1) -> str:
        """The JSON document of the result as a string.

        Parameters
        ----------
        indent : int or None, optional
            Indentation of the JSON text (None: one line). Default 1.

        Returns
        -------
        str
            ``json.dumps(self.to_dict())``; never contains NaN or Infinity.
        """
        return json.dumps(self.to_dict(), indent=indent, allow_nan=False)

    def to_html(self, path: Optional[str | os.PathLike[str]] = None, obj: Any = None, plan: Any = None) -> str | Path:
        """The interactive view of the result: one self-contained, offline HTML page (plotly, its
        JS embedded) with the object, every critical pair coloured by kind with hover text, and
        filters by kind and force closure (:func:`antipodal.to_html`).

        Parameters
        ----------
        path : str or path, optional
            Where to write the page. Default: return it as a string.
        obj : object, optional
            The object to draw (default: the one ``self.object`` describes).
        plan : Plan, optional
            A plan of this result, whose fingers and margins are then shown.

        Returns
        -------
        str or Path
            The page, or ``path`` when given.

        Raises
        ------
        MissingDependencyError
            (an ``ImportError``) Without plotly: ``pip install 'antipodal[html]'``.
        """
        if _HTML_VIEW is None:  # pragma: no cover - the package's __init__ registers it
            raise RuntimeError("the HTML view (antipodal.interactive) is not loaded")
        return _HTML_VIEW(self, path, obj=obj, plan=plan)

    def __repr__(self) -> str:
        return (
            f"GraspResult({len(self.critical_points)} critical points: {self.count('min')} min, "
            f"{self.count('saddle')} saddle, {self.count('max')} max, {self.count('degenerate')} degenerate; "
            f"{len(self.families)} families; certified={self.certified}, "
            f"morse_consistent={self.morse_consistent}, morse_sum={self.morse_sum})"
        )


@dataclass(frozen=True, eq=False)
class TrustResult:
    """The outcome of the paper's TRUST optimiser (:func:`antipodal.trust`): one global
    extremum and the path to it. Arrays are read-only.

    Attributes
    ----------
    params : ndarray, shape (2,) or (4,)
        (u1, u2) on a curve; (p1, q1, p2, q2) on a 3-D object.
    points : ndarray, shape (2, 2) or (2, 3)
        The two contact points.
    energy : float
        E at the point.
    visited : list of (ndarray, float)
        The local extrema met on the way, (params, energy).
    evaluations : int
        Evaluations of E.
    elapsed_s : float
        Wall time.
    critical : bool
        Whether the point is a critical point of E (an antipodal grasp); for the minimal grasp
        TRUST may instead stop on the boundary of the force-closure region.
    stopped : str or None
        Why the sweep ended early: ``"time_limit"``, ``"cancelled"`` or ``"budget"`` (its
        bounded number of flow steps); None for a full sweep.
    """

    params: FloatArray
    points: FloatArray
    energy: float
    visited: list[tuple[FloatArray, float]]
    evaluations: int
    elapsed_s: float
    critical: bool = True
    stopped: Optional[str] = None

    def __post_init__(self) -> None:
        _freeze_fields(self, "params", "points")
        object.__setattr__(self, "visited", [(_frozen(p), float(e)) for p, e in self.visited])

    @classmethod
    def from_native(cls, d: Mapping[str, Any]) -> TrustResult:
        """Builds the result from the dict ``_native.trust_2d`` / ``trust_3d`` return.

        Parameters
        ----------
        d : mapping
            {params, points, energy, visited, evaluations, critical, stopped, elapsed_s}.

        Returns
        -------
        TrustResult
        """
        k = len(d["params"])
        dim = 3 if k == 4 else 2
        return cls(
            params=_arr(d["params"], (k,)),
            points=_arr(d["points"], (2, dim)),
            energy=float(d["energy"]),
            visited=[(_arr(v["params"], (k,)), float(v["energy"])) for v in d.get("visited", [])],
            evaluations=int(d.get("evaluations", 0)),
            elapsed_s=float(d.get("elapsed_s", 0.0)),
            critical=bool(d.get("critical", True)),
            stopped=d.get("stopped"),
        )
