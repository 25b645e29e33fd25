"""``find_grasps`` and ``trust``: argument checks, then one call into the native solver."""

from __future__ import annotations

import math
import operator
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any, Optional, Union

from . import _checks, _native
from ._checks import checked_call, positive
from ._curve import BSplineCurve
from .errors import AntipodalError, ArgumentTypeError
from .formats import Object2D, to_spec
from .results import CriticalPoint, GraspResult, TrustResult

from .pose import Pose

if TYPE_CHECKING:
    from .surfaces import SphericalProduct, Superquadric

__all__ = ["find_grasps", "multistart", "trust"]

Interval = tuple[int, float, float]


def _pieces(obj: Union[Object2D, Sequence[BSplineCurve]]) -> list[BSplineCurve]:
    if isinstance(obj, BSplineCurve):
        return [obj]
    if isinstance(obj, Sequence) and not isinstance(obj, (str, bytes)):
        pieces = list(obj)
        if not pieces:
            raise AntipodalError("find_grasps: the list of pieces is empty")
        for k, p in enumerate(pieces):
            if not isinstance(p, BSplineCurve):
                raise ArgumentTypeError(f"find_grasps: piece {k} is a {type(p).__name__}, not a BSplineCurve")
        if len(pieces) > 1 and any(p.closed for p in pieces):
            raise AntipodalError("find_grasps: several pieces must all be open curves (closed=False)")
        return pieces
    raise ArgumentTypeError(f"find_grasps: expected a BSplineCurve or a list of open ones, got {type(obj).__name__}")


def _width(value: Optional[float], name: str) -> Optional[float]:
    if value is None:
        return None
    try:
        w = float(value)
    except (TypeError, ValueError):
        raise AntipodalError(f"{name} must be a number, got {value!r}") from None
    if not math.isfinite(w) or w < 0:
        raise AntipodalError(f"{name} must be finite and >= 0, got {w}")
    return w


def _positive_int(value: Optional[int], name: str) -> Optional[int]:
    return _checks.count(value, name)


def _threads(value: Optional[int]) -> Optional[int]:
    return _checks.threads(value)


def _pose(value: object, dim: int) -> Pose:
    if not isinstance(value, Pose):
        raise ArgumentTypeError(f"pose must be an antipodal.Pose, got {type(value).__name__}")
    if value.dim != dim:
        raise AntipodalError(f"pose is {value.dim}-D but the object is {dim}-D")
    return value


def _excluded(value: Optional[Sequence[Interval]], pieces: list[BSplineCurve]) -> Optional[list[Interval]]:
    if value is None:
        return None
    if isinstance(value, (str, bytes)) or not isinstance(value, Sequence):
        raise AntipodalError(f"excluded must be a list of (piece, u_lo, u_hi) intervals, got {value!r}")
    out: list[Interval] = []
    for k, item in enumerate(value):
        try:
            piece, lo, hi = item
            piece_i = operator.index(piece)
            lo_f, hi_f = float(lo), float(hi)
        except (TypeError, ValueError, OverflowError):
            raise AntipodalError(f"excluded[{k}] must be (piece, u_lo, u_hi), got {item!r}") from None
        if not 0 <= piece_i < len(pieces):
            raise AntipodalError(f"excluded[{k}]: piece {piece_i} does not exist ({len(pieces)} pieces)")
        a, b = pieces[piece_i].domain
        if not (math.isfinite(lo_f) and math.isfinite(hi_f)) or not (a <= lo_f < hi_f <= b):
            raise AntipodalError(f"excluded[{k}]: need {a:g} <= u_lo < u_hi <= {b:g}, got ({lo_f}, {hi_f})")
        out.append((piece_i, lo_f, hi_f))
    return out


