"""The ``antipodal`` command line tool (also ``python -m antipodal``).

    antipodal grasps OBJECT.json [--mu 0.3] [--kappa 1] [--threads N] [--min-width W]
                     [--max-width W] [--json] [--plot OUT.png]
                     [--gripper-width MIN MAX] [--finger-radius R] [--finger-length L] [--rank KEYS]
    antipodal example [--out DIR]
    antipodal tactile-demo ...

Bad input (a missing or malformed file, an invalid curve, a bad option) exits with code 2 and
one line on stderr, never a traceback.
"""

from __future__ import annotations

import argparse
import importlib
import json
import sys
import time
from collections.abc import Sequence
from pathlib import Path
from types import ModuleType
from typing import NoReturn, Optional, Union, cast

import numpy as np

from . import __version__, example_path, find_grasps, load
from ._curve import BSplineCurve
from .formats import AnyObject, to_spec
from .results import Family3D, GraspResult
from .surfaces import SphericalProduct, Superquadric

__all__ = ["main", "format_table", "build_parser"]

EXIT_USAGE = 2


class UserError(Exception):
    """A problem with the user's input: reported on one line, exit code 2."""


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


def _tactile_cli() -> Optional[ModuleType]:
    try:
        return importlib.import_module("antipodal.tactile_cli")
    except ModuleNotFoundError as e:
        if e.name not in ("antipodal.tactile_cli",):
            raise
        return None


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="antipodal", description="Every antipodal point grasp on a planar B-spline object, certified."
    )
    parser.add_argument("--version", action="version", version=f"antipodal {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    sub.required = True

    g = sub.add_parser("grasps", help="find every antipodal grasp of an object file")
    g.add_argument("object", metavar="OBJECT.json", help="object file (see the README for the format)")
    _solver_options(g)
    g.add_argument("--json", action="store_true", help="print one JSON document instead of the table")
    g.add_argument("--plot", metavar="OUT.png", type=Path, help="also draw the object with its grasps")
    g.add_argument("--gripper-width", nargs=2, type=_nonneg, metavar=("MIN", "MAX"), help="gripper opening range")
    g.add_argument("--finger-radius", type=_positive, metavar="R", help="round fingertip radius (plans the grasps)")
    g.add_argument("--finger-length", type=_nonneg, metavar="L", help="finger body length (default 4 R)")
    g.add_argument("--rank", default=None, metavar="KEYS", help="rank by margin|min_friction|width|energy|stability")

    e = sub.add_parser("example", help="the paper's Example 1: table and figures")
    e.add_argument("--out", metavar="DIR", type=Path, default=Path("antipodal-example"), help="figure directory")
    _solver_options(e)

    tactile = _tactile_cli()
    if tactile is not None:
        tactile.add_parser(sub)
    else:
        sub.add_parser("tactile-demo", help="tactile skin demo (not installed)", add_help=False).add_argument(
            "rest", nargs=argparse.REMAINDER
        )
    return parser


def _solver_options(p: argparse.ArgumentParser) -> None:
    p.add_argument("--mu", type=_positive, default=0.3, help="friction coefficient (default 0.3)")
    p.add_argument("--kappa", type=_positive, default=1.0, help="spring constant of E (default 1)")
    p.add_argument("--threads", type=_threads, default=None, help="worker threads (default: all cores)")
    p.add_argument("--min-width", type=_nonneg, default=None, metavar="W", help="smallest gripper opening")
    p.add_argument("--max-width", type=_nonneg, default=None, metavar="W", help="largest gripper opening")
    p.add_argument("--gamma", type=_nonneg, default=0.1, help="3-D: torsional friction of the soft fingers (default 0.1)")
    p.add_argument(
        "--method",
        choices=("multistart", "certified"),
        default="multistart",
        help="3-D: parallel multistart with the Morse check (default), or certified subdivision "
        "(spherical products: proved complete). 2-D objects are always certified by subdivision.",
    )


def _pt(x: Union[Sequence[float], np.ndarray]) -> str:
    return "(" + ", ".join(f"{v:.3f}" for v in x) + ")"


def _object_line(res: GraspResult) -> str:
    obj = res.object
    if obj["type"] == "spherical_product":
        shape = f"spherical product, m = {len(obj['profile']) - 3}, n = {len(obj['section'])}"
    elif obj["type"] == "superquadric":
        shape = f"superquadric, radii {tuple(obj['radii'])}, exponents {tuple(obj['exponents'])}"
    elif obj["type"] == "bspline_curve":
        n = len(obj["control_points"])
        shape = f"closed B-spline, {n} segments" if obj["closed"] else f"open B-spline, {n - 3} segments"
    else:
        shape = f"{len(obj['pieces'])} open B-spline pieces"
    return f"{shape}; mu = {res.mu:g}, kappa = {res.kappa:g}"


def format_table(res: GraspResult, title: str = "") -> str:
    """The result as a readable table, like the paper's Table I with saddles and the certificate."""
    lines = []
    if title:
        lines.append(title)
    lines.append(_object_line(res))
    three_d = res.object["type"] in ("spherical_product", "superquadric")
    params_head, pw = ("(u1, v1, u2, v2)", 30) if three_d else ("(u1, u2)", 16)
    xw = 24 if three_d else 17
    head = (
        f"{'#':>2}  {'kind':<10} {'grasp':<10} {params_head:<{pw}} {'p(u1)':<{xw}} {'p(u2)':<{xw}} "
        f"{'energy':>8} {'width':>7} {'min mu':>7}  {'FC':<3} note"
    )
    lines += [head, "-" * len(head)]
    gmax, gmin = res.global_max_index, res.global_min_index
    for k, c in enumerate(res.critical_points):
        notes = []
        if k == gmax:
            notes.append("global max")
        if k == gmin:
            notes.append("global min")
        if c.excluded:
            notes.append("excluded")
        if c.subset is not None:
            notes.append(c.subset)
        if c.pieces != (0, 0) or res.object["type"] == "bspline_pieces":
            notes.append(f"pieces {c.pieces[0]},{c.pieces[1]}")
        lines.append(
            f"{k + 1:>2}  {c.kind:<10} {c.grasp or '-':<10} {_pt(c.params):<{pw}} {_pt(c.points[0]):<{xw}} "
            f"{_pt(c.points[1]):<{xw}} {c.energy:>8.4f} {c.width:>7.4f} {c.min_friction:>7.4f}  "
            f"{'yes' if c.force_closure else 'no':<3} {', '.join(notes)}".rstrip()
        )
    if not res.critical_points:
        lines.append("   (no isolated critical point)")
    counts = ", ".join(f"{res.count(k)} {k}" for k in ("min", "saddle", "max", "degenerate") if res.count(k))
    lines.append("")
    # `certified` means proved by subdivision; a multistart is never certified, only consistent
    p = res.proof
    if p.get("method") == "multistart":
        status = (f"NOT certified (multistart, no proof; Morse identity "
                  f"{'consistent' if res.morse_consistent else 'FAILS'})   ")
        boxes = ""
    else:
        status = f"certified: {'yes (proved by subdivision)' if res.certified else 'NO'}   "
        boxes = (f"boxes: {p.get('boxes_examined', 0)} examined, {p.get('unresolved_boxes', 0)} unresolved, "
                 f"{p.get('singular_boxes', 0)} singular   ")
    lines.append(
        status
        + f"Morse sum: {res.morse_sum} ({counts or 'none'})   "
        f"force-closure grasps: {len(res.grasps)}   "
        + boxes
        + f"time: {res.elapsed_s * 1e3:.2f} ms"
    )
    if res.families:
        lines.append(f"families (non-isolated critical sets): {len(res.families)}")
        for k, f in enumerate(res.families):
            if isinstance(f, Family3D):
                lines.append(f"  F{k + 1}: {f.dimension}-dimensional set, {f.count} points, width {f.width_min:.4f}..{f.width_max:.4f}")
                continue
            lines.append(
                f"  F{k + 1}: {f.kind} from {_pt(f.start_params)} to {_pt(f.end_params)}, length {f.length:.4f}, "
                f"width {f.width_min:.4f}..{f.width_max:.4f}, {f.grasp or '-'}, FC {'yes' if f.force_closure else 'no'}"
            )
    else:
        lines.append("families (non-isolated critical sets): none")
    return "\n".join(lines)


def _solve(obj: AnyObject, args: argparse.Namespace) -> GraspResult:
    return find_grasps(
        obj,
        mu=args.mu,
        kappa=args.kappa,
        threads=args.threads,
        min_width=args.min_width,
        max_width=args.max_width,
        gamma=getattr(args, "gamma", 0.1),
        method=getattr(args, "method", "multistart"),
    )


def _cmd_grasps(args: argparse.Namespace) -> int:
    obj = load(args.object)
    if args.gripper_width is not None or args.finger_radius is not None or args.rank is not None:
        from .feasibility import run_plan

        return run_plan(obj, args)
    t0 = time.perf_counter()
    res = _solve(obj, args)
    elapsed = time.perf_counter() - t0
    if args.json:
        doc = res.to_dict()
        doc["object"] = to_spec(obj)
        doc["elapsed_s"] = elapsed
        print(json.dumps(doc, indent=1, allow_nan=False))
    else:
        print(format_table(res, title=str(args.object)))
    if args.plot is not None:
        if isinstance(obj, (SphericalProduct, Superquadric)):
            from .plotting3d import save_surface_figure

            path = save_surface_figure(obj, res, args.plot)
        else:
            from .plotting import save_object_figure

            path = save_object_figure(obj, res, args.plot)
        print(f"wrote {path}", file=sys.stderr if args.json else sys.stdout)
    return 0


def _cmd_example(args: argparse.Namespace) -> int:
    path = example_path()
    obj = cast(BSplineCurve, load(path))  # the built-in object is one closed curve
    res = _solve(obj, args)
    print(format_table(res, title="The paper's Example 1 (Chen & Burdick 1993, Table I), every critical point"))
    from .plotting import write_figures

    print("")
    for fig in write_figures(obj, res, args.out):
        print(f"wrote {fig}")
    return 0


def _cmd_tactile(args: argparse.Namespace) -> int:
    tactile = _tactile_cli()
    if tactile is None:
        raise UserError("the tactile demo is not available in this build (module antipodal.tactile_cli is missing)")
    return int(tactile.run(args) or 0)


def main(argv: Optional[Sequence[str]] = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    commands = {"grasps": _cmd_grasps, "example": _cmd_example, "tactile-demo": _cmd_tactile}
    try:
        return commands.get(args.command, _cmd_tactile)(args)
    except FileNotFoundError as e:
        return _fail(f"no such file: {e.filename}")
    except (OSError, UserError, ValueError) as e:
        # ValueError covers AntipodalError, FormatError and json errors: all are user input problems
        return _fail(str(e) or type(e).__name__)


def _fail(message: str) -> int:
    print(f"antipodal: error: {' '.join(message.split())}", file=sys.stderr)
    return EXIT_USAGE
