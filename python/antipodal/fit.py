"""Fitting objects to real data: B-spline curves to contour samples and masks, superquadrics
and spherical products to 3-D point clouds.

    import antipodal as ap
    xy = ap.contour_from_mask(mask, pixel_size=0.5)   # (k, 2) outer contour, data units
    fit = ap.fit_curve(xy, tol=0.01 * size)           # closed uniform cubic B-spline
    res = ap.find_grasps(fit.object, mu=0.3, pose=fit.pose)  # contacts in the data's frame

    cloud = ap.read_points("scan.ply")                # or a mesh (OBJ/STL/PLY) sampled
    fit = ap.fit_superquadric(cloud, outlier_ratio=0.1)
    fit = ap.fit_spherical_product(cloud, m=6, n=8)
    res = ap.find_grasps(fit.object, mu=0.5, gamma=0.2, method="certified", pose=fit.pose)

The numerics run in Rust (``antipodal::fit``): least squares on uniform knots with foot-point
parameter correction and a two-sided (samples to curve and curve to samples) objective, segments
grown until the Hausdorff error is within ``tol``, and a bending weight raised until the curve
is valid (regular, simple, no near-cusp). The object is built in its own frame (origin at the
samples' centroid, x along their principal axis); ``Fit.pose`` puts it back on the data.

Surfaces (also in Rust, ``antipodal::fit``): superquadrics by expectation–maximisation with a
Gaussian-plus-uniform outlier model and similarity switching (EMS, Liu et al. 2022), spherical
products with control points at fixed polar angles and free radii (valid by construction,
checked R-1..R-3). Their errors are measured over a dense area-weighted sampling of the fitted
surface against the (inlier) points; ``Fit.details["coverage"]`` is the fraction of the surface
with data near it, and a partial (single-view) cloud gets a warning.
"""

from __future__ import annotations

import warnings as _warnings
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any, Optional, Union, cast

import numpy as np
import numpy.typing as npt

from . import _native
from ._log import logger
from ._curve import BSplineCurve, as_points
from .errors import AntipodalError
from .pose import Pose
from .solve import _positive_int
from .surfaces import SphericalProduct, Superquadric

__all__ = ["Fit", "FitWarning", "contour_from_mask", "fit_curve", "fit_spherical_product", "fit_superquadric"]

FloatArray = npt.NDArray[np.float64]
FitObject = Union[BSplineCurve, list[BSplineCurve], Superquadric, SphericalProduct]


class FitWarning(UserWarning):
    """A fit that succeeded but that the user should look at (a partial view, many outliers)."""


