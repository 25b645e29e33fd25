"""The ``antipodal`` command line tool (also ``python -m antipodal``).

    antipodal fit INPUT --model curve|superquadric|spherical-product [--tol T] --out OBJECT.json
                  [--plot FIT.png] [--export MESH.stl]
    antipodal grasps OBJECT.json|MESH|CLOUD [--model M] [--mu 0.3] [--kappa 1] [--threads N] [--min-width W]
                     [--max-width W] [--gamma G] [--method auto|multistart|certified] [--json]
                     [--plot OUT.png] [--html OUT.html] [--gripper-width MIN MAX] [--finger-radius R]
                     [--finger-length L] [--rank KEYS] [--exclude PIECE:LO:HI ...] [-v]
    antipodal batch FILES_OR_DIRS... --out grasps.parquet [--scheduler ADDRESS] [--mu 0.3] ...
    antipodal example [--out DIR] [--mu 0.3] [--kappa 1] [--threads N] [--min-width W] [--max-width W]
    antipodal tactile-demo ... [--save-capture CAPTURE.wav]
    antipodal tactile-decode CAPTURE --calibration CAL.json [--window T] [--hop H] [--json]

``-v`` / ``--verbose`` (before or after the command) logs what the library decides on stderr
(``-vv``: more detail).

Exit codes: 0 success; 2 bad input (a missing or malformed object file, an invalid object, a bad
or inapplicable option), with one line on stderr; 1 an internal or solver failure, or a failure to write an
output (a figure), also one line on stderr; 130 interrupted. Never a traceback. When the reader of
the output goes away (``antipodal grasps X --json | head -1``) the tool stops quietly with 0.
"""

from __future__ import annotations

import argparse
import importlib
import json
import math
import os
import sys
import time
import warnings
from collections.abc import Callable, Sequence
from pathlib import Path
from types import ModuleType
from typing import NoReturn, Optional, Union, cast

import numpy as np

from . import __version__, _log, example_path, find_grasps, load
from ._optional import MissingDependencyError
from ._curve import BSplineCurve
from ._report import format_plan, format_table
from .errors import AntipodalError, SolverError
from .feasibility import Gripper, plan_grasps, save_plan_figure
from .fit import Fit, FitWarning, contour_from_mask, fit_curve, fit_spherical_product, fit_superquadric
from .formats import AnyObject, load_pose, save, to_spec
from .mesh import to_mesh
from .pose import Pose
from .readers import MESH_SUFFIXES, POINT_SUFFIXES, read_points
from .results import GraspResult
from .surfaces import SphericalProduct, Superquadric

__all__ = ["main", "format_table", "build_parser"]

EXIT_OK = 0
EXIT_FAILURE = 1
EXIT_USAGE = 2
EXIT_INTERRUPTED = 130


class UserError(Exception):
    """A problem with the user's input: reported on one line, exit code 2."""


class OutputError(Exception):
    """An output (a figure) could not be written: reported on one line, exit code 1."""


class _Parser(argparse.ArgumentParser):
    """An argument parser whose errors are one line on stderr and exit code 2."""

    def error(self, message: str) -> NoReturn:
        self.exit(EXIT_USAGE, f"{self.prog}: error: {message} (see {self.prog} --help)\n")


def _positive(text: str) -> float:
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    if not v > 0 or v == float("inf"):
        raise argparse.ArgumentTypeError(f"must be a finite number > 0, got {text}")
    return v


def _nonneg(text: str) -> float:
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    if not v >= 0 or v == float("inf"):
        raise argparse.ArgumentTypeError(f"must be a finite number >= 0, got {text}")
    return v


def _threads(text: str) -> int:
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not an integer: {text!r}") from None
    if v < 1:
        raise argparse.ArgumentTypeError(f"must be >= 1, got {v}")
    return v


