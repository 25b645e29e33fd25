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

__all__ = ["BSplineCurve", "as_points", "as_params", "is_scalar", "positive", "shaped"]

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


def is_scalar(u: npt.ArrayLike) -> bool:
    """Whether `u` is one number (a 0-d value) rather than a sequence or an array."""
    return bool(np.ndim(u) == 0)


def shaped(out: npt.ArrayLike, scalar: bool) -> FloatArray:
    """A (k, ...) result of k parameters as float64, with its first axis dropped when the input
    was one number (k = 1): scalar in, one value out; array in, array out."""
    a = np.asarray(out, dtype=np.float64)
    return a[0] if scalar else a


class BSplineCurve:
    """A uniform cubic B-spline curve in the plane (conventions: docs/conventions.md §1–§4).

    Parameters
    ----------
    control_points : array_like, shape (n, 2)
        The control points, in either orientation. ``closed=True``: n >= 4 and the parameter
        u runs over [0, n). ``closed=False``: n = m + 3 for m >= 1 segments, u in [0, m].
    closed : bool, optional
        A closed curve (default) or an open one (a piece of an occluded object).

    Raises
    ------
    AntipodalError
        (a ``ValueError``) When the points are not an (n, 2) array of finite real numbers,
        there are too few, the curve is not regular (p' = 0 somewhere), or a closed one is
        not simple or encloses no area; from the Python checks and the native ones alike.

    Notes
    -----
    The evaluation methods take one parameter or a 1-D array of them: one number in gives one
    value out (``evaluate(0.5)`` has shape (2,)), an array of k in gives k rows out
    (``evaluate([0.5])`` has shape (1, 2)).

    Examples
    --------
    >>> import numpy as np, antipodal as ap
    >>> t = 2 * np.pi * np.arange(8) / 8
    >>> curve = ap.BSplineCurve(np.c_[2 * np.cos(t), np.sin(t)])
    >>> curve.evaluate(0.0).shape, curve.evaluate([0.0, 1.0]).shape
    ((2,), (2, 2))
    """

    __slots__ = ("_c",)

    def __init__(self, control_points: npt.ArrayLike, closed: bool = True) -> None:
        if not isinstance(closed, (bool, np.bool_)):
            raise AntipodalError(f"closed must be True or False, got {closed!r}")
        pts = as_points(control_points)
        self._c = _native.BSplineCurve(pts, closed=bool(closed))

    @classmethod
    def from_native(cls, native: _native.BSplineCurve) -> BSplineCurve:
        """Wraps an existing native curve.

        Parameters
        ----------
        native : antipodal._native.BSplineCurve
            A curve the native module built (already validated).

        Returns
        -------
        BSplineCurve
        """
        obj = cls.__new__(cls)
        obj._c = native
        return obj

    @property
    def native(self) -> _native.BSplineCurve:
        """The wrapped native curve (what :func:`antipodal._native.find_grasps_2d` takes)."""
        return self._c

    @property
    def control_points(self) -> FloatArray:
        """The control points, shape (n, 2) (a new array on each access)."""
        return np.asarray(self._c.control_points, dtype=np.float64)

    @property
    def closed(self) -> bool:
        """Whether the curve is closed."""
        return bool(self._c.closed)

    @property
    def n_segments(self) -> int:
        """The number of cubic segments (n closed, m open)."""
        return int(self._c.n_segments)

    @property
    def domain(self) -> tuple[float, float]:
        """The parameter range: (0, n) for a closed curve (periodic), (0, m) for an open one."""
        lo, hi = self._c.domain
        return float(lo), float(hi)

    @property
    def signed_area(self) -> float:
        """The enclosed area, positive counter-clockwise (0.0 for an open curve)."""
        return float(self._c.signed_area)

    @property
    def orientation(self) -> int:
        """+1 counter-clockwise, -1 clockwise, 0 for an open curve."""
        return int(self._c.orientation)

    def evaluate(self, u: npt.ArrayLike) -> FloatArray:
        """Points p(u) of the curve.

        Parameters
        ----------
        u : float or array_like, shape (k,)
            Parameters in the curve's domain (a closed curve wraps them).

        Returns
        -------
        ndarray, shape (2,) or (k, 2)
            One point for one number, one row per parameter for an array.

        Raises
        ------
        AntipodalError
            When ``u`` is not real, not finite, of more than one dimension, or (open curve)
            outside the domain.
        """
        return shaped(self._c.evaluate(as_params(u)), is_scalar(u))

    def derivative(self, u: npt.ArrayLike, order: int = 1) -> FloatArray:
        """Derivatives p', p'' or p''' of the curve.

        Parameters
        ----------
        u : float or array_like, shape (k,)
            Parameters in the curve's domain.
        order : {1, 2, 3}, optional
            Which derivative (default 1).

        Returns
        -------
        ndarray, shape (2,) or (k, 2)

        Raises
        ------
        AntipodalError
            When ``order`` is not 1, 2 or 3, or ``u`` is not valid (see :meth:`evaluate`).
        """
        if order not in (1, 2, 3):
            raise AntipodalError(f"order must be 1, 2 or 3, got {order!r}")
        return shaped(self._c.derivative(as_params(u), order), is_scalar(u))

    def tangent(self, u: npt.ArrayLike) -> FloatArray:
        """Unit tangents p'/|p'| of the curve (the curve is regular, so p' is never 0).

        Parameters
        ----------
        u : float or array_like, shape (k,)
            Parameters in the curve's domain.

        Returns
        -------
        ndarray, shape (2,) or (k, 2)
        """
        d = np.asarray(self._c.derivative(as_params(u), 1), dtype=np.float64)
        return shaped(d / np.linalg.norm(d, axis=1, keepdims=True), is_scalar(u))

    def normal(self, u: npt.ArrayLike) -> FloatArray:
        """Outward unit normals of the curve.

        Parameters
        ----------
        u : float or array_like, shape (k,)
            Parameters in the curve's domain.

        Returns
        -------
        ndarray, shape (2,) or (k, 2)
        """
        return shaped(self._c.normal(as_params(u)), is_scalar(u))

    def energy(self, u1: npt.ArrayLike, u2: npt.ArrayLike, kappa: float = 1.0) -> FloatArray:
        """The grasping energy E(u1, u2) = kappa/2 |p(u1) - p(u2)|^2 (the paper's eq. 1).

        Parameters
        ----------
        u1, u2 : float or array_like, shape (k,)
            The two fingers' parameters, elementwise (the same length).
        kappa : float, optional
            The spring constant, > 0 (default 1).

        Returns
        -------
        ndarray, shape () or (k,)
            A 0-d array for two numbers, one value per pair for arrays.

        Raises
        ------
        AntipodalError
            When the lengths differ or a value is not valid.
        """
        a, b = as_params(u1, "u1"), as_params(u2, "u2")
        if a.shape != b.shape:
            raise AntipodalError(f"u1 and u2 must have the same length, got {a.size} and {b.size}")
        out = np.asarray(self._c.energy(a, b, positive(kappa, "kappa")), dtype=np.float64)
        return out.reshape(()) if is_scalar(u1) and is_scalar(u2) else out

    def _pairwise(self, f: str, u1: npt.ArrayLike, u2: npt.ArrayLike, kappa: float, shape: tuple[int, ...]) -> FloatArray:
        """The native scalar function `f` (gradient or hessian) over pairs (u1[i], u2[i])."""
        a, b = as_params(u1, "u1"), as_params(u2, "u2")
        if a.shape != b.shape:
            raise AntipodalError(f"u1 and u2 must have the same length, got {a.size} and {b.size}")
        k = positive(kappa, "kappa")
        call = getattr(self._c, f)
        rows = [call(_finite(x, "u1"), _finite(y, "u2"), k) for x, y in zip(a.tolist(), b.tolist())]
        out = np.asarray(rows, dtype=np.float64).reshape((len(rows), *shape))
        return out[0] if is_scalar(u1) and is_scalar(u2) else out

    def gradient(self, u1: npt.ArrayLike, u2: npt.ArrayLike, kappa: float = 1.0) -> FloatArray:
        """The gradient of E, (dE/du1, dE/du2).

        Parameters
        ----------
        u1, u2 : float or array_like, shape (k,)
            The two fingers' parameters, elementwise.
        kappa : float, optional
            The spring constant, > 0 (default 1).

        Returns
        -------
        ndarray, shape (2,) or (k, 2)
        """
        return self._pairwise("gradient", u1, u2, kappa, (2,))

    def hessian(self, u1: npt.ArrayLike, u2: npt.ArrayLike, kappa: float = 1.0) -> FloatArray:
        """The Hessian of E in (u1, u2).

        Parameters
        ----------
        u1, u2 : float or array_like, shape (k,)
            The two fingers' parameters, elementwise.
        kappa : float, optional
            The spring constant, > 0 (default 1).

        Returns
        -------
        ndarray, shape (2, 2) or (k, 2, 2)
        """
        return self._pairwise("hessian", u1, u2, kappa, (2, 2))

    def force_closure(self, u1: float, u2: float, mu: float) -> Optional[str]:
        """The force-closure test of the grasp (u1, u2) at mu (the paper's Sec. III).

        Parameters
        ----------
        u1, u2 : float
            The two fingers' parameters.
        mu : float
            The friction coefficient, > 0.

        Returns
        -------
        {'squeezing', 'expanding'} or None
            The sense in which the grasp is force closure, or None when it is not.
        """
        return self._c.force_closure(_finite(u1, "u1"), _finite(u2, "u2"), positive(mu, "mu"))

    def min_friction(self, u1: float, u2: float) -> tuple[float, Optional[str]]:
        """The smallest mu for which (u1, u2) is force closure.

        Parameters
        ----------
        u1, u2 : float
            The two fingers' parameters.

        Returns
        -------
        mu : float
            The least friction coefficient (inf when the normals point the same way).
        sense : {'squeezing', 'expanding'} or None
            The grasp sense it belongs to.
        """
        mu, sense = self._c.min_friction(_finite(u1, "u1"), _finite(u2, "u2"))
        return float(mu), sense

    def region_boxes(self, mu: float, depth: int = 7) -> FloatArray:
        """Exact box classification of the contact space into the force-closure regions at mu.

        Parameters
        ----------
        mu : float
            The friction coefficient, > 0.
        depth : int, optional
            Subdivision depth, 0..12 (default 7).

        Returns
        -------
        ndarray, shape (k, 6)
            Rows (u1_lo, u1_hi, u2_lo, u2_hi, squeezing, expanding), each state 1.0 (the whole
            box is inside the region), 0.0 (wholly outside) or 0.5 (straddling its boundary at
            the final depth).
        """
        if not isinstance(depth, (int, np.integer)) or isinstance(depth, bool) or not 0 <= depth <= 12:
            raise AntipodalError(f"depth must be an integer in 0..12, got {depth!r}")
        return np.asarray(self._c.region_boxes(positive(mu, "mu"), int(depth)), dtype=np.float64)

    def __reduce__(self) -> tuple[object, ...]:
        # Pickled as its control points (the curve is rebuilt and validated again).
        return (BSplineCurve, (self.control_points, self.closed))

    def __repr__(self) -> str:
        kind = "closed" if self.closed else "open"
        return f"BSplineCurve({kind}, {self.n_segments} segments, {len(self.control_points)} control points)"
