"""Result objects of the grasp search: critical points, families, and the whole result."""

from __future__ import annotations

import dataclasses
import json
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Optional

import numpy as np
import numpy.typing as npt

__all__ = ["CriticalPoint", "Family", "Family3D", "GraspResult", "TrustResult"]

if TYPE_CHECKING:
    from .pose import Pose

FloatArray = npt.NDArray[np.float64]


def _arr(value: Any, shape: tuple[int, ...]) -> FloatArray:
    return np.asarray(value, dtype=np.float64).reshape(shape)


def _opt_float(value: Any) -> Optional[float]:
    return None if value is None else float(value)


@dataclass(frozen=True, eq=False)
class CriticalPoint:
    """One critical point of the grasping energy off the diagonal: an antipodal point grasp.

    ``params`` (u1, u2) with u1 > u2 on one closed curve; ``points`` and ``normals`` (2, 2), row k
    for finger k; ``index`` the Morse index (number of negative Hessian eigenvalues); ``kind``
    'min' | 'saddle' | 'max' | 'degenerate'; ``grasp`` 'squeezing' | 'expanding' | None (normals
    pointing the same way); ``min_friction`` the smallest mu making it force closure;
    ``force_closure`` at the mu of the search; ``excluded`` when a width or interval filter
    removed it from the grasps; ``certified`` when proved unique in its box. 3-D only:
    ``subset`` ('D21'..'D26'), ``index_method`` ('hessian' | 'sign_pattern' | 'flagged') and
    ``local_degree``, the point's term in the Morse identity ((-1)**index at a Morse point; at
    a spherical product's pole pair, where E is only C1, the local degree of grad E computed in
    the pole charts, which can be 0 or -2; None when unknown).
    """

    params: FloatArray
    points: FloatArray
    normals: FloatArray
    energy: float
    width: float
    index: int
    kind: str
    grasp: Optional[str]
    min_friction: float
    force_closure: bool
    pieces: tuple[int, int] = (0, 0)
    certified: bool = True
    excluded: bool = False
    subset: Optional[str] = None  # 3-D: 'D21'..'D26'
    index_method: Optional[str] = None  # 3-D: 'hessian' | 'sign_pattern' | 'flagged'
    local_degree: Optional[int] = None  # 3-D: the term in the Morse identity

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> CriticalPoint:
        pieces = d.get("pieces", (0, 0))
        dim = len(d["points"][0])  # 2 (planar) or 3 (surface: params are (u1, v1, u2, v2))
        return cls(
            params=_arr(d["params"], (2 * (dim - 1),)),
            points=_arr(d["points"], (2, dim)),
            normals=_arr(d["normals"], (2, dim)),
            energy=float(d["energy"]),
            width=float(d["width"]),
            index=int(d["index"]),
            kind=str(d["kind"]),
            grasp=None if d["grasp"] is None else str(d["grasp"]),
            min_friction=float(d["min_friction"]),
            force_closure=bool(d["force_closure"]),
            pieces=(int(pieces[0]), int(pieces[1])),
            certified=bool(d.get("certified", True)),
            excluded=bool(d.get("excluded", False)),
            subset=d.get("subset"),
            index_method=d.get("index_method"),
            local_degree=None if d.get("local_degree") is None else int(d["local_degree"]),
        )

    def to_dict(self) -> dict[str, Any]:
        mf = self.min_friction
        extra: dict[str, Any] = {}
        if self.subset is not None:  # 3-D
            extra = {"subset": self.subset, "index_method": self.index_method, "local_degree": self.local_degree}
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
        }

    def in_frame(self, pose: Pose) -> CriticalPoint:
        """The same critical point with ``points`` mapped by ``pose`` and ``normals`` rotated
        (parameters, energy, width and the classification do not change under a rigid motion)."""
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
    """A non-isolated set of critical chords (an arc in contact space, e.g. between parallel edges).

    ``morse_term`` is its term in the Morse identity when the arc is proved (exactly straight,
    parallel edges: the local degree of grad E round it, -1, 0 or 1), else None; ``proof`` says
    how it was proved or why its term is unknown.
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
    grasp: Optional[str]
    force_closure: bool
    samples: FloatArray = field(default_factory=lambda: np.zeros((0, 2)))
    morse_term: Optional[int] = None
    proof: str = ""

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> Family:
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
            grasp=None if d.get("grasp") is None else str(d["grasp"]),
            force_closure=bool(d.get("force_closure", False)),
            samples=samples,
            morse_term=None if d.get("morse_term") is None else int(d["morse_term"]),
            proof=str(d.get("proof", "")),
        )

    def to_dict(self) -> dict[str, Any]:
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
            "samples": self.samples.tolist(),
            "morse_term": self.morse_term,
            "proof": self.proof,
        }


    def in_frame(self, pose: Pose) -> Family:
        """The family with its end points mapped by ``pose`` (``samples`` are parameters)."""
        return dataclasses.replace(
            self, start_points=pose.apply(self.start_points), end_points=pose.apply(self.end_points)
        )


@dataclass(frozen=True, eq=False)
class Family3D:
    """A non-isolated set of critical pairs on a surface (e.g. every diameter of a sphere).

    ``morse_term`` is its term in the Morse identity when proved (0 for a circle that a rotation
    of the surface maps onto itself, 1 for every diameter of a sphere; docs/families.md), else
    None.
    """

    kind: str
    dimension: int
    count: int
    width_min: float
    width_max: float
    grasp: Optional[str]
    force_closure: bool
    samples: list[dict[str, Any]] = field(default_factory=list)
    morse_term: Optional[int] = None

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> Family3D:
        return cls(
            kind=str(d.get("kind", "degenerate_set")),
            dimension=int(d["dimension"]),
            count=int(d["count"]),
            width_min=float(d["width_min"]),
            width_max=float(d["width_max"]),
            grasp=d.get("grasp"),
            force_closure=bool(d.get("force_closure", False)),
            samples=[{"params": list(s["params"]), "points": [list(p) for p in s["points"]]} for s in d.get("samples", [])],
            morse_term=None if d.get("morse_term") is None else int(d["morse_term"]),
        )

    def to_dict(self) -> dict[str, Any]:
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
        """The set with its sample points mapped by ``pose``."""
        samples = [dict(s, points=pose.apply(np.asarray(s["points"], dtype=float)).tolist()) for s in self.samples]
        return dataclasses.replace(self, samples=samples)


def _proof(d: Mapping[str, Any]) -> dict[str, Any]:
    """The ``proof`` record of a native or JSON result (older documents: from the box counts)."""
    p = d.get("proof")
    if p is None:
        method = "multistart" if d.get("method") == "multistart" else "subdivision"
        p = {"method": method, "boxes_examined": d.get("boxes_examined", 0),
             "unresolved_boxes": d.get("unresolved_boxes", 0), "singular_boxes": 0}
    return {
        "method": str(p["method"]),
        "boxes_examined": int(p["boxes_examined"]),
        "unresolved_boxes": int(p["unresolved_boxes"]),
        "singular_boxes": int(p["singular_boxes"]),
    }


@dataclass(frozen=True, eq=False)
class GraspResult:
    """Every critical point of E found on an object, with the completeness certificate.

    ``certified`` means proved complete by subdivision, everywhere: True only when the search
    was a subdivision (``proof['method'] == 'subdivision'``: every 2-D curve, a spherical product
    or a superquadric with ``method='certified'``), every box was resolved, every family is proved
    with its term, and the Morse identity holds. A multistart result is never certified;
    ``morse_consistent`` says whether its Morse identity held (consistent, not proved: pairs can
    be missing in cancelling couples). ``proof`` is the search's record {method, boxes_examined,
    unresolved_boxes, singular_boxes}, the same in 2-D and 3-D (``unresolved_boxes`` /
    ``boxes_examined`` repeat two of its numbers). ``morse_sum`` is the sum of the local degrees
    of the isolated points, ``morse_sum_families`` the sum of the families' proved terms, and the
    identity reads ``morse_sum + morse_sum_families == morse_expected``. ``global_max`` /
    ``global_min`` are the force-closure critical points of largest / smallest energy that no
    filter excluded. ``method`` is 'subdivision' (2-D),
    'multistart' or 'certified' (3-D); ``subsets`` (3-D) reports how each of the paper's subsets
    D21..D26 was searched: dicts {subset, how, found}. ``families`` holds :class:`Family` arcs
    (2-D) or :class:`Family3D` sets (3-D). ``pose``: None while points are in the object's own
    frame, else the pose that mapped them into the data's frame (see :meth:`in_frame`).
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
    method: str = "subdivision"
    morse_expected: Optional[int] = None
    subsets: list[dict[str, Any]] = field(default_factory=list)
    pose: Optional[Pose] = None
    morse_sum_families: int = 0
    morse_consistent: bool = False
    proof: dict[str, Any] = field(default_factory=dict)

    @classmethod
    def from_native(cls, d: Mapping[str, Any], mu: float, kappa: float, obj: dict[str, Any]) -> GraspResult:
        """Builds the result from the dict that :func:`antipodal._native.find_grasps_2d` returns."""
        gmax, gmin = d.get("global_max"), d.get("global_min")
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
            method=str(d.get("method", "subdivision")),
            morse_expected=None if d.get("morse_expected") is None else int(d["morse_expected"]),
            subsets=[
                {"subset": str(s["subset"]), "how": str(s["how"]), "found": int(s["found"])}
                for s in d.get("subsets", [])
            ],
            morse_sum_families=int(d.get("morse_sum_families", 0)),
            morse_consistent=bool(d.get("morse_consistent", d["certified"])),
            proof=_proof(d),
        )

    def in_frame(self, pose: Pose) -> GraspResult:
        """The result in the frame ``pose`` maps the object into (the data's frame): every
        contact point mapped by ``pose``, normals rotated; ``object`` stays the object's own
        description and ``pose`` records the map (composed with any earlier one)."""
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
        i = self.global_max_index
        return None if i is None else self.critical_points[i]

    @property
    def global_min(self) -> Optional[CriticalPoint]:
        i = self.global_min_index
        return None if i is None else self.critical_points[i]

    def count(self, kind: str) -> int:
        """How many critical points are of this kind ('min', 'saddle', 'max', 'degenerate')."""
        return sum(1 for c in self.critical_points if c.kind == kind)

    def to_dict(self) -> dict[str, Any]:
        """The JSON document of the result (the shape ``antipodal grasps --json`` prints)."""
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
        } | ({} if self.pose is None else {"pose": self.pose.to_dict()})

    def to_json(self, indent: Optional[int] = 1) -> str:
        return json.dumps(self.to_dict(), indent=indent, allow_nan=False)

    def __repr__(self) -> str:
        return (
            f"GraspResult({len(self.critical_points)} critical points: {self.count('min')} min, "
            f"{self.count('saddle')} saddle, {self.count('max')} max, {self.count('degenerate')} degenerate; "
            f"{len(self.families)} families; certified={self.certified}, "
            f"morse_consistent={self.morse_consistent}, morse_sum={self.morse_sum})"
        )


@dataclass(frozen=True, eq=False)
class TrustResult:
    """The outcome of the paper's TRUST optimiser: one global extremum and the path to it.

    ``critical`` tells whether the point is a critical point of E (an antipodal grasp); for the
    minimal grasp TRUST may instead stop on the boundary of the force-closure region. On a
    curve ``params`` has 2 entries and ``points`` shape (2, 2); on a 3-D object ``params`` is
    ``[p1, q1, p2, q2]`` and ``points`` has shape (2, 3).
    """

    params: FloatArray
    points: FloatArray
    energy: float
    visited: list[tuple[FloatArray, float]]
    evaluations: int
    elapsed_s: float
    critical: bool = True

    @classmethod
    def from_native(cls, d: Mapping[str, Any]) -> TrustResult:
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
        )
