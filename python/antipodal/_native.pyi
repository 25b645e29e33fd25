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

# --- 3-D objects (crates/antipodal-py/src/surface.rs) ---

class SphericalProduct:
    """s(u, v) = (f1(u) g1(v), f1(u) g2(v), f2(u)); profile (m+3, 2) as (r, z), section (n, 2).

    Validated (R-1..R-3): regular curves, profile on the axis at both ends with horizontal
    tangents there and off the axis inside, section star-shaped about the axis.
    """

    def __init__(self, profile: ArrayLike, section: ArrayLike) -> None: ...
    @staticmethod
    def capped(points: ArrayLike, section: ArrayLike) -> SphericalProduct: ...  # [top pole, interior..., bottom pole]
    @property
    def profile(self) -> npt.NDArray[np.float64]: ...  # (m + 3, 2)
    @property
    def section(self) -> npt.NDArray[np.float64]: ...  # (n, 2)
    @property
    def m(self) -> int: ...
    @property
    def n(self) -> int: ...
    def evaluate(self, u: ArrayLike, v: ArrayLike) -> npt.NDArray[np.float64]: ...  # (k, 3)
    def normal(self, u: ArrayLike, v: ArrayLike) -> npt.NDArray[np.float64]: ...  # (k, 3), outward

class Superquadric:
    """Barr's superquadric: radii (a1, a2, a3) > 0, exponents (e1, e2) in (0, 2)."""

    def __init__(self, radii: tuple[float, float, float], exponents: tuple[float, float]) -> None: ...
    @property
    def radii(self) -> tuple[float, float, float]: ...
    @property
    def exponents(self) -> tuple[float, float]: ...
    def evaluate(self, eta: ArrayLike, omega: ArrayLike) -> npt.NDArray[np.float64]: ...  # (k, 3)
    def normal(self, eta: ArrayLike, omega: ArrayLike) -> npt.NDArray[np.float64]: ...  # (k, 3)

def find_grasps_3d(
    obj: Union[SphericalProduct, Superquadric],
    mu: float,
    kappa: float = 1.0,
    gamma: float = 0.1,
    threads: Optional[int] = None,
    seed: int = 0,
    starts_per_pair: int = 4,
) -> dict[str, Any]:
    """Every critical pair of E on a 3-D object (parallel multistart, Morse check).

    Keys as find_grasps_2d, plus method ('multistart'), starts, rounds, morse_expected (1),
    subsets (list of {subset, how, found}); each critical point has params [u1, v1, u2, v2],
    3-D points/normals, subset ('D21'..'D26'), index (0..4), index_method
    ('hessian'|'sign_pattern'|'flagged'), residual; families are
    {kind: 'degenerate_set', dimension, count, width_min, width_max, grasp, force_closure, samples}.
    """
    ...

def poles(obj: Union[SphericalProduct, Superquadric]) -> tuple[list[float], list[float]]: ...
