"""Fitting objects to real data: B-spline curves to contour samples and masks.

    import antipodal as ap
    xy = ap.contour_from_mask(mask, pixel_size=0.5)   # (k, 2) outer contour, data units
    fit = ap.fit_curve(xy, tol=0.01 * size)           # closed uniform cubic B-spline
    res = ap.find_grasps(fit.object, mu=0.3, pose=fit.pose)  # contacts in the data's frame

The numerics run in Rust (``antipodal::fit``): least squares on uniform knots with foot-point
parameter correction and a two-sided (samples to curve and curve to samples) objective, segments
grown until the Hausdorff error is within ``tol``, and a bending weight raised until the curve
is valid (regular, simple, no near-cusp). The object is built in its own frame (origin at the
samples' centroid, x along their principal axis); ``Fit.pose`` puts it back on the data.
"""

from __future__ import annotations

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

__all__ = ["Fit", "contour_from_mask", "fit_curve"]

FloatArray = npt.NDArray[np.float64]
FitObject = Union[BSplineCurve, list[BSplineCurve]]


@dataclass(frozen=True, eq=False)
class Fit:
    """A fitted object, in its own frame, and where it sits on the data.

    Attributes
    ----------
    object : BSplineCurve or list of BSplineCurve
        The fitted object in its own frame: one closed curve, or one open curve per arc.
    pose : Pose
        Maps object-frame points onto the data (``pose.apply(object.evaluate(u))``).
    hausdorff, rms, chamfer : float
        Errors against the data, in its units: the Hausdorff distance between the curve and the
        samples (the samples' foot-point distances and the curve's distances to the samples'
        polyline), the root mean square of the samples' distances, and the mean of the two
        one-sided mean distances.
    size : float
        The data's bounding-box diagonal (what the relative errors divide by).
    segments : int
        Segments of the fitted curve (summed over the pieces of an occluded contour).
    details : dict
        ``segments_per_piece``, ``smooth`` (the bending weight each piece ended with) and
        ``reordered`` (whether the samples had to be put in order first).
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

    def sample(self, count: int = 400) -> FloatArray:
        """Points of the fitted curve(s) in the data's frame, for overlays.

        Parameters
        ----------
        count : int, optional
            About how many points (default 400), shared among the pieces.

        Returns
        -------
        ndarray, shape (k, 2)
            The pieces of an occluded contour one after the other.
        """
        pieces = self.object if isinstance(self.object, list) else [self.object]
        k = max(2, int(count) // len(pieces))
        out = []
        for c in pieces:
            lo, hi = c.domain
            u = np.linspace(lo, hi, k, endpoint=not c.closed)
            out.append(self.pose.apply(c.evaluate(u)))
        return np.concatenate(out)

    def __repr__(self) -> str:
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
    except (TypeError, ValueError):
        raise AntipodalError(f"{name} must be a number, got {value!r}") from None
    if not (np.isfinite(v) and v > 0):
        raise AntipodalError(f"{name} must be finite and > 0, got {v}")
    return v


def _is_arcs(points: Any) -> bool:
    if isinstance(points, np.ndarray) or not isinstance(points, Sequence) or not points:
        return False
    try:
        arr = np.asarray(points, dtype=np.float64)
    except (TypeError, ValueError):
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
    except (TypeError, ValueError):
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
    return Fit(
        object=obj,
        pose=Pose(d["rotation"], d["translation"]),
        hausdorff=float(d["hausdorff"]),
        rms=float(d["rms"]),
        chamfer=float(d["chamfer"]),
        size=float(d["diagonal"]),
        segments=int(sum(d["segments"])),
        details={
            "segments_per_piece": [int(s) for s in d["segments"]],
            "smooth": [float(s) for s in d["smooth"]],
            "reordered": bool(d["reordered"]),
        },
    )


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
    except (TypeError, ValueError):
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