def _exclude(text: str) -> tuple[int, float, float]:
    """``PIECE:LO:HI`` (``--exclude``) as (piece, u_lo, u_hi); the ranges are checked against
    the object by :func:`antipodal.find_grasps`."""
    parts = text.split(":")
    if len(parts) != 3:
        raise argparse.ArgumentTypeError(f"expected PIECE:LO:HI (e.g. 0:1.5:2), got {text!r}")
    try:
        piece = int(parts[0])
    except ValueError:
        raise argparse.ArgumentTypeError(f"PIECE must be an integer in {text!r}") from None
    try:
        lo, hi = float(parts[1]), float(parts[2])
    except ValueError:
        raise argparse.ArgumentTypeError(f"LO and HI must be numbers in {text!r}") from None
    if piece < 0 or not (math.isfinite(lo) and math.isfinite(hi)) or not lo < hi:
        raise argparse.ArgumentTypeError(f"need PIECE >= 0 and finite LO < HI, got {text!r}")
    return piece, lo, hi


def _verbose(p: argparse.ArgumentParser, top: bool = False) -> None:
    """``-v`` / ``--verbose`` (on the tool and on each command, so that either place works)."""
    p.add_argument(
        "-v",
        "--verbose",
        action="count",
        default=0 if top else argparse.SUPPRESS,
        help="log what the library decides on stderr (-vv: more detail)",
    )