@checked_call
def find_grasps(
    obj: Union[Object2D, Sequence[BSplineCurve], SphericalProduct, Superquadric],
    mu: float = 0.3,
    kappa: float = 1.0,
    *,
    threads: Optional[int] = None,
    min_width: Optional[float] = None,
    max_width: Optional[float] = None,
    excluded: Optional[Sequence[Interval]] = None,
    gamma: float = 0.1,
    method: str = "multistart",
    pose: Optional[Pose] = None,
) -> GraspResult:
    """Every critical point of the grasping energy E = kappa/2 |p(u1) - p(u2)|^2, certified.

    ``obj``: a closed :class:`BSplineCurve`, or a list of open pieces (an occluded object; every
    pair of pieces is searched). ``mu``: friction coefficient of the force-closure test.
    ``threads``: worker threads (None: all cores); the result does not depend on it.
    ``min_width`` / ``max_width``: gripper opening; ``excluded``: (piece, u_lo, u_hi) intervals
    no finger may touch. Filtered points stay in ``critical_points`` (marked ``excluded``) but
    leave ``grasps`` and the global max / min. A 3-D object (:class:`SphericalProduct`,
    :class:`Superquadric`) is solved by :func:`antipodal.surfaces.find_grasps_3d` (soft fingers
    with torsional friction ``gamma``; each point carries its ``subset`` 'D21'..'D26'), by
    ``method`` 'multistart' or 'certified' (see there); 2-D curves are always certified by subdivision.
    ``pose``: where the object sits in the data's frame (e.g. ``Fit.pose``); the critical points'
    contacts and normals then come back in that frame (:meth:`GraspResult.in_frame`).
    """
    from .surfaces import SphericalProduct, Superquadric, find_grasps_3d

    # Checked for 2-D objects too, where neither changes the result, so that a typo is not ignored.
    _checks.method(method)
    _checks.non_negative(gamma, "gamma")
    if pose is not None:
        p = _pose(pose, 3 if isinstance(obj, (SphericalProduct, Superquadric)) else 2)
        res = find_grasps(
            obj,
            mu,
            kappa,
            threads=threads,
            min_width=min_width,
            max_width=max_width,
            excluded=excluded,
            gamma=gamma,
            method=method,
        )
        return res.in_frame(p)
    if isinstance(obj, (SphericalProduct, Superquadric)):
        if min_width is not None or max_width is not None or excluded is not None:
            raise AntipodalError("find_grasps: width and excluded-interval filters are 2-D only")
        return find_grasps_3d(obj, mu, kappa, gamma, threads=threads, method=method)
    pieces = _pieces(obj)
    mu_f = positive(mu, "mu")
    kappa_f = positive(kappa, "kappa")
    lo, hi = _width(min_width, "min_width"), _width(max_width, "max_width")
    if lo is not None and hi is not None and lo > hi:
        raise AntipodalError(f"min_width ({lo}) must not exceed max_width ({hi})")
    native = _native.find_grasps_2d(
        [p.native for p in pieces],
        mu_f,
        kappa_f,
        threads=_threads(threads),
        min_width=lo,
        max_width=hi,
        excluded=_excluded(excluded, pieces),
    )
    single = isinstance(obj, BSplineCurve) or (len(pieces) == 1 and pieces[0].closed)
    spec = to_spec(pieces[0] if single else pieces)
    return GraspResult.from_native(native, mu_f, kappa_f, spec)


@checked_call
def trust(
    curve: Union[BSplineCurve, SphericalProduct, Superquadric],
    kappa: float = 1.0,
    maximize: bool = True,
    seed: int = 0,
    mu: float = 0.3,
    *,
    gamma: float = 0.1,
) -> TrustResult:
    """The paper's TRUST global optimiser (subenergy tunnelling): one global max or min of E.

    TRUST only climbs through lower extrema: it reports no saddle and misses most local
    extrema; :func:`find_grasps` finds them all. Provided so the two can be compared. The
    minimal grasp is searched inside the force-closure region at ``mu`` (the paper's problem 16).
    ``curve`` is a closed curve or a 3-D object (a :class:`SphericalProduct` or
    :class:`Superquadric`); on a 3-D object the fingers are soft, with torsional friction
    ``gamma`` (> 0 for the minimal grasp), and the result has 4 params and 3-D points.
    """
    from .surfaces import SphericalProduct, Superquadric

    seed_i = _checks.seed(seed)
    if isinstance(curve, (SphericalProduct, Superquadric)):
        g = _checks.non_negative(gamma, "gamma")
        d = _native.trust_3d(
            curve.native, positive(kappa, "kappa"), bool(maximize), seed_i, mu=positive(mu, "mu"), gamma=g
        )
        return TrustResult.from_native(d)
    if not isinstance(curve, BSplineCurve):
        raise ArgumentTypeError(f"trust: expected a BSplineCurve or a 3-D object, got {type(curve).__name__}")
    if not curve.closed:
        raise AntipodalError("trust: the curve must be closed")
    d = _native.trust_2d(curve.native, positive(kappa, "kappa"), bool(maximize), seed_i, mu=positive(mu, "mu"))
    return TrustResult.from_native(d)


@checked_call
def multistart(
    obj: Union[Object2D, Sequence[BSplineCurve]],
    mu: float = 0.3,
    kappa: float = 1.0,
    *,
    starts_per_pair: int = 36,
    seed: int = 0,
    threads: Optional[int] = None,
) -> list[CriticalPoint]:
    """Critical points of E by parallel multistart Newton: the uncertified alternative to
    :func:`find_grasps` (same classification, ``certified`` False on each point). Deterministic
    for a ``seed`` whatever the number of threads; it may miss points that need more starts.
    """
    pieces = _pieces(obj)
    starts = _checks.integer(starts_per_pair, "starts_per_pair", lo=1, hi=_checks.MAX_STARTS_PER_PAIR)
    seed_i = _checks.seed(seed)
    found = _native.multistart_2d(
        [p.native for p in pieces],
        positive(mu, "mu"),
        positive(kappa, "kappa"),
        starts_per_pair=starts,
        seed=seed_i,
        threads=_threads(threads),
    )
    return [CriticalPoint.from_dict(d) for d in found]
