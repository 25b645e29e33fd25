"""``BSplineCurve``: a thin wrapper of the native curve that checks its arguments first.

The wrapper adds nothing to the geometry; it turns array-likes into ``float64`` arrays of the
right shape, so that a wrong shape or a non-number is an :class:`~antipodal.AntipodalError` (a
``ValueError``) that says so, and it delegates everything else to
:class:`antipodal._native.BSplineCurve`.
"""

from __future__ import annotations

from typing import Optional

import numpy as np
import numpy.typing as npt

from . import _native
from ._checks import finite as _finite
from ._checks import positive
from .errors import AntipodalError

__all__ = ["BSplineCurve", "as_points", "as_params", "positive"]

FloatArray = npt.NDArray[np.float64]


def _real_array(values: npt.ArrayLike, name: str, what: str) -> FloatArray:
    """`values` as a float64 array; complex numbers are an error, not silently truncated."""
    try:
        raw = np.asarray(values)
        if raw.dtype.kind == "c" or (raw.dtype == object and any(isinstance(v, complex) for v in raw.flat)):
            raise AntipodalError(f"{name} must be real numbers, got complex values")
        return np.asarray(raw, dtype=np.float64)
    except (TypeError, ValueError, OverflowError) as e:
        raise AntipodalError(f"{name} must be {what}: {e}") from None


def as_points(points: npt.ArrayLike, name: str = "control_points") -> FloatArray:
    """`points` as an (n, 2) float64 array, or an AntipodalError naming what is wrong."""
    arr = _real_array(points, name, "an (n, 2) array of real numbers")
    if arr.ndim != 2 or arr.shape[1] != 2:
        raise AntipodalError(f"{name} must have shape (n, 2), got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        bad = int(np.argwhere(~np.isfinite(arr))[0][0])
        raise AntipodalError(f"{name}: point {bad} has a non-finite coordinate {arr[bad].tolist()}")
    return np.ascontiguousarray(arr)


def as_params(u: npt.ArrayLike, name: str = "u") -> FloatArray:
    """`u` as a 1-D float64 array (a scalar becomes one element)."""
    arr = _real_array(u, name, "real numbers")
    if arr.ndim > 1:
        raise AntipodalError(f"{name} must be a scalar or a 1-D array, got shape {arr.shape}")
    return np.ascontiguousarray(arr.reshape(-1))


class BSplineCurve:
    """A uniform cubic B-spline curve in the plane (conventions: docs/conventions.md §1–§4).

    ``closed=True``: n >= 4 control points, parameter u in [0, n). ``closed=False``: m + 3
    control points (m >= 1 segments), u in [0, m]. The curve is validated on construction
    (finite, enough points, regular; closed: simple with non-zero area); a bad one raises
    :class:`antipodal.AntipodalError` (a ``ValueError``), from the Python checks and the native ones alike.
    """

    __slots__ = ("_c",)

    def __init__(self, control_points: npt.ArrayLike, closed: bool = True) -> None:
        if not isinstance(closed, (bool, np.bool_)):
            raise AntipodalError(f"closed must be True or False, got {closed!r}")
        pts = as_points(control_points)
        self._c = _native.BSplineCurve(pts, closed=bool(closed))

    @classmethod
    def from_native(cls, native: _native.BSplineCurve) -> BSplineCurve:
        """Wraps an existing native curve."""
        obj = cls.__new__(cls)
        obj._c = native
        return obj

    @property
    def native(self) -> _native.BSplineCurve:
        """The wrapped native curve (what :func:`antipodal._native.find_grasps_2d` takes)."""
        return self._c

    @property
    def control_points(self) -> FloatArray:
        return np.asarray(self._c.control_points, dtype=np.float64)

    @property
    def closed(self) -> bool:
        return bool(self._c.closed)

    @property
    def n_segments(self) -> int:
        return int(self._c.n_segments)

    @property
    def domain(self) -> tuple[float, float]:
        lo, hi = self._c.domain
        return float(lo), float(hi)

    @property
    def signed_area(self) -> float:
        return float(self._c.signed_area)

    @property
    def orientation(self) -> int:
        """+1 counter-clockwise, -1 clockwise, 0 for an open curve."""
        return int(self._c.orientation)

    def evaluate(self, u: npt.ArrayLike) -> FloatArray:
        """Points p(u), shape (k, 2)."""
        return np.asarray(self._c.evaluate(as_params(u)), dtype=np.float64)

    def derivative(self, u: npt.ArrayLike, order: int = 1) -> FloatArray:
        """Derivatives p', p'' or p''' at u, shape (k, 2)."""
        if order not in (1, 2, 3):
            raise AntipodalError(f"order must be 1, 2 or 3, got {order!r}")
        return np.asarray(self._c.derivative(as_params(u), order), dtype=np.float64)

    def normal(self, u: npt.ArrayLike) -> FloatArray:
        """Outward unit normals at u, shape (k, 2)."""
        return np.asarray(self._c.normal(as_params(u)), dtype=np.float64)

    def energy(self, u1: npt.ArrayLike, u2: npt.ArrayLike, kappa: float = 1.0) -> FloatArray:
        """E(u1, u2) = kappa/2 |p(u1) - p(u2)|^2, elementwise."""
        a, b = as_params(u1, "u1"), as_params(u2, "u2")
        if a.shape != b.shape:
            raise AntipodalError(f"u1 and u2 must have the same length, got {a.size} and {b.size}")
        return np.asarray(self._c.energy(a, b, positive(kappa, "kappa")), dtype=np.float64)

    def gradient(self, u1: float, u2: float, kappa: float = 1.0) -> FloatArray:
        return np.asarray(
            self._c.gradient(_finite(u1, "u1"), _finite(u2, "u2"), positive(kappa, "kappa")), dtype=np.float64
        )

    def hessian(self, u1: float, u2: float, kappa: float = 1.0) -> FloatArray:
        return np.asarray(
            self._c.hessian(_finite(u1, "u1"), _finite(u2, "u2"), positive(kappa, "kappa")), dtype=np.float64
        )

    def force_closure(self, u1: float, u2: float, mu: float) -> Optional[str]:
        """'squeezing', 'expanding' or None: the force-closure test of the grasp (u1, u2) at mu."""
        return self._c.force_closure(_finite(u1, "u1"), _finite(u2, "u2"), positive(mu, "mu"))

    def min_friction(self, u1: float, u2: float) -> tuple[float, Optional[str]]:
        """The smallest mu for which (u1, u2) is force closure, and the grasp sense it belongs to."""
        mu, sense = self._c.min_friction(_finite(u1, "u1"), _finite(u2, "u2"))
        return float(mu), sense

    def region_boxes(self, mu: float, depth: int = 7) -> FloatArray:
        """Exact box classification of the contact space at mu (see the native docstring)."""
        if not isinstance(depth, (int, np.integer)) or isinstance(depth, bool) or not 0 <= depth <= 12:
            raise AntipodalError(f"depth must be an integer in 0..12, got {depth!r}")
        return np.asarray(self._c.region_boxes(positive(mu, "mu"), int(depth)), dtype=np.float64)

    def __reduce__(self) -> tuple[object, ...]:
        # Pickled as its control points (the curve is rebuilt and validated again).
        return (BSplineCurve, (self.control_points, self.closed))

    def __repr__(self) -> str:
        kind = "closed" if self.closed else "open"
        return f"BSplineCurve({kind}, {self.n_segments} segments, {len(self.control_points)} control points)"