def _tactile_cli() -> Optional[ModuleType]:
    try:
        return importlib.import_module("antipodal.tactile_cli")
    except ModuleNotFoundError as e:
        if e.name not in ("antipodal.tactile_cli",):
            raise
        return None


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="antipodal",
        description="Every two-finger antipodal point grasp of a smooth object, with a completeness "
        "certificate: planar B-spline curves (closed, or open pieces of an occluded object) and 3-D "
        "spherical products and superquadrics; grasp planning for a parallel-jaw gripper; and the "
        "LC-resonance tactile skin demo.",
        epilog="Exit codes: 0 success, 2 bad input, 1 internal or output failure.",
    )
    parser.add_argument("--version", action="version", version=f"antipodal {__version__}")
    _verbose(parser, top=True)
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    sub.required = True

    g = sub.add_parser("grasps", help="find every antipodal grasp of an object file, a mesh or a point cloud")
    g.add_argument("object", metavar="OBJECT", help="object file (.json, see the README for the format), or a mesh "
                   "(.obj/.stl/.ply) or cloud (.ply/.npy/.csv) to fit first with --model")
    g.add_argument("--model", choices=MODELS, default=None,
                   help="for a mesh or cloud: the model to fit (default: superquadric for 3-D data, curve for 2-D)")
    g.add_argument("--points", type=_threads, default=2000, metavar="N", help="meshes: points sampled (default 2000)")
    _solver_options(g)
    _surface_options(g)
    g.add_argument(
        "--exclude",
        action="append",
        type=_exclude,
        default=None,
        metavar="PIECE:LO:HI",
        help="2-D: no finger on piece PIECE (0 for a closed curve) for LO <= u <= HI; repeatable, added "
        "to the intervals the object file gives",
    )
    g.add_argument("--json", action="store_true", help="print one JSON document instead of the table")
    g.add_argument("--plot", metavar="OUT.png", type=Path, help="also draw the object with its grasps")
    g.add_argument("--html", metavar="OUT.html", type=Path, help="also write the interactive view: one offline HTML "
                   "page (hover, filters by kind and force closure; needs plotly: pip install 'antipodal[html]')")
    g.add_argument("--gripper-width", nargs=2, type=_nonneg, metavar=("MIN", "MAX"), help="gripper opening range")
    g.add_argument("--finger-radius", type=_positive, metavar="R", help="round fingertip radius (plans the grasps)")
    g.add_argument("--finger-length", type=_nonneg, metavar="L", help="finger body length (default 4 R)")
    g.add_argument("--rank", default=None, metavar="KEYS", help="plan and rank the grasps by comma-separated keys among margin, min_friction, width, energy, "
        "stability, clearance; a leading '-' reverses one (default margin)")

    f = sub.add_parser("fit", help="fit an object to data: contour points, a mask image, a mesh or a point cloud")
    f.add_argument("input", metavar="INPUT", type=Path, help="(n, 2) or (n, 3) points as .npy or .csv, a mask as .png, "
                   "a mesh as .obj/.stl/.ply (sampled), or a point cloud as .ply")
    f.add_argument("--model", choices=MODELS, default=None,
                   help="the model to fit (default: curve for 2-D data, superquadric for 3-D)")
    f.add_argument("--points", type=_threads, default=2000, metavar="N", help="meshes: points sampled (default 2000)")
    f.add_argument("--outlier-ratio", type=_nonneg, default=0.1, help="superquadric: prior outlier ratio (default 0.1)")
    f.add_argument("--m", type=_threads, default=6, help="spherical product: profile segments (default 6)")
    f.add_argument("--n", type=_threads, default=8, help="spherical product: section control points (default 8)")
    f.add_argument("--axis", type=float, nargs=3, default=None, metavar=("X", "Y", "Z"),
                   help="spherical product: the axis of revolution (default: the best of the superquadric's)")
    f.add_argument("--export", metavar="MESH", type=Path, default=None,
                   help="also write the fitted object as a mesh (.stl/.obj/.ply) or polygon (.obj/.csv), in the data's frame")
    f.add_argument("--out", metavar="OBJECT.json", type=Path, required=True, help="where to write the object")
    f.add_argument("--tol", type=_positive, default=None, help="Hausdorff error to reach, in data units")
    f.add_argument("--segments", type=_threads, default=None, metavar="N", help="segments (start count with --tol)")
    f.add_argument("--smooth", type=_nonneg, default=0.0, help="bending weight (default 0)")
    f.add_argument("--pixel-size", type=_positive, default=1.0, help="mask images: data units per pixel")
    f.add_argument("--plot", metavar="FIT.png", type=Path, help="also draw the fit over its data")

    e = sub.add_parser("example", help="the paper's Example 1: table and figures")
    e.add_argument("--out", metavar="DIR", type=Path, default=Path("antipodal-example"), help="figure directory")
    _solver_options(e)

    b = sub.add_parser(
        "batch",
        help="grasps of many object files (in parallel, or on a Dask cluster) into one grasp table",
        description="Finds the grasps of every object file (directories: their *.json files) and writes "
        "one table row per critical point (.parquet or .jsonl). An invalid object gets one row with its "
        "error; the others are unaffected.",
    )
    b.add_argument("inputs", nargs="+", metavar="FILES_OR_DIRS", help="object files or directories of them")
    b.add_argument("--out", required=True, type=Path, metavar="TABLE", help="the grasp table: .parquet or .jsonl")
    b.add_argument("--scheduler", metavar="ADDRESS", help="a Dask scheduler, e.g. tcp://scheduler:8786")
    b.add_argument("--progress", action="store_true", help="report progress on stderr")
    b.add_argument("--mu", type=_positive, default=0.3, help="friction coefficient (default 0.3)")
    b.add_argument("--kappa", type=_positive, default=1.0, help="spring constant of E (default 1)")
    b.add_argument("--threads", type=_threads, default=None, help="threads per object (default 1)")
    b.add_argument("--gamma", type=_nonneg, default=0.1, help="3-D: torsional friction of the soft fingers")
    b.add_argument("--method", choices=("auto", "multistart", "certified"), default="auto",
                   help="3-D solver (default auto: the certified mode on superquadrics and spherical products)")

    for cmd in (g, f, e, b):
        _verbose(cmd)
    tactile = _tactile_cli()
    if tactile is not None:
        tactile.add_parser(sub)
        demo = sub.choices.get("tactile-demo")
        if demo is not None and not any("--verbose" in act.option_strings for act in demo._actions):
            _verbose(demo)
    else:
        sub.add_parser("tactile-demo", help="tactile skin demo (not installed)", add_help=False).add_argument(
            "rest", nargs=argparse.REMAINDER
        )
    return parser


