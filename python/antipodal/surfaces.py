"""3-D objects: spherical-product B-spline surfaces and superquadrics, and their grasp search.

    surf = ap.SphericalProduct(profile, section)      # profile (m+3, 2) as (r, z); section (n, 2)
    surf = ap.SphericalProduct.capped(points, section)  # points: [top pole, interior..., bottom pole]
    sq = ap.Superquadric(radii=(3, 2, 1), exponents=(1, 1))
    res = ap.find_grasps(surf, mu=0.3, kappa=1.0, gamma=0.1)
    res.critical_points[k].subset   # 'D21'..'D26' (paper Sec. V-B)

Thin wrappers of the native classes: they check array shapes, then delegate.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, Optional, Union

import numpy as np
import numpy.typing as npt

from . import _checks, _native, _progress
from ._checks import checked_call, positive
from ._curve import as_params, as_points, is_scalar, shaped
from .errors import AntipodalError, ArgumentTypeError
from . import _log
from .results import GraspResult

#: The methods of the 3-D search: 'auto' (default), 'multistart' or 'certified'.
SolverMethod = _checks.SolverMethod

__all__ = ["SolverMethod", "SphericalProduct", "Superquadric", "Surface3D", "find_grasps_3d", "surface_spec"]

FloatArray = npt.NDArray[np.float64]


def _pair(a: npt.ArrayLike, b: npt.ArrayLike, names: tuple[str, str]) -> tuple[FloatArray, FloatArray]:
    x, y = as_params(a, names[0]), as_params(b, names[1])
    if x.shape != y.shape:
        raise AntipodalError(f"{names[0]} and {names[1]} must have the same length, got {x.size} and {y.size}")
    return x, y


def _numbers(values: Any, name: str, size: int) -> list[float]:
    """`values` as `size` finite floats (the native checks then apply their own ranges)."""
    if isinstance(values, (str, bytes)) or not isinstance(values, (Sequence, np.ndarray)):
        raise AntipodalError(f"{name} must be a sequence of {size} numbers, got {values!r}")
    out = [_checks.finite(x, f"{name}[{k}]") for k, x in enumerate(values)]
    if len(out) != size:
        raise AntipodalError(f"{name} must be {size} numbers, got {len(out)}: {list(values)!r}")
    return out


class SphericalProduct:
    """A spherical-product surface s(u, v) = (f1(u) g1(v), f1(u) g2(v), f2(u)) (the paper's Sec. V).

    Parameters
    ----------
    profile : array_like, shape (m + 3, 2)
        The control points (r, z) of an open uniform cubic B-spline f (u in [0, m]): r the
        distance from the axis, z the height.
    section : array_like, shape (n, 2)
        The control points of a closed one g (v in [0, n)), star-shaped about the axis.

    Raises
    ------
    AntipodalError
        When a condition of the paper's R-1..R-3 fails (both curves regular, the profile on
        the axis at both ends with horizontal tangents there and off the axis inside, the
        section star-shaped about the axis), naming the condition and where it fails.

    Notes
    -----
    :meth:`evaluate` and :meth:`normal` take one (u, v) or two 1-D arrays: two numbers in give
    shape (3,) out, arrays of k give (k, 3).

    Examples
    --------
    >>> import numpy as np, antipodal as ap
    >>> t = 2 * np.pi * np.arange(8) / 8
    >>> surf = ap.SphericalProduct.capped([(0, 1), (0.7, 0.8), (0.7, -0.8), (0, -1)], np.c_[np.cos(t), np.sin(t)])
    >>> surf.evaluate(0.0, 0.0).shape
    (3,)
    """

    __slots__ = ("_s",)

    def __init__(self, profile: npt.ArrayLike, section: npt.ArrayLike) -> None:
        self._s = _native.SphericalProduct(as_points(profile, "profile"), as_points(section, "section"))

    @classmethod
    def capped(cls, points: npt.ArrayLike, section: npt.ArrayLike) -> SphericalProduct:
        """A spherical product whose profile is capped at both poles.

        Parameters
        ----------
        points : array_like, shape (k, 2)
            [top pole (0, z), interior points (r, z)..., bottom pole (0, z)]: the end control
            points are mirrored across the axis (docs/conventions.md §5), so the profile meets
            the axis with a horizontal tangent.
        section : array_like, shape (n, 2)
            The closed section's control points.

        Returns
        -------
        SphericalProduct

        Raises
        ------
        AntipodalError
            As for the constructor.
        """
        obj = cls.__new__(cls)
        obj._s = _native.SphericalProduct.capped(as_points(points, "points"), as_points(section, "section"))
        return obj

    @classmethod
    def _wrap(cls, native: _native.SphericalProduct) -> SphericalProduct:
        """Wraps a native surface (already validated), e.g. a fit's."""
        obj = cls.__new__(cls)
        obj._s = native
        return obj

    @property
    def native(self) -> _native.SphericalProduct:
        """The wrapped native surface."""
        return self._s

    @property
    def profile(self) -> FloatArray:
        """The profile's control points (r, z), shape (m + 3, 2)."""
        return np.asarray(self._s.profile, dtype=np.float64)

    @property
    def section(self) -> FloatArray:
        """The section's control points, shape (n, 2)."""
        return np.asarray(self._s.section, dtype=np.float64)

    @property
    def m(self) -> int:
        """The profile's segments (u in [0, m])."""
        return int(self._s.m)

    @property
    def n(self) -> int:
        """The section's segments (v in [0, n), periodic)."""
        return int(self._s.n)

    @property
    def domain(self) -> tuple[tuple[float, float], tuple[float, float]]:
        """((0, m), (0, n)): the ranges of u and v."""
        return (0.0, float(self.m)), (0.0, float(self.n))

    def evaluate(self, u: npt.ArrayLike, v: npt.ArrayLike) -> FloatArray:
        """Points s(u, v) of the surface.

        Parameters
        ----------
        u, v : float or array_like, shape (k,)
            Profile and section parameters, elementwise.

        Returns
        -------
        ndarray, shape (3,) or (k, 3)

        Raises
        ------
        AntipodalError
            When the lengths differ or a parameter is outside the domain.
        """
        a, b = _pair(u, v, ("u", "v"))
        return shaped(self._s.evaluate(a, b), is_scalar(u) and is_scalar(v))

    def normal(self, u: npt.ArrayLike, v: npt.ArrayLike) -> FloatArray:
        """Outward unit normals (the paper's eq. 24; (0, 0, +-1) at the poles).

        Parameters
        ----------
        u, v : float or array_like, shape (k,)
            Profile and section parameters, elementwise.

        Returns
        -------
        ndarray, shape (3,) or (k, 3)
        """
        a, b = _pair(u, v, ("u", "v"))
        return shaped(self._s.normal(a, b), is_scalar(u) and is_scalar(v))

    def grid(self, nu: int = 48, nv: int = 64) -> tuple[FloatArray, FloatArray, FloatArray]:
        """A grid of surface points for plotting.

        Parameters
        ----------
        nu, nv : int, optional
            Samples of u and of v (default 48 and 64; v's first sample is repeated at the end).

        Returns
        -------
        X, Y, Z : ndarray, shape (nu, nv + 1)
        """
        u = np.linspace(0.0, self.m, nu)
        v = np.linspace(0.0, self.n, nv + 1)
        v[-1] = 0.0
        uu, vv = np.meshgrid(u, v, indexing="ij")
        p = self.evaluate(uu.ravel(), vv.ravel()).reshape(nu, nv + 1, 3)
        return p[..., 0], p[..., 1], p[..., 2]

    def __reduce__(self) -> tuple[Any, ...]:
        # Pickled as its two curves (the surface is rebuilt and validated again).
        return (SphericalProduct, (self.profile, self.section))

    def __repr__(self) -> str:
        return f"SphericalProduct(m={self.m}, n={self.n})"


