"""``find_grasps`` and ``trust``: argument checks, then one call into the native solver."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any, Optional, Union

from . import _checks, _log, _native, _progress
from ._checks import SolverMethod, checked_call, positive
from ._curve import BSplineCurve
from .errors import AntipodalError, ArgumentTypeError
from .formats import Interval, Object2D, Pieces, _interval, to_spec
from .results import CriticalPoint, GraspResult, TrustResult

from .pose import Pose

if TYPE_CHECKING:
    from .surfaces import SphericalProduct, Superquadric

__all__ = ["find_grasps", "multistart", "trust"]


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
    return _checks.non_negative(value, name)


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


def _excluded(
    value: Optional[Sequence[Interval]], pieces: list[BSplineCurve], obj: object
) -> Optional[list[Interval]]:
    """The intervals `obj` carries (a loaded :class:`Pieces`) followed by the ones given."""
    carried = list(getattr(obj, "excluded", []))
    if value is None:
        return carried or None
    if isinstance(value, (str, bytes)) or not isinstance(value, Sequence):
        raise AntipodalError(f"excluded must be a list of (piece, u_lo, u_hi) intervals, got {value!r}")
    return carried + [_interval(item, pieces, f"excluded[{k}]") for k, item in enumerate(value)]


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
    method: SolverMethod = "auto",
    pose: Optional[Pose] = None,
    seed: int = 0,
    max_boxes: Optional[int] = None,
    starts_per_pair: Optional[int] = None,
    time_limit: Optional[float] = None,
    progress: _progress.Progress = None,
) -> GraspResult:
    """Every antipodal grasp of an object: every critical point of the grasping energy, certified.

    The grasping energy is E(u1, u2) = kappa/2 |p(u1) - p(u2)|^2 (the paper's eq. 1); its
    critical points off the diagonal are the antipodal point grasps, and the ones inside the
    force-closure regions at ``mu`` are the grasps. Every critical point is found, saddles
    included; ``certified`` on the result says the list is proved complete.

    Parameters
    ----------
    obj : BSplineCurve, list of BSplineCurve, SphericalProduct or Superquadric
        A closed curve; a list of open pieces (an occluded object: every pair of pieces is
        searched; a :class:`~antipodal.formats.Pieces` from :func:`load` also carries its
        excluded intervals); or a 3-D object.
    mu : float, optional
        Friction coefficient of the force-closure test, > 0 (default 0.3).
    kappa : float, optional
        Spring constant of E, > 0 (default 1; scales the energies only).
    threads : int, optional
        Worker threads (None: all cores). The result does not depend on it.
    min_width, max_width : float, optional
        2-D: the gripper's opening range. A point outside it stays in ``critical_points``,
        marked ``excluded``, and leaves ``grasps`` and the global max / min.
    excluded : sequence of (int, float, float), optional
        2-D: (piece, u_lo, u_hi) parameter intervals no finger may touch (piece 0 for a closed
        curve), filtered as the widths are; added to the ones a loaded object carries.
    gamma : float, optional
        3-D: torsional friction of the soft fingers, >= 0 (default 0.1).
    method : {'auto', 'multistart', 'certified'}, optional
        3-D: the search (see :func:`antipodal.surfaces.find_grasps_3d`); 'multistart' is never
        certified, 'certified' proves completeness, 'auto' (default) runs 'certified' on
        superquadrics and spherical products. 2-D curves are always certified
        by subdivision, whatever this says.
    pose : Pose, optional
        Where the object sits in the data's frame (e.g. ``Fit.pose``): the contacts and normals
        then come back in that frame (:meth:`GraspResult.in_frame`).
    seed : int, optional
        3-D multistart: the seed of the starts (default 0; same seed, same result). The 2-D
        subdivision has no starts: ``seed``, ``max_boxes`` and ``starts_per_pair`` are checked
        there but change nothing.
    max_boxes : int, optional
        3-D certified: the most subdivision boxes per patch pair (None: the solver's default).
    starts_per_pair : int, optional
        3-D multistart: Newton starts per patch pair (None: the solver's default, 4).
    time_limit : float, optional
        Seconds of wall-clock time; when they run out the search stops and returns an honest
        incomplete result: ``certified`` False, the boxes it did not finish counted in
        ``proof['unresolved_boxes']``, ``proof['stopped'] == 'time_limit'`` and
        ``proof['reason']`` saying so.
    progress : callable or bool, optional
        A callable(done, total) called about every 50 ms, or True for a tqdm bar. Ctrl-C
        interrupts the call: the workers stop at their next box and ``KeyboardInterrupt`` is
        raised.

    Returns
    -------
    GraspResult
        ``critical_points`` (each a :class:`CriticalPoint`), ``grasps`` (the force-closure
        ones no filter excluded), ``families``, ``certified``, ``morse_sum``, ``global_max``,
        ``global_min``, ``proof``.

    Raises
    ------
    AntipodalError
        For bad input: mu or kappa not > 0, a bad width or interval, a width filter or an
        interval on a 3-D object, an unknown ``method``, a bad ``seed``, ``max_boxes`` or
        ``starts_per_pair`` (checked on a curve too, where the three have no effect).
    ArgumentTypeError
        When ``obj`` is not an object, or for an unknown keyword.

    See Also
    --------
    plan_grasps : the grasps a parallel-jaw gripper can reach, ranked.
    multistart : the uncertified 2-D alternative.

    Examples
    --------
    >>> import numpy as np, antipodal as ap
    >>> t = 2 * np.pi * np.arange(16) / 16
    >>> res = ap.find_grasps(ap.BSplineCurve(np.c_[2 * np.cos(t), np.sin(t)]), mu=0.3)
    >>> res.certified, res.morse_sum, sorted({c.kind for c in res.critical_points})
    (True, 0, ['max', 'saddle'])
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
            seed=seed,
            max_boxes=max_boxes,
            starts_per_pair=starts_per_pair,
            time_limit=time_limit,
            progress=progress,
        )
        return res.in_frame(p)
    if isinstance(obj, (SphericalProduct, Superquadric)):
        if min_width is not None or max_width is not None or excluded is not None:
            raise AntipodalError("find_grasps: width and excluded-interval filters are 2-D only")
        _log.logger.info("3-D object: method %s", method)
        return find_grasps_3d(
            obj,
            mu,
            kappa,
            gamma,
            threads=threads,
            method=method,
            seed=seed,
            max_boxes=max_boxes,
            starts_per_pair=4 if starts_per_pair is None else starts_per_pair,
            time_limit=time_limit,
            progress=progress,
        )
    # Like method and gamma, checked but without effect on a curve (a batch passes the same
    # options to 2-D and 3-D objects): the 2-D subdivision has no starts and no box budget.
    _checks.seed(seed)
    _checks.count(max_boxes, "max_boxes")
    if starts_per_pair is not None:
        _checks.integer(starts_per_pair, "starts_per_pair", lo=1, hi=_checks.MAX_STARTS_PER_PAIR)
    pieces = _pieces(obj)
    mu_f = positive(mu, "mu")
    kappa_f = positive(kappa, "kappa")
    lo, hi = _width(min_width, "min_width"), _width(max_width, "max_width")
    if lo is not None and hi is not None and lo > hi:
        raise AntipodalError(f"min_width ({lo}) must not exceed max_width ({hi})")
    intervals = _excluded(excluded, pieces, obj)
    _log.logger.info(
        "2-D object, %d piece(s): subdivision with Krawczyk certificates%s",
        len(pieces),
        f", {len(intervals)} excluded intervals" if intervals else "",
    )
    native = _native.find_grasps_2d(
        [p.native for p in pieces],
        mu_f,
        kappa_f,
        threads=_threads(threads),
        min_width=lo,
        max_width=hi,
        excluded=intervals,
        time_limit=_progress.time_limit(time_limit),
        progress=_progress.callback(progress, "find_grasps"),
    )
    single = isinstance(obj, BSplineCurve) or (len(pieces) == 1 and pieces[0].closed)
    spec = to_spec(pieces[0] if single else Pieces(pieces, intervals or []))
    res = GraspResult.from_native(native, mu_f, kappa_f, spec)
    _log.report(res)
    return res


@checked_call
def trust(
    curve: Union[BSplineCurve, SphericalProduct, Superquadric],
    kappa: float = 1.0,
    maximize: bool = True,
    seed: int = 0,
    mu: float = 0.3,
    *,
    gamma: float = 0.1,
    time_limit: Optional[float] = None,
) -> TrustResult:
    """The paper's TRUST global optimiser (subenergy tunnelling): one global max or min of E.

    TRUST only climbs through lower extrema: it reports no saddle and misses most local
    extrema; :func:`find_grasps` finds them all. Provided so the two can be compared.

    Parameters
    ----------
    curve : BSplineCurve, SphericalProduct or Superquadric
        A closed curve or a 3-D object.
    kappa : float, optional
        Spring constant of E, > 0 (default 1).
    maximize : bool, optional
        The maximal grasp (default) or the minimal one; the minimal grasp is searched inside
        the force-closure region at ``mu`` (the paper's problem 16).
    seed : int, optional
        Seed of the random starts (default 0).
    mu : float, optional
        Friction coefficient, > 0 (default 0.3).
    gamma : float, optional
        3-D: torsional friction of the soft fingers (> 0 for the minimal grasp; default 0.1).
    time_limit : float, optional
        Seconds; when they run out (or on Ctrl-C) the sweep ends with the best point found so
        far and ``stopped`` set. Default: no limit.

    Returns
    -------
    TrustResult
        The extremum (2 params and 2-D points on a curve, 4 params and 3-D points on a
        surface), the local extrema visited and whether the point is critical.

    Raises
    ------
    AntipodalError
        For an open curve or a bad number.
    ArgumentTypeError
        When ``curve`` is not a closed curve or a 3-D object.
    """
    from .surfaces import SphericalProduct, Superquadric

    seed_i = _checks.seed(seed)
    tl = None if time_limit is None else positive(time_limit, "time_limit")
    if isinstance(curve, (SphericalProduct, Superquadric)):
        g = _checks.non_negative(gamma, "gamma")
        d = _native.trust_3d(
            curve.native,
            positive(kappa, "kappa"),
            bool(maximize),
            seed_i,
            mu=positive(mu, "mu"),
            gamma=g,
            time_limit=tl,
        )
        return TrustResult.from_native(d)
    if not isinstance(curve, BSplineCurve):
        raise ArgumentTypeError(f"trust: expected a BSplineCurve or a 3-D object, got {type(curve).__name__}")
    if not curve.closed:
        raise AntipodalError("trust: the curve must be closed")
    d = _native.trust_2d(
        curve.native, positive(kappa, "kappa"), bool(maximize), seed_i, mu=positive(mu, "mu"), time_limit=tl
    )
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
    progress: _progress.Progress = None,
) -> list[CriticalPoint]:
    """Critical points of E by parallel multistart Newton: the uncertified alternative to
    :func:`find_grasps` on a curve.

    Parameters
    ----------
    obj : BSplineCurve or list of BSplineCurve
        A closed curve or open pieces.
    mu : float, optional
        Friction coefficient, > 0 (default 0.3).
    kappa : float, optional
        Spring constant of E, > 0 (default 1).
    starts_per_pair : int, optional
        Newton starts per segment pair (default 36).
    seed : int, optional
        Seed of the stratified starts (default 0); the result is the same for a seed whatever
        the number of threads.
    threads : int, optional
        Worker threads (None: all cores).
    progress : callable or bool, optional
        A callable(done, total) over the starts, or True for a tqdm bar; Ctrl-C interrupts the
        call (``KeyboardInterrupt``).

    Returns
    -------
    list of CriticalPoint
        The same classification as :func:`find_grasps`, ``certified`` False on each point; it
        may miss points that need more starts.

    Raises
    ------
    AntipodalError
        For a bad argument.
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
        progress=_progress.callback(progress, "multistart"),
    )
    points = [CriticalPoint.from_dict(d) for d in found]
    _log.logger.info("2-D multistart (%d starts per segment pair, seed %d): %d critical points, not certified",
                     starts, seed_i, len(points))
    return points