def _solver_options(p: argparse.ArgumentParser) -> None:
    """The options of every search (2-D and 3-D)."""
    p.add_argument("--mu", type=_positive, default=0.3, help="friction coefficient (default 0.3)")
    p.add_argument("--kappa", type=_positive, default=1.0, help="spring constant of E (default 1)")
    p.add_argument("--threads", type=_threads, default=None, help="worker threads (default: all cores)")
    p.add_argument("--min-width", type=_nonneg, default=None, metavar="W", help="smallest gripper opening")
    p.add_argument("--max-width", type=_nonneg, default=None, metavar="W", help="largest gripper opening")
    p.add_argument("--time-limit", type=_positive, default=None, metavar="SECONDS",
                   help="stop the search after SECONDS and print what it found, marked incomplete (not certified)")


def _surface_options(p: argparse.ArgumentParser) -> None:
    """The options that only 3-D objects use (``grasps`` only: the example is planar)."""
    p.add_argument("--gamma", type=_nonneg, default=0.1, help="3-D: torsional friction of the soft fingers (default 0.1)")
    p.add_argument(
        "--method",
        choices=("auto", "multistart", "certified"),
        default=None,
        help="3-D: auto (default: the certified mode on superquadrics and spherical products), "
        "multistart (parallel, with the Morse check), or certified: proved complete (spherical "
        "products by subdivision, superquadrics by their symmetry reduction; not with the gripper "
        "options). 2-D objects are always certified by subdivision.",
    )


def _is_3d(obj: AnyObject) -> bool:
    return isinstance(obj, (SphericalProduct, Superquadric))


def _solve(obj: AnyObject, args: argparse.Namespace) -> GraspResult:
    if _is_3d(obj) and (args.min_width is not None or args.max_width is not None):
        raise UserError("--min-width and --max-width apply to 2-D objects only (for a 3-D object give the "
                        "gripper's opening as --gripper-width MIN MAX with --finger-radius R)")
    exclude = getattr(args, "exclude", None)
    if exclude and _is_3d(obj):
        raise UserError("--exclude applies to 2-D objects only (parameter intervals of a curve's pieces)")
    return find_grasps(
        obj,
        mu=args.mu,
        kappa=args.kappa,
        threads=args.threads,
        min_width=args.min_width,
        max_width=args.max_width,
        excluded=exclude,
        gamma=getattr(args, "gamma", 0.1),
        method=getattr(args, "method", None) or "auto",
        time_limit=getattr(args, "time_limit", None),
    )


def _load(path: str) -> AnyObject:
    """The object file, or a UserError (exit 2) when it cannot be read: reading is input."""
    try:
        return load(path)
    except FileNotFoundError:
        raise UserError(f"no such file: {path}") from None
    except OSError as e:
        raise UserError(f"cannot read {path}: {e.strerror or e}") from None


def _write(what: str, path: Path, write: Callable[[], Path]) -> Path:
    """Runs ``write`` (a figure writer); an OS error becomes an OutputError (exit 1)."""
    try:
        return write()
    except OSError as e:
        raise OutputError(f"cannot write {what} {path}: {e.strerror or e}") from None


def _need_plotly(args: argparse.Namespace) -> None:
    """With --html, plotly must be there: said before the search, not after it (exit 1)."""
    if args.html is None:
        return
    from .interactive import require_plotly

    try:
        require_plotly()
    except ImportError as e:
        raise OutputError(f"cannot write {args.html}: {e}") from None


