"""Type stubs of the native module ``antipodal._native`` (built from ``crates/antipodal-py``).

The Python package wraps these in friendlier objects; users normally import ``antipodal``.
Every error raised here is an :class:`AntipodalError`, a subclass of :class:`ValueError`.
"""

from typing import Any, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt

__version__: str

class AntipodalError(ValueError): ...

ArrayLike = npt.ArrayLike

class BSplineCurve:
    """A uniform cubic B-spline curve in the plane (REFERENCE-NOTES §1).

    closed=True: n >= 4 control points, parameter u in [0, n); closed=False: m + 3 control
    points, m >= 1 segments, u in [0, m]. Construction validates the curve: finite coordinates,
    enough points, regularity (p' != 0, proved from the hodograph's Bernstein bounds), and for a
    closed curve no self-intersection and a non-zero enclosed area.
    """

    def __init__(self, control_points: ArrayLike, closed: bool = True) -> None: ...
    @property
    def control_points(self) -> npt.NDArray[np.float64]: ...  # (n, 2)
    @property
    def closed(self) -> bool: ...
    @property
    def n_segments(self) -> int: ...
    @property
    def domain(self) -> tuple[float, float]: ...  # (0, n) closed, (0, m) open
    @property
    def signed_area(self) -> float: ...  # closed curves; 0.0 for open ones
    @property
    def orientation(self) -> int: ...  # +1 counter-clockwise, -1 clockwise, 0 open
    def evaluate(self, u: ArrayLike) -> npt.NDArray[np.float64]: ...  # (k,) -> (k, 2)
    def derivative(self, u: ArrayLike, order: int = 1) -> npt.NDArray[np.float64]: ...  # order 1..3
    def normal(self, u: ArrayLike) -> npt.NDArray[np.float64]: ...  # outward unit normals (k, 2)
    def energy(self, u1: ArrayLike, u2: ArrayLike, kappa: float = 1.0) -> npt.NDArray[np.float64]: ...
    def gradient(self, u1: float, u2: float, kappa: float = 1.0) -> npt.NDArray[np.float64]: ...  # (2,)
    def hessian(self, u1: float, u2: float, kappa: float = 1.0) -> npt.NDArray[np.float64]: ...  # (2, 2)
    def force_closure(self, u1: float, u2: float, mu: float) -> Optional[str]: ...  # 'squeezing' | 'expanding' | None
    def min_friction(self, u1: float, u2: float) -> tuple[float, Optional[str]]: ...
    def region_boxes(self, mu: float, depth: int = 7) -> npt.NDArray[np.float64]:
        """Exact classification of the contact space [0,n)^2 into boxes.

        Returns (k, 6) rows (u1_lo, u1_hi, u2_lo, u2_hi, squeezing, expanding) where each state
        is 1.0 (the whole box is inside the region), 0.0 (wholly outside) or 0.5 (straddling:
        the box was subdivided down to ``depth`` and still contains the region's boundary).
        """
        ...

def find_grasps_2d(
    pieces: Sequence[BSplineCurve],
    mu: float,
    kappa: float = 1.0,
    threads: Optional[int] = None,
    min_width: Optional[float] = None,
    max_width: Optional[float] = None,
    excluded: Optional[Sequence[tuple[int, float, float]]] = None,
) -> dict[str, Any]:
    """Every critical point of E on a closed curve (one piece) or on several open pieces.

    ``excluded``: (piece, u_lo, u_hi) parameter intervals where no finger may touch.
    The returned dict has the keys
      certified: bool, morse_sum: int, unresolved_boxes: int, boxes_examined: int,
      critical_points: list of dicts with keys
        params [u1, u2] (u1 > u2 on one closed piece), pieces [i, j], points [[x,y],[x,y]],
        normals [[x,y],[x,y]], energy, width, index (0, 1, 2), kind ('min'|'saddle'|'max'|'degenerate'),
        grasp ('squeezing'|'expanding'|None), min_friction, force_closure (bool at mu),
        certified (bool: proved unique in its box), excluded (bool: filtered by width/interval)
      families: list of dicts with keys kind ('arc'), pieces, start {params, points}, end {params, points},
        length (in contact space), width_min, width_max, grasp, force_closure, samples (k, 2) params along it
      global_max, global_min: index into critical_points of the force-closure point of largest /
        smallest energy among those not excluded, or None
      elapsed_s: float, threads: int
    """
    ...

def trust_2d(
    curve: BSplineCurve,
    kappa: float = 1.0,
    maximize: bool = True,
    seed: int = 0,
    max_tunnels: int = 200,
) -> dict[str, Any]:
    """The paper's TRUST global optimiser (subenergy tunnelling, terminal repeller).

    Returns {params, points, energy, visited: list of {params, energy} local extrema met on the
    way, evaluations: int, elapsed_s: float}.
    """
    ...

# --- feasibility (issue 5): gripper, interference, certificates, ranking -------------------------

def plan_grasps_2d(
    pieces: Sequence[BSplineCurve],
    mu: float,
    *,
    kappa: float = 1.0,
    threads: Optional[int] = None,
    rank: str = "margin",
    min_opening: float = 0.0,
    max_opening: float = ...,
    tip: str = "round",
    radius: float = 0.01,
    width: float = 0.02,
    thickness: float = 0.01,
    finger_length: float = 0.0,
    body_width: Optional[float] = None,
    approach: Optional[Sequence[float]] = None,
    cone_half_angle: Optional[float] = None,
    tolerance: Optional[float] = None,
    torque_scale: Optional[float] = None,
    origin: Optional[Sequence[float]] = None,
    feasible_first: bool = True,
) -> dict[str, Any]:
    """find_grasps_2d, then every critical point checked, certified and ranked.

    Returns {result: the dict of find_grasps_2d, planned: list (rank order) of dicts with keys
      index, feasible, opening_ok, collision_free, clearance, tip_clearance [2],
      body_clearance [2] (None without body), finger_gap, blocked_by [str], margin,
      certificate {force_closure, slack, rank_sigma, iterations, witness}, stability, stable,
      fingers [2] of {contact, normal, tip_center, axis, body_start, body_length, body_width};
      tolerance, error_bound, torque_scale, origin, elapsed_s}.
    """
    ...

def certify_2d(
    points: Sequence[Sequence[float]], normals: Sequence[Sequence[float]], mu: float, torque_scale: float = 1.0
) -> dict[str, Any]:
    """Clarabel force-closure certificate of two planar point contacts with friction:
    {force_closure, slack, rank_sigma, iterations, witness}."""
    ...

def certify_soft_3d(
    points: Sequence[Sequence[float]],
    normals: Sequence[Sequence[float]],
    mu: float,
    gamma: float,
    torque_scale: float = 1.0,
) -> dict[str, Any]:
    """Clarabel force-closure certificate of two 3-D soft fingers (|tau_n| <= gamma f_n)."""
    ...

def margin_2d(
    points: Sequence[Sequence[float]],
    normals: Sequence[Sequence[float]],
    mu: float,
    torque_scale: float = 1.0,
    origin: Sequence[float] = ...,
) -> float:
    """Exact radius of the largest ball of scaled wrenches (f, tau/l) resisted with f_n <= 1."""
    ...

def margin_soft_3d(
    points: Sequence[Sequence[float]],
    normals: Sequence[Sequence[float]],
    mu: float,
    gamma: float,
    torque_scale: float = 1.0,
    origin: Sequence[float] = ...,
) -> float:
    """Cross-polytope margin of two soft fingers (the inscribed ball is between r/sqrt(6) and r)."""
    ...