@dataclass(frozen=True, eq=False)
class Fit:
    """A fitted object, in its own frame, and where it sits on the data.

    Attributes
    ----------
    object : BSplineCurve, list of BSplineCurve, Superquadric or SphericalProduct
        The fitted object in its own frame: one closed curve, one open curve per arc, or a
        surface.
    pose : Pose
        Maps object-frame points onto the data (``pose.apply(object.evaluate(u))``).
    hausdorff, rms, chamfer : float
        Errors against the data, in its units: the Hausdorff distance between the fit and the
        samples (curves: the samples' foot-point distances and the curve's distances to the
        samples' polyline; surfaces: over the inliers and a dense sampling of the surface), the
        root mean square of the samples' distances, and the mean of the two one-sided mean
        distances.
    size : float
        The data's bounding-box diagonal (what the relative errors divide by).
    segments : int
        Segments of the fitted curve (summed over the pieces of an occluded contour); for
        surfaces the profile's segments (spherical products) or 0 (superquadrics).
    details : dict
        Curves: ``segments_per_piece``, ``smooth`` (the bending weight each piece ended with)
        and ``reordered`` (whether the samples had to be put in order first). Surfaces:
        ``inliers`` (bool array, the points taken as inliers), ``coverage`` (area fraction of
        the surface with data near it) and ``warnings`` (also issued as :class:`FitWarning`).
    """

    object: FitObject
    pose: Pose
    hausdorff: float
    rms: float
    chamfer: float
    size: float
    segments: int
    details: dict[str, Any] = field(default_factory=dict)

    @property
    def hausdorff_relative(self) -> float:
        """``hausdorff / size``."""
        return self.hausdorff / self.size

    @property
    def chamfer_relative(self) -> float:
        """``chamfer / size``."""
        return self.chamfer / self.size

    @property
    def rms_relative(self) -> float:
        """``rms / size``."""
        return self.rms / self.size

    @property
    def warnings(self) -> list[str]:
        """What the fit warned about (a partial view, many outliers); empty when all is well."""
        return list(self.details.get("warnings", []))

    def sample(self, count: int = 400) -> FloatArray:
        """Points of the fitted object in the data's frame, for overlays.

        Parameters
        ----------
        count : int, optional
            About how many points (default 400), shared among the pieces of a curve; for a
            surface, a parameter grid of about that many points.

        Returns
        -------
        ndarray, shape (k, 2) or (k, 3)
            Curves: the pieces of an occluded contour one after the other; surfaces: (k, 3).
        """
        if isinstance(self.object, (Superquadric, SphericalProduct)):
            nv = max(4, int(np.sqrt(2 * count)))
            xs, ys, zs = self.object.grid(max(3, count // nv), nv)
            return self.pose.apply(np.stack([xs.ravel(), ys.ravel(), zs.ravel()], axis=1))
        pieces = self.object if isinstance(self.object, list) else [self.object]
        k = max(2, int(count) // len(pieces))
        out = []
        for c in pieces:
            lo, hi = c.domain
            u = np.linspace(lo, hi, k, endpoint=not c.closed)
            out.append(self.pose.apply(c.evaluate(u)))
        return np.concatenate(out)

    def __repr__(self) -> str:
        if isinstance(self.object, (Superquadric, SphericalProduct)):
            return (
                f"Fit({self.object!r}, hausdorff={self.hausdorff:.4g} ({100 * self.hausdorff_relative:.3g} % of size), "
                f"rms={self.rms:.4g}, chamfer={self.chamfer:.4g} ({100 * self.chamfer_relative:.3g} %))"
            )
        kind = "closed curve" if isinstance(self.object, BSplineCurve) else f"{len(self.object)} open pieces"
        return (
            f"Fit({kind}, {self.segments} segments, hausdorff={self.hausdorff:.4g} "
            f"({100 * self.hausdorff_relative:.3g} % of size), rms={self.rms:.4g}, chamfer={self.chamfer:.4g})"
        )


def _opt_pos(value: Optional[float], name: str) -> Optional[float]:
    if value is None:
        return None
    try:
        v = float(value)
    except (TypeError, ValueError, OverflowError):
        raise AntipodalError(f"{name} must be a number, got {value!r}") from None
    if not (np.isfinite(v) and v > 0):
        raise AntipodalError(f"{name} must be finite and > 0, got {v}")
    return v


def _is_arcs(points: Any) -> bool:
    if isinstance(points, np.ndarray) or not isinstance(points, Sequence) or not points:
        return False
    try:
        arr = np.asarray(points, dtype=np.float64)
    except (TypeError, ValueError, OverflowError):
        return True  # ragged: a list of arcs of different lengths
    return arr.ndim == 3


def fit_curve(
    points: Union[npt.ArrayLike, Sequence[npt.ArrayLike]],
    segments: Optional[int] = None,
    tol: Optional[float] = None,
    smooth: float = 0.0,
    *,
    ordered: Optional[bool] = None,
) -> Fit:
    """Fits a uniform cubic B-spline to planar samples of an object's boundary.

    Parameters
    ----------
    points : array_like, shape (n, 2), or a list of such arrays
        Samples of one closed contour, in order along it or not (``ordered=None`` detects it;
        unordered samples are put in order by a nearest-neighbour tour improved by 2-opt). A
        list of arrays is the arcs of an occluded contour, each in order, listed in order along
        the boundary: each gets an open curve and the object is the list of them.
    segments : int, optional
        Number of segments (per arc). With ``tol``, the number to start growing from.
    tol : float, optional
        The Hausdorff error to reach, in data units: segments grow (x1.5) until it is reached,
        and a ``ValueError`` says so when it cannot be. Default: segments grow towards 0.5 % of
        the data's bounding-box diagonal and the best valid fit is returned.
    smooth : float
        Bending weight (>= 0): the squared residual, relative to the object's size, traded for
        bending (a circle of radius R costs ``smooth * R**2``). Raised automatically (x10) when
        a fit would not be a valid object.
    ordered : bool, optional
        Whether the samples of a closed contour are in order (None: detected).

    Returns
    -------
    Fit
        The curve in its own frame, the pose onto the data, and the errors.

    Raises
    ------
    ValueError
        Too few points, non-finite, coincident or collinear points, samples that do not trace
        one contour, a tolerance that cannot be met, or no valid curve.
    """
    seg = _positive_int(segments, "segments")
    t = _opt_pos(tol, "tol")
    try:
        lam = float(smooth)
    except (TypeError, ValueError, OverflowError):
        raise AntipodalError(f"smooth must be a number, got {smooth!r}") from None
    if not (np.isfinite(lam) and lam >= 0):
        raise AntipodalError(f"smooth must be finite and >= 0, got {lam}")
    if _is_arcs(points):
        if ordered is not None:
            raise AntipodalError("ordered applies to a closed contour; arcs must be given in order")
        arcs = [as_points(a, f"arc {k}") for k, a in enumerate(cast(Sequence[npt.ArrayLike], points))]
        d = _native.fit_open_curves_2d(arcs, segments=seg, tol=t, smooth=lam)
    else:
        if ordered is not None and not isinstance(ordered, (bool, np.bool_)):
            raise AntipodalError(f"ordered must be True, False or None, got {ordered!r}")
        pts = as_points(cast(npt.ArrayLike, points), "points")
        d = _native.fit_curve_2d(pts, segments=seg, tol=t, smooth=lam, ordered=None if ordered is None else bool(ordered))
    curves = [BSplineCurve.from_native(c) for c in d["curves"]]
    obj: FitObject = curves[0] if curves[0].closed else curves
    logger.info(
        "fit_curve: %s, segments %s, smooth %s%s; Hausdorff %.6g of size %.6g",
        "closed curve" if curves[0].closed else f"{len(curves)} open arcs",
        [int(x) for x in d["segments"]],
        [float(x) for x in d["smooth"]],
        ", samples put in order first" if d["reordered"] else "",
        float(d["hausdorff"]),
        float(d["diagonal"]),
    )
    if any(float(x) > lam for x in d["smooth"]):
        logger.info("fit_curve: the bending weight was raised from %g to keep the curve valid", lam)
    return _fit_of(d, obj, int(sum(d["segments"])), {
        "segments_per_piece": [int(s) for s in d["segments"]],
        "smooth": [float(s) for s in d["smooth"]],
        "reordered": bool(d["reordered"]),
    })


def _fit_of(d: dict[str, Any], obj: FitObject, segments: int, details: dict[str, Any]) -> Fit:
    """A :class:`Fit` from a native fit's dict (pose and errors) and what the caller adds."""
    return Fit(
        object=obj,
        pose=Pose(d["rotation"], d["translation"]),
        hausdorff=float(d["hausdorff"]),
        rms=float(d["rms"]),
        chamfer=float(d["chamfer"]),
        size=float(d["diagonal"]),
        segments=segments,
        details=details,
    )


def _cloud(points: npt.ArrayLike) -> FloatArray:
    try:
        p = np.asarray(points, dtype=np.float64)
    except (TypeError, ValueError, OverflowError):
        raise AntipodalError("points must be an (n, 3) array of numbers") from None
    if p.ndim != 2 or p.shape[1] != 3:
        raise AntipodalError(f"points must have shape (n, 3), got {p.shape}")
    return np.ascontiguousarray(p)


def _surface_fit(d: dict[str, Any], obj: Union[Superquadric, SphericalProduct], segments: int) -> Fit:
    warns = [str(w) for w in d["warnings"]]
    for w in warns:
        _warnings.warn(w, FitWarning, stacklevel=3)
    return _fit_of(d, obj, segments,
                   {"inliers": np.asarray(d["inliers"], dtype=bool), "coverage": float(d["coverage"]), "warnings": warns})


def fit_superquadric(points: npt.ArrayLike, outlier_ratio: float = 0.1, *,
                     symmetry: Union[bool, str] = False) -> Fit:
    """Fits a superquadric with its pose to a 3-D point cloud, robust to outliers.

    Expectation–maximisation with a Gaussian-plus-uniform outlier model (EMS, Liu et al. 2022):
    each point's inlier probability from its radial distance, Levenberg–Marquardt on the
    weighted distances (exponents over (0, 2), bounded to [0.05, 1.95]; radii; rotation;
    translation), and switching to geometrically similar superquadrics to leave local minima.

    Parameters
    ----------
    points : array_like, shape (n, 3)
        Points on the object's surface (n >= 20), e.g. :func:`antipodal.read_points`.
    outlier_ratio : float
        The prior fraction of outliers, in [0, 1) (0: plain least squares).
    symmetry : bool or 'auto'
        A symmetry prior for partial (single-view) clouds: the plain fit tells which side has
        no data; the cloud is mirrored about the plane through its rim facing that side (where
        the visible surface of an object symmetric about a plane facing the camera ends) and
        the superquadric fitted to both halves. True: always; 'auto': when the plain fit
        covers less than 85 % of its surface; False (default): never.

    Returns
    -------
    Fit
        ``object`` a :class:`Superquadric` in its own frame, ``pose`` onto the data, errors over
        the inliers (``details["inliers"]``), always against the given points only. A partial
        (single-view) cloud gets a :class:`FitWarning` and its uncovered side counts in
        ``chamfer`` and ``hausdorff``; the prior, when applied, adds a warning saying so.

    Raises
    ------
    ValueError
        Too few points, non-finite, coincident, collinear or coplanar points, an
        ``outlier_ratio`` outside [0, 1), or a ``symmetry`` other than True, False, 'auto'.
    """
    pts = _cloud(points)
    try:
        w = float(outlier_ratio)
    except (TypeError, ValueError, OverflowError):
        raise AntipodalError(f"outlier_ratio must be a number, got {outlier_ratio!r}") from None
    if symmetry is True or symmetry is False or isinstance(symmetry, np.bool_):
        mode = "on" if symmetry else "off"
    elif symmetry == "auto":
        mode = "auto"
    else:
        raise AntipodalError(f"symmetry must be True, False or 'auto', got {symmetry!r}")
    d = _native.fit_superquadric_3d(pts, outlier_ratio=w, symmetry=mode)
    return _surface_fit(d, Superquadric._wrap(d["object"]), 0)


def fit_spherical_product(points: npt.ArrayLike, m: int = 6, n: int = 8, axis: Optional[npt.ArrayLike] = None) -> Fit:
    """Fits a spherical-product surface to a 3-D cloud of a closed, star-shaped object.

    In the frame of the cloud's superquadric fit (its centre; ``axis`` or the best of its three
    axes as the axis of revolution) the profile's ``m + 1`` control points sit at the polar
    angles ``pi k / m`` and the section's ``n`` at the angles ``2 pi j / n``; only their radii are
    fitted (alternating linear least squares with foot-point correction), so the surface is
    valid by construction (the library's R-1..R-3 checks pass, or the smoothing is raised).

    Parameters
    ----------
    points : array_like, shape (n, 3)
        Points all round the object's surface.
    m, n : int
        Profile segments (2..64) and section control points (4..128).
    axis : array_like, shape (3,), optional
        The axis of revolution in the data's frame.

    Returns
    -------
    Fit
        ``object`` a :class:`SphericalProduct` in its own frame, ``pose`` onto the data.

    Raises
    ------
    ValueError
        Bad data (as :func:`fit_superquadric`), a cloud that is not a closed surface round its
        centre (a partial view) or not star-shaped, bad ``m``, ``n`` or ``axis``.
    """
    pts = _cloud(points)
    mm, nn = _positive_int(m, "m"), _positive_int(n, "n")
    if mm is None or nn is None:
        raise AntipodalError(f"m and n must be positive integers, got {m!r} and {n!r}")
    ax = None
    if axis is not None:
        a = np.asarray(axis, dtype=np.float64)
        if a.shape != (3,):
            raise AntipodalError(f"axis must be 3 numbers, got shape {a.shape}")
        ax = (float(a[0]), float(a[1]), float(a[2]))
    d = _native.fit_spherical_product_3d(pts, m=mm, n=nn, axis=ax)
    return _surface_fit(d, SphericalProduct._wrap(d["object"]), mm)


def _largest_loop(loops: list[FloatArray]) -> FloatArray:
    def area(p: FloatArray) -> float:
        x, y = p[:, 0], p[:, 1]
        return abs(0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y)))

    return max(loops, key=area)


def contour_from_mask(mask: npt.ArrayLike, pixel_size: float = 1.0, *, method: str = "auto") -> FloatArray:
    """The sub-pixel outer contour of the largest region of a mask.

    Parameters
    ----------
    mask : array_like, shape (rows, cols)
        A binary mask (bool or 0/1) or an image with values in [0, 1]; the contour follows the
        level 0.5, interpolated linearly between pixel centres.
    pixel_size : float
        The size of a pixel in data units.
    method : {'auto', 'skimage', 'native'}
        'skimage': scikit-image's ``find_contours`` (``pip install antipodal[image]``);
        'native': the library's own marching squares (same convention: the background is
        fully connected); 'auto': scikit-image when installed.

    Returns
    -------
    ndarray, shape (k, 2)
        The contour's points in order, ``(x, y) = (column, row) * pixel_size`` (the image's
        frame: y grows downwards), the first point not repeated.

    Raises
    ------
    ValueError
        A mask that is not 2-D, has non-finite values, or has no pixel above 0.5.
    """
    try:
        m = np.asarray(mask, dtype=np.float64)
    except (TypeError, ValueError, OverflowError):
        raise AntipodalError("mask must be a 2-D array of numbers or booleans") from None
    if m.ndim != 2 or m.size == 0:
        raise AntipodalError(f"mask must be a non-empty 2-D array, got shape {m.shape}")
    ps = _opt_pos(pixel_size, "pixel_size")
    assert ps is not None
    if not np.all(np.isfinite(m)):
        raise AntipodalError("mask has non-finite values")
    if not np.any(m > 0.5):
        raise AntipodalError("the mask is empty: no pixel is above 0.5")
    if method not in ("auto", "skimage", "native"):
        raise AntipodalError(f"method must be 'auto', 'skimage' or 'native', got {method!r}")
    if method != "native":
        try:
            from skimage import measure
        except ImportError:
            if method == "skimage":
                raise AntipodalError("method='skimage' needs scikit-image (pip install antipodal[image])") from None
            logger.info("contour_from_mask: scikit-image is not installed; falling back to the native marching squares")
        else:
            loops = measure.find_contours(np.pad(m, 1), 0.5)
            # (row, col) in the padded image, closed (the first point repeated last)
            xy = [np.ascontiguousarray(c[:-1, ::-1] - 1.0) * ps for c in loops if len(c) > 3]
            return _largest_loop(xy)
    pts, _loops = _native.contour_from_mask(np.ascontiguousarray(m), ps)
    return np.asarray(pts, dtype=np.float64)