def _write_html(args: argparse.Namespace, write: Callable[[], object]) -> None:
    if args.html is not None:
        path = _write("the HTML view", args.html, lambda: Path(str(write())))
        print(f"wrote {path}", file=sys.stderr if args.json else sys.stdout)


def _grasps_input(args: argparse.Namespace) -> tuple[AnyObject, Optional[Pose], Optional[np.ndarray]]:
    """The object, its pose (a fitted or posed object file) and the data (meshes and clouds)."""
    path = Path(args.object)
    if path.suffix.lower() not in MESH_SUFFIXES + POINT_SUFFIXES:  # an object file (or not a file)
        if args.model is not None:
            raise UserError("--model applies to a mesh or point cloud, not to an object file")
        obj = _load(args.object)
        try:
            pose = load_pose(path)
        except AntipodalError as e:
            raise UserError(str(e)) from None
        return obj, pose, None
    pts, _ = _read_fit_input(path, 1.0, args.points)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", FitWarning)
        fit = _fit(pts, args)
    out = sys.stderr if args.json else sys.stdout
    print(_fit_note(fit, path.name, len(pts)), file=out)
    for w in fit.warnings:
        print(f"warning: {w}", file=out)
    obj = fit.object
    if isinstance(obj, BSplineCurve):
        # a rigid motion of the control points moves the curve exactly
        return BSplineCurve(fit.pose.apply(obj.control_points), closed=True), None, pts
    return obj, fit.pose, pts


def _cmd_grasps(args: argparse.Namespace) -> int:
    obj, pose, data = _grasps_input(args)
    _need_plotly(args)
    if args.gripper_width is not None or args.finger_radius is not None or args.rank is not None:
        if pose is not None:
            raise UserError("the gripper options work in the object's own frame: run them on an object file without a pose")
        return _run_plan(obj, args)
    t0 = time.perf_counter()
    res = _solve(obj, args)
    elapsed = time.perf_counter() - t0
    if pose is not None:
        res = res.in_frame(pose)
    if args.json:
        doc = res.to_dict()  # its object: the file's, with the intervals of --exclude added
        doc["elapsed_s"] = elapsed
        print(json.dumps(doc, indent=1, allow_nan=False))
    else:
        print(format_table(res, title=str(args.object)))
    if args.plot is not None:
        if isinstance(obj, (SphericalProduct, Superquadric)) and pose is not None:
            from .plotting3d import save_grasps_on_data_figure

            path = _write("the figure", args.plot, lambda: save_grasps_on_data_figure(obj, pose, res, args.plot, data))
        elif isinstance(obj, (SphericalProduct, Superquadric)):
            from .plotting3d import save_surface_figure

            path = _write("the figure", args.plot, lambda: save_surface_figure(obj, res, args.plot))
        else:
            from .plotting import save_object_figure

            path = _write("the figure", args.plot, lambda: save_object_figure(obj, res, args.plot))
        print(f"wrote {path}", file=sys.stderr if args.json else sys.stdout)
    _write_html(args, lambda: res.to_html(args.html, obj=obj))
    return 0