class Superquadric:
    """Barr's superquadric s(eta, omega) = (a1 C^e1 C^e2, a2 C^e1 S^e2, a3 S^e1) (signed powers
    of C = cos, S = sin; eta in [-pi/2, pi/2], omega in [-pi, pi]).

    Parameters
    ----------
    radii : sequence of 3 floats, optional
        a1, a2, a3 > 0, at most 1e60 (default (1, 1, 1)).
    exponents : sequence of 2 floats, optional
        e1, e2 in [0.05, 2) (default (1, 1), an ellipsoid).

    Raises
    ------
    AntipodalError
        When a radius is not > 0 or an exponent is outside [0.05, 2) (smaller ones raise coordinates to powers beyond a float).

    Notes
    -----
    Normals come from the implicit function and are correct everywhere. :meth:`evaluate` and
    :meth:`normal` take two numbers (shape (3,) out) or two 1-D arrays (shape (k, 3) out).
    """

    __slots__ = ("_s",)

    def __init__(self, radii: Sequence[float] = (1.0, 1.0, 1.0), exponents: Sequence[float] = (1.0, 1.0)) -> None:
        r = _numbers(radii, "radii", 3)
        e = _numbers(exponents, "exponents", 2)
        self._s = _native.Superquadric((r[0], r[1], r[2]), (e[0], e[1]))

    @classmethod
    def _wrap(cls, native: _native.Superquadric) -> Superquadric:
        """Wraps a native superquadric (already validated), e.g. a fit's."""
        obj = cls.__new__(cls)
        obj._s = native
        return obj

    @property
    def native(self) -> _native.Superquadric:
        """The wrapped native surface."""
        return self._s

    @property
    def radii(self) -> tuple[float, float, float]:
        """(a1, a2, a3)."""
        a, b, c = self._s.radii
        return float(a), float(b), float(c)

    @property
    def exponents(self) -> tuple[float, float]:
        """(e1, e2)."""
        a, b = self._s.exponents
        return float(a), float(b)

    def evaluate(self, eta: npt.ArrayLike, omega: npt.ArrayLike) -> FloatArray:
        """Points s(eta, omega) of the surface.

        Parameters
        ----------
        eta, omega : float or array_like, shape (k,)
            Latitude and longitude, elementwise.

        Returns
        -------
        ndarray, shape (3,) or (k, 3)
        """
        a, b = _pair(eta, omega, ("eta", "omega"))
        return shaped(self._s.evaluate(a, b), is_scalar(eta) and is_scalar(omega))

    def normal(self, eta: npt.ArrayLike, omega: npt.ArrayLike) -> FloatArray:
        """Outward unit normals of the surface.

        Parameters
        ----------
        eta, omega : float or array_like, shape (k,)
            Latitude and longitude, elementwise.

        Returns
        -------
        ndarray, shape (3,) or (k, 3)
        """
        a, b = _pair(eta, omega, ("eta", "omega"))
        return shaped(self._s.normal(a, b), is_scalar(eta) and is_scalar(omega))

    def grid(self, nu: int = 48, nv: int = 64) -> tuple[FloatArray, FloatArray, FloatArray]:
        """A grid of surface points for plotting.

        Parameters
        ----------
        nu, nv : int, optional
            Samples of eta and of omega (default 48 and 64).

        Returns
        -------
        X, Y, Z : ndarray, shape (nu, nv + 1)
        """
        eta = np.linspace(-np.pi / 2, np.pi / 2, nu)
        om = np.linspace(-np.pi, np.pi, nv + 1)
        ee, ww = np.meshgrid(eta, om, indexing="ij")
        p = self.evaluate(ee.ravel(), ww.ravel()).reshape(nu, nv + 1, 3)
        return p[..., 0], p[..., 1], p[..., 2]

    def __reduce__(self) -> tuple[Any, ...]:
        return (Superquadric, (self.radii, self.exponents))

    def __repr__(self) -> str:
        return f"Superquadric(radii={self.radii}, exponents={self.exponents})"


