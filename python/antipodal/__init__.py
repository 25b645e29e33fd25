"""antipodal: every two-finger antipodal point grasp on a smooth planar object, certified.

    import antipodal as ap
    curve = ap.BSplineCurve(points, closed=True)      # (n, 2) control points
    res = ap.find_grasps(curve, mu=0.3, kappa=1.0)
    res.critical_points, res.grasps, res.families, res.certified, res.morse_sum

Real data: ``fit_curve(points)`` fits a curve to contour samples (``contour_from_mask`` gets
them from an image) and returns a :class:`Fit` whose ``pose`` puts the grasps back on the data
(``find_grasps(fit.object, pose=fit.pose)``); ``fit_superquadric`` and ``fit_spherical_product``
do the same for 3-D point clouds (``read_points`` reads them, or samples a mesh), and
``to_mesh`` exports any object as a mesh with its proven error.

Objects can be read from and written to JSON files (:func:`load`, :func:`save`); the
``antipodal`` command line tool and :mod:`antipodal.plotting` draw the paper's figures.
"""

from __future__ import annotations

from importlib import resources
from pathlib import Path

from ._curve import BSplineCurve
from ._native import __version__
from .errors import (
    AntipodalError,
    ArgumentTypeError,
    ObjectFileError,
    ObjectFileNotFoundError,
    SolverError,
)
from .batch import find_grasps_many, plan_grasps_many, write_grasp_table
from .feasibility import Gripper, Plan, PlannedGrasp, certify, margin, plan_grasps
from .fit import Fit, FitWarning, contour_from_mask, fit_curve, fit_spherical_product, fit_superquadric
from .formats import FormatError, Pieces, dumps, load, load_pose, loads, parse, save, to_spec
from .interactive import to_html  # also registers GraspResult.to_html (plotly is loaded only when drawing)
from .mesh import Mesh, to_mesh
from .pose import Pose
from .readers import load_mesh, read_points, sample_mesh
from .results import CriticalPoint, Family, GraspResult, TrustResult
from .solve import find_grasps, multistart, trust
from .surfaces import SphericalProduct, Superquadric

__all__ = [
    "AntipodalError",
    "ArgumentTypeError",
    "BSplineCurve",
    "CriticalPoint",
    "Family",
    "Fit",
    "FitWarning",
    "Mesh",
    "FormatError",
    "GraspResult",
    "ObjectFileError",
    "ObjectFileNotFoundError",
    "Gripper",
    "Plan",
    "PlannedGrasp",
    "Pieces",
    "SolverError",
    "Pose",
    "SphericalProduct",
    "Superquadric",
    "TrustResult",
    "__version__",
    "certify",
    "contour_from_mask",
    "dumps",
    "example_path",
    "find_grasps",
    "find_grasps_many",
    "fit_curve",
    "fit_spherical_product",
    "fit_superquadric",
    "load",
    "load_mesh",
    "load_pose",
    "loads",
    "margin",
    "multistart",
    "parse",
    "plan_grasps",
    "plan_grasps_many",
    "read_points",
    "sample_mesh",
    "save",
    "to_html",
    "to_mesh",
    "to_spec",
    "trust",
    "write_grasp_table",
]


def example_path() -> Path:
    """The path of the built-in object file: the paper's Example 1.

    Returns
    -------
    Path
        A JSON object file (an 8-segment closed B-spline, docs/example1.md) for :func:`load`.

    Examples
    --------
    >>> import antipodal as ap
    >>> ap.load(ap.example_path())
    BSplineCurve(closed, 8 segments, 8 control points)
    """
    return Path(str(resources.files(__package__).joinpath("data", "paper_example1.json")))