def _run_plan(obj: AnyObject, args: argparse.Namespace) -> int:
    """``antipodal grasps`` with a gripper: the table (or JSON) with per grasp "feasible",
    "clearance" and "margin", and the figure with the fingers drawn."""
    if args.finger_radius is None:
        raise UserError("--gripper-width and --rank need --finger-radius R (the fingertip radius)")
    if args.exclude or getattr(obj, "excluded", None):
        raise UserError("excluded intervals (--exclude, or 'excluded' in the object file) cannot be combined "
                        "with the gripper options yet: grasp planning would ignore them")
    if args.min_width is not None or args.max_width is not None:
        raise UserError("with a gripper, give its opening as --gripper-width MIN MAX, not --min-width/--max-width")
    lo, hi = (0.0, math.inf) if args.gripper_width is None else args.gripper_width
    if hi < lo:
        raise UserError(f"--gripper-width: MAX ({hi}) is below MIN ({lo})")
    if _is_3d(obj) and args.method == "certified":
        raise UserError("--method certified cannot be combined with the gripper options (--finger-radius, "
                        "--gripper-width, --rank): grasp planning on a 3-D object uses the default search (auto: "
                        "the certified mode on superquadrics and spherical products); run without them for "
                        "the proved-complete list")
    r = float(args.finger_radius)
    length = 4.0 * r if args.finger_length is None else float(args.finger_length)
    gripper = Gripper(min_opening=lo, max_opening=hi, radius=r, finger_length=length)
    plan = plan_grasps(obj, mu=args.mu, gripper=gripper, rank=args.rank or "margin", kappa=args.kappa,
                       threads=args.threads, gamma=getattr(args, "gamma", 0.1),
                       time_limit=getattr(args, "time_limit", None))
    if args.json:
        doc = plan.to_dict()
        doc["object"] = to_spec(obj)
        print(json.dumps(doc, indent=1, allow_nan=False))
    else:
        print(format_table(plan.result, title=str(args.object)))
        print("")
        print(format_plan(plan))
    if args.plot is not None:
        path = _write("the figure", args.plot, lambda: save_plan_figure(obj, plan, args.plot))
        print(f"wrote {path}", file=sys.stderr if args.json else sys.stdout)
    _write_html(args, lambda: plan.to_html(args.html, obj=obj))
    return 0


MODELS = ("curve", "superquadric", "spherical-product")


def _read_fit_input(path: Path, pixel_size: float, count: int = 2000) -> tuple[np.ndarray, Optional[np.ndarray]]:
    """(points, mask image or None) from a .npy / .csv point file, a .png mask, or a mesh or
    point cloud (read with trimesh)."""
    suffix = path.suffix.lower()
    if not path.exists():
        raise UserError(f"no such file: {path}")
    if suffix in MESH_SUFFIXES:
        return read_points(path, count=count), None
    if suffix == ".png":
        from . import _optional

        _optional.require("matplotlib", "reading a .png mask")
        import matplotlib.image

        img = np.asarray(matplotlib.image.imread(str(path)), dtype=float)
        if img.ndim == 3:
            img = img[..., :3].mean(axis=2)
        mask = img > 0.5 * float(img.max() if img.size else 1.0)
        return contour_from_mask(mask, pixel_size=pixel_size), mask
    if suffix in POINT_SUFFIXES:
        return read_points(path), None
    raise UserError(f"{path}: expected points ({', '.join(POINT_SUFFIXES)}), a .png mask, or a mesh or cloud "
                    f"({', '.join(MESH_SUFFIXES)})")


def _fit(pts: np.ndarray, args: argparse.Namespace) -> Fit:
    """The fit the arguments ask for; the model follows the data's dimension by default."""
    model = args.model or ("curve" if pts.ndim == 2 and pts.shape[1] == 2 else "superquadric")
    dim = pts.shape[1] if pts.ndim == 2 else 0
    if (model == "curve") != (dim == 2):
        raise UserError(f"--model {model} needs {'2' if model == 'curve' else '3'}-D points, the input has {dim} columns")
    if model == "curve":
        return fit_curve(pts, segments=getattr(args, "segments", None), tol=getattr(args, "tol", None),
                         smooth=getattr(args, "smooth", 0.0))
    if model == "superquadric":
        return fit_superquadric(pts, outlier_ratio=getattr(args, "outlier_ratio", 0.1))
    return fit_spherical_product(pts, m=getattr(args, "m", 6), n=getattr(args, "n", 8), axis=getattr(args, "axis", None))


def _fit_note(fit: Fit, name: str, count: int) -> str:
    return (
        f"fitted to {name} ({count} points): {fit.object!r}, Hausdorff {fit.hausdorff:.6g} "
        f"({100 * fit.hausdorff_relative:.3g} % of the data's size {fit.size:.6g}), RMS {fit.rms:.6g}, "
        f"Chamfer {fit.chamfer:.6g} ({100 * fit.chamfer_relative:.3g} %)"
    )