Surface3D = Union[SphericalProduct, Superquadric]


def surface_spec(obj: Surface3D, description: Optional[str] = None) -> dict[str, Any]:
    """The JSON-ready description of a 3-D object (the file format).

    Parameters
    ----------
    obj : SphericalProduct or Superquadric
        The object.
    description : str, optional
        Stored in the ``description`` field.

    Returns
    -------
    dict
        {type: 'spherical_product', profile, section} or {type: 'superquadric', radii, exponents}.

    Raises
    ------
    ArgumentTypeError
        When ``obj`` is not a 3-D object.
    """
    spec: dict[str, Any]
    if isinstance(obj, SphericalProduct):
        spec = {"type": "spherical_product", "profile": obj.profile.tolist(), "section": obj.section.tolist()}
    elif isinstance(obj, Superquadric):
        spec = {"type": "superquadric", "radii": list(obj.radii), "exponents": list(obj.exponents)}
    else:
        raise ArgumentTypeError(f"cannot describe {type(obj).__name__} as a 3-D object")
    if description is not None:
        spec["description"] = description
    return spec


@checked_call
def find_grasps_3d(
    obj: Surface3D,
    mu: float = 0.3,
    kappa: float = 1.0,
    gamma: float = 0.1,
    *,
    threads: Optional[int] = None,
    seed: int = 0,
    method: SolverMethod = "auto",
    max_boxes: Optional[int] = None,
    starts_per_pair: int = 4,
    time_limit: Optional[float] = None,
    progress: _progress.Progress = None,
) -> GraspResult:
    """Every critical pair of E = kappa/2 |s(w1) - s(w2)|^2 on a 3-D object.

    :func:`antipodal.find_grasps` calls this for a 3-D object; the arguments are the same.

    Parameters
    ----------
    obj : SphericalProduct or Superquadric
        The object.
    mu : float, optional
        Friction coefficient of the force-closure test, > 0 (default 0.3).
    kappa : float, optional
        Spring constant of E, > 0 (default 1).
    gamma : float, optional
        Torsional friction of the soft fingers, >= 0 (default 0.1; 0 = hard fingers, never
        force closure in 3-D).
    threads : int, optional
        Worker threads (None: all cores); the result does not depend on it.
    seed : int, optional
        Seed of the multistart's starts (default 0): the same seed gives the same result.
    method : {'auto', 'multistart', 'certified'}, optional
        'multistart': parallel multistart Newton with the Morse check, never ``certified``;
        ``morse_consistent`` says whether the identity holds. 'certified': ``certified`` then
        means proved complete (see Notes). 'auto' (default): 'certified' on a superquadric
        (its reduction is faster than the multistart) and on a spherical product (within a
        few times the multistart's time); the result's ``method`` names the one that ran.
    max_boxes : int, optional
        Certified mode: the most subdivision boxes per patch pair (None: the solver's default).
    starts_per_pair : int, optional
        Multistart: Newton starts per patch pair in the first round (default 4).
    time_limit : float, optional
        Seconds: when they run out the search returns what it found, neither certified nor
        Morse-consistent, with ``proof['stopped'] == 'time_limit'`` and the boxes it did not
        finish in ``proof['unresolved_boxes']``.
    progress : callable or bool, optional
        A callable(done, total) or True for a tqdm bar. Ctrl-C interrupts the call
        (``KeyboardInterrupt``).

    Returns
    -------
    GraspResult
        With 3-D critical points (``subset`` 'D21'..'D26', ``index_method``,
        ``local_degree``), ``subsets``, and for a multistart ``starts`` and ``rounds``.

    Raises
    ------
    AntipodalError
        For a bad argument.
    ArgumentTypeError
        When ``obj`` is not a 3-D object.

    Notes
    -----
    Spherical products, certified: Bernstein subdivision and Krawczyk on the 4-D patch pairs,
    each critical point's ``certified`` that it is the only root in its Krawczyk box (the pole
    pair: that its neighbourhood was resolved); the near-diagonal boxes are proved free by the
    chord Jacobian and the pole pair is divided out by a blow-up of the end segments.
    Superquadrics: central symmetry and strict convexity reduce the critical pairs to the
    ``{p, -p}`` with ``p`` parallel to its normal, solved in closed form with interval
    enclosures (including the pairs within 1e-300 of a symmetry plane when an exponent is near
    1); a circle of pairs that a rotation of the surface maps onto itself counts 0 in the
    Morse identity and every diameter of a sphere 1, so those objects are certified with their
    families (docs/families.md).
    """
    method = _checks.method(method)
    boxes = _checks.count(max_boxes, "max_boxes")
    starts = _checks.integer(starts_per_pair, "starts_per_pair", lo=1, hi=_checks.MAX_STARTS_PER_PAIR)
    if not isinstance(obj, (SphericalProduct, Superquadric)):
        raise ArgumentTypeError(f"find_grasps_3d: expected a SphericalProduct or a Superquadric, got {type(obj).__name__}")
    g = _checks.non_negative(gamma, "gamma")
    t = _checks.threads(threads)
    s = _checks.seed(seed)
    mu_f, kappa_f = positive(mu, "mu"), positive(kappa, "kappa")
    native = _native.find_grasps_3d(
        obj.native, mu_f, kappa_f, g, threads=t, seed=s, starts_per_pair=starts, method=method, max_boxes=boxes,
        time_limit=_progress.time_limit(time_limit),
        progress=_progress.callback(progress, f"find_grasps ({method})"),
    )
    res = GraspResult.from_native(native, mu_f, kappa_f, surface_spec(obj))
    _log.report(res)
    return res
