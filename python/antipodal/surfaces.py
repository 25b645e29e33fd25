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

from . import _checks, _native
from ._checks import checked_call, positive
from ._curve import as_params, as_points
from .errors import AntipodalError, ArgumentTypeError
from .results import GraspResult

__all__ = ["SphericalProduct", "Superquadric", "Surface3D", "find_grasps_3d", "surface_spec"]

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
    """s(u, v) = (f1(u) g1(v), f1(u) g2(v), f2(u)): an open uniform cubic B-spline profile f
    (m + 3 control points (r, z), u in [0, m]) and a closed one g (n control points, v in [0, n)).

    Validated on construction (paper R-1..R-3): both curves regular, the profile on the axis at
    both ends with horizontal tangents there and off the axis inside, the section star-shaped
    about the axis. A violation raises :class:`~antipodal.AntipodalError` naming the condition and where it fails.
    """

    __slots__ = ("_s",)

    def __init__(self, profile: npt.ArrayLike, section: npt.ArrayLike) -> None:
        self._s = _native.SphericalProduct(as_points(profile, "profile"), as_points(section, "section"))

    @classmethod
    def capped(cls, points: npt.ArrayLike, section: npt.ArrayLike) -> SphericalProduct:
        """A pole-capped profile from [top pole (0, z), interior points..., bottom pole (0, z)]:
        the end control points are mirrored across the axis (docs/conventions.md §5)."""
        obj = cls.__new__(cls)
        obj._s = _native.SphericalProduct.capped(as_points(points, "points"), as_points(section, "section"))
        return obj

    @property
    def native(self) -> _native.SphericalProduct:
        return self._s

    @property
    def profile(self) -> FloatArray:
        return np.asarray(self._s.profile, dtype=np.float64)

    @property
    def section(self) -> FloatArray:
        return np.asarray(self._s.section, dtype=np.float64)

    @property
    def m(self) -> int:
        return int(self._s.m)

    @property
    def n(self) -> int:
        return int(self._s.n)

    @property
    def domain(self) -> tuple[tuple[float, float], tuple[float, float]]:
        return (0.0, float(self.m)), (0.0, float(self.n))

    def evaluate(self, u: npt.ArrayLike, v: npt.ArrayLike) -> FloatArray:
        """Points s(u, v), shape (k, 3)."""
        a, b = _pair(u, v, ("u", "v"))
        return np.asarray(self._s.evaluate(a, b), dtype=np.float64)

    def normal(self, u: npt.ArrayLike, v: npt.ArrayLike) -> FloatArray:
        """Outward unit normals (eq. 24; (0, 0, +-1) at the poles), shape (k, 3)."""
        a, b = _pair(u, v, ("u", "v"))
        return np.asarray(self._s.normal(a, b), dtype=np.float64)

    def grid(self, nu: int = 48, nv: int = 64) -> tuple[FloatArray, FloatArray, FloatArray]:
        """(X, Y, Z) arrays of shape (nu, nv + 1) for plotting."""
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
    """Barr's superquadric: s(eta, omega) = (a1 C^e1 C^e2, a2 C^e1 S^e2, a3 S^e1), signed
    powers, exponents in (0, 2); normals from the implicit function, correct everywhere."""

    __slots__ = ("_s",)

    def __init__(self, radii: Sequence[float] = (1.0, 1.0, 1.0), exponents: Sequence[float] = (1.0, 1.0)) -> None:
        r = _numbers(radii, "radii", 3)
        e = _numbers(exponents, "exponents", 2)
        self._s = _native.Superquadric((r[0], r[1], r[2]), (e[0], e[1]))

    @property
    def native(self) -> _native.Superquadric:
        return self._s

    @property
    def radii(self) -> tuple[float, float, float]:
        a, b, c = self._s.radii
        return float(a), float(b), float(c)

    @property
    def exponents(self) -> tuple[float, float]:
        a, b = self._s.exponents
        return float(a), float(b)

    def evaluate(self, eta: npt.ArrayLike, omega: npt.ArrayLike) -> FloatArray:
        a, b = _pair(eta, omega, ("eta", "omega"))
        return np.asarray(self._s.evaluate(a, b), dtype=np.float64)

    def normal(self, eta: npt.ArrayLike, omega: npt.ArrayLike) -> FloatArray:
        a, b = _pair(eta, omega, ("eta", "omega"))
        return np.asarray(self._s.normal(a, b), dtype=np.float64)

    def grid(self, nu: int = 48, nv: int = 64) -> tuple[FloatArray, FloatArray, FloatArray]:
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
    """The JSON-ready description of a 3-D object (the file format)."""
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
    method: str = "multistart",
    max_boxes: Optional[int] = None,
) -> GraspResult:
    """Every critical pair of E = kappa/2 |s(w1) - s(w2)|^2 on a 3-D object. ``gamma``: torsional
    friction of the soft fingers (0 = hard fingers, never force closure in 3-D).

    ``method="multistart"`` (default): parallel multistart with the Morse check; ``certified``
    says whether the identity holds. ``method="certified"``: ``certified`` then means proved
    complete. Spherical products: Bernstein subdivision and Krawczyk on the 4-D patch pairs,
    ``max_boxes`` per pair, each critical point's ``certified`` that it is the only root in its
    Krawczyk box (the pole pair: that its neighbourhood was resolved); the near-diagonal boxes
    are proved free by the chord Jacobian and the pole pair is divided out by a blow-up of the
    end segments; an object of the size of the paper's Example 2 is certified in well under a
    second. Superquadrics: central symmetry and strict convexity reduce the critical pairs to
    the ``{p, -p}`` with ``p`` parallel to its normal, solved in closed form with interval
    enclosures (including the pairs within 1e-300 of a symmetry plane when an exponent is near
    1); a circular section (a family of pairs) is reported and not certified."""
    method = _checks.method(method)
    boxes = _checks.count(max_boxes, "max_boxes")
    if not isinstance(obj, (SphericalProduct, Superquadric)):
        raise ArgumentTypeError(f"find_grasps_3d: expected a SphericalProduct or a Superquadric, got {type(obj).__name__}")
    g = _checks.non_negative(gamma, "gamma")
    t = _checks.threads(threads)
    s = _checks.seed(seed)
    mu_f, kappa_f = positive(mu, "mu"), positive(kappa, "kappa")
    native = _native.find_grasps_3d(obj.native, mu_f, kappa_f, g, threads=t, seed=s, method=method, max_boxes=boxes)
    return GraspResult.from_native(native, mu_f, kappa_f, surface_spec(obj))