def _cmd_fit(args: argparse.Namespace) -> int:
    pts, mask = _read_fit_input(args.input, args.pixel_size, args.points)
    if pts.ndim == 2 and pts.shape[1] == 3:
        return _cmd_fit_3d(pts, args)
    if args.model not in (None, "curve"):
        raise UserError(f"--model {args.model} needs 3-D points, {args.input} has 2-D ones")
    t0 = time.perf_counter()
    fit = fit_curve(pts, segments=args.segments, tol=args.tol, smooth=args.smooth)
    elapsed = time.perf_counter() - t0
    # a rigid motion of the control points moves the B-spline exactly: the file is in the data's frame
    obj = fit.object
    assert isinstance(obj, BSplineCurve)
    world = BSplineCurve(fit.pose.apply(obj.control_points), closed=True)
    note = (
        f"fitted to {args.input.name} ({len(pts)} points): {fit.segments} segments, Hausdorff {fit.hausdorff:.6g} "
        f"({100 * fit.hausdorff_relative:.3g} % of the data's size {fit.size:.6g}), RMS {fit.rms:.6g}, "
        f"Chamfer {fit.chamfer:.6g}"
    )
    save(world, args.out, description=note)
    print(f"{note}; {elapsed * 1e3:.1f} ms")
    print(f"wrote {args.out}")
    if args.plot is not None:
        from .plotting import save_fit_figure

        print(f"wrote {save_fit_figure(fit, pts, args.plot, image=mask, pixel_size=args.pixel_size)}")
    if args.export is not None:
        m = to_mesh(world)
        print(f"wrote {m.save(args.export)} (a polygon within {m.error_bound:.3g} of the curve)")
    return 0


def _cmd_fit_3d(pts: np.ndarray, args: argparse.Namespace) -> int:
    if args.model == "curve":
        raise UserError(f"--model curve needs 2-D points, {args.input} has 3-D ones")
    t0 = time.perf_counter()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", FitWarning)  # printed below
        fit = _fit(pts, args)
    elapsed = time.perf_counter() - t0
    note = _fit_note(fit, args.input.name, len(pts))
    save(fit.object, args.out, description=note, pose=fit.pose)
    print(f"{note}; {elapsed * 1e3:.1f} ms")
    for w in fit.warnings:
        print(f"warning: {w}")
    if args.tol is not None and fit.hausdorff > args.tol:
        print(f"warning: the Hausdorff error {fit.hausdorff:.6g} exceeds --tol {args.tol:.6g}")
    print(f"wrote {args.out} (the object in its own frame, with the pose onto the data)")
    if args.plot is not None:
        from .plotting3d import save_fit_figure_3d

        print(f"wrote {_write('the figure', args.plot, lambda: save_fit_figure_3d(fit, pts, args.plot))}")
    if args.export is not None:
        surf = cast(Union[SphericalProduct, Superquadric], fit.object)
        m = to_mesh(surf, tol=None if args.tol is None else 0.1 * args.tol, pose=fit.pose)
        path = _write("the mesh", args.export, lambda: m.save(args.export))
        print(f"wrote {path} ({len(m.vertices)} vertices, within {m.error_bound:.3g} of the fitted surface)")
    return 0


def _cmd_example(args: argparse.Namespace) -> int:
    path = example_path()
    obj = cast(BSplineCurve, load(path))  # the built-in object is one closed curve
    res = _solve(obj, args)
    print(format_table(res, title="The paper's Example 1 (Chen & Burdick 1993, Table I), every critical point"))
    from .plotting import write_figures

    print("")
    for fig in _write_figures(lambda: write_figures(obj, res, args.out), args.out):
        print(f"wrote {fig}")
    return 0


def _write_figures(write: Callable[[], list[Path]], out: Path) -> list[Path]:
    try:
        return write()
    except OSError as e:
        raise OutputError(f"cannot write the figures to {out}: {e.strerror or e}") from None


def _cmd_batch(args: argparse.Namespace) -> int:
    from .batch import find_grasps_many, object_files, write_grasp_table

    files = object_files(args.inputs)
    if not files:
        raise UserError(f"no object files in {' '.join(args.inputs)}")
    client = None
    if args.scheduler is not None:
        try:
            from dask.distributed import Client
        except ImportError:
            raise UserError("--scheduler needs dask.distributed: pip install 'dask[distributed]'") from None
        client = Client(args.scheduler)
    t0 = time.perf_counter()
    try:
        results = find_grasps_many(
            files,
            client=client,
            progress=args.progress,
            mu=args.mu,
            kappa=args.kappa,
            threads=args.threads,
            gamma=args.gamma,
            method=args.method,
        )
    finally:
        if client is not None:
            client.close()
    try:
        rows = write_grasp_table(results, args.out, ids=[str(f) for f in files])
    except OSError as e:
        raise OutputError(f"cannot write the grasp table {args.out}: {e.strerror or e}") from None
    failed = [(f, r) for f, r in zip(files, results) if isinstance(r, BaseException)]
    for f, r in failed:
        print(f"antipodal: {f}: {' '.join(str(r).split())}", file=sys.stderr)
    certified = sum(1 for r in results if isinstance(r, GraspResult) and r.certified)
    print(
        f"{len(files)} objects ({certified} certified, {len(failed)} invalid) in "
        f"{time.perf_counter() - t0:.2f} s; wrote {rows} rows to {args.out}"
    )
    return 0


def _cmd_tactile(args: argparse.Namespace) -> int:
    tactile = _tactile_cli()
    if tactile is None:
        raise UserError("the tactile demo is not available in this build (module antipodal.tactile_cli is missing)")
    return int(tactile.run(args) or 0)


def main(argv: Optional[Sequence[str]] = None) -> int:
    """Runs the tool; returns the exit code (0 success, 2 bad input, 1 internal or output failure)."""
    commands = {
        "grasps": _cmd_grasps,
        "fit": _cmd_fit,
        "example": _cmd_example,
        "batch": _cmd_batch,
        "tactile-demo": _cmd_tactile,
    }
    try:
        args = build_parser().parse_args(argv)  # --help and usage errors exit here (0 or 2)
        _log.enable(getattr(args, "verbose", 0))
        code = commands.get(args.command, _cmd_tactile)(args)
        sys.stdout.flush()  # a closed pipe shows here, not at interpreter exit
        return code
    except BrokenPipeError:
        _detach_stdout()
        return EXIT_OK
    except (UserError, ValueError) as e:
        # ValueError covers AntipodalError, FormatError and json errors: all are input problems
        return _fail(str(e) or type(e).__name__, EXIT_USAGE)
    except (OutputError, MissingDependencyError) as e:
        return _fail(str(e), EXIT_FAILURE)
    except SolverError as e:
        return _fail(f"solver failure (the input was valid): {e}", EXIT_FAILURE)
    except KeyboardInterrupt:
        return _fail("interrupted", EXIT_INTERRUPTED)
    except Exception as e:  # noqa: BLE001 - anything else is a bug or a system failure: exit 1, one line
        return _fail(f"internal error: {type(e).__name__}: {e}", EXIT_FAILURE)


def _detach_stdout() -> None:
    """Points stdout at /dev/null, so that flushing it at exit does not fail again."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        os.close(devnull)
    except (OSError, ValueError, AttributeError):
        pass


def _fail(message: str, code: int) -> int:
    try:
        print(f"antipodal: error: {' '.join(message.split())}", file=sys.stderr)
    except OSError:
        pass
    return code
