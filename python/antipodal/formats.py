"""The object file format (JSON): parse, validate, load and save.

One object per file, a JSON object whose ``type`` names its kind:

``{"type": "bspline_curve", "closed": true, "control_points": [[x, y], ...]}``
    a closed (or open) uniform cubic B-spline curve in the plane;
``{"type": "bspline_pieces", "pieces": [{"control_points": [[x, y], ...], "excluded": [[lo, hi], ...]}, ...]}``
    a planar object seen as several open B-spline pieces (occluded parts left out); each piece
    may list ``excluded`` parameter intervals ``[u_lo, u_hi]`` (0 <= u_lo < u_hi <= m, the
    piece's m segments) where no finger may touch, and :func:`load` returns the pieces as a
    :class:`Pieces` list that carries them into :func:`antipodal.find_grasps`;
``{"type": "spherical_product", "profile": [[r, z], ...], "section": [[x, y], ...]}``
``{"type": "superquadric", "radii": [a, b, c], "exponents": [e1, e2]}``
    3-D objects (:class:`antipodal.SphericalProduct`, :class:`antipodal.Superquadric`).

Every object may also carry the informational fields ``description`` (a string) and
``paper_table_1`` (any JSON value), and ``pose``,
``{"rotation": [[...], ...], "translation": [...]}``: where the object's own frame sits in the
data's frame (a fitted surface; :func:`load_pose` reads it, and ``antipodal grasps`` reports
the grasps in that frame). Any other field, and any other type, is an error naming it.
"""

from __future__ import annotations

import json
import math
import operator
import os
import reprlib
from collections.abc import Iterable, Mapping, Sequence
from typing import TYPE_CHECKING, Any, Union

import numpy as np

from ._curve import BSplineCurve
from .errors import AntipodalError, ArgumentTypeError, FormatError, ObjectFileError, ObjectFileNotFoundError

if TYPE_CHECKING:
    from .surfaces import Surface3D

__all__ = [
    "FormatError",
    "Pieces",
    "Object2D",
    "AnyObject",
    "KNOWN_TYPES",
    "parse",
    "loads",
    "load",
    "to_spec",
    "dumps",
    "load_pose",
    "pose_of",
    "save",
]

#: An excluded interval: (piece, u_lo, u_hi), no finger in u_lo <= u <= u_hi on that piece.
Interval = tuple[int, float, float]


class Pieces(list[BSplineCurve]):
    """The open pieces of an occluded object, with the parameter intervals no finger may touch.

    A ``list`` of open :class:`BSplineCurve` (usable wherever a list of pieces is), which
    :func:`load` returns for a ``bspline_pieces`` file; :func:`antipodal.find_grasps` adds its
    ``excluded`` intervals to the ones it is given, and :func:`save` writes them back per piece.

    Parameters
    ----------
    pieces : iterable of BSplineCurve
        The open pieces.
    excluded : iterable of (int, float, float), optional
        (piece, u_lo, u_hi) intervals, 0 <= u_lo < u_hi <= the piece's number of segments.

    Raises
    ------
    AntipodalError
        When an interval names a piece that does not exist or lies outside its piece's domain.
    """

    excluded: list[Interval]

    def __init__(self, pieces: Iterable[BSplineCurve] = (), excluded: Iterable[Sequence[Any]] = ()) -> None:
        super().__init__(pieces)
        self.excluded = [_interval(iv, self, f"excluded[{k}]") for k, iv in enumerate(excluded)]

    def __repr__(self) -> str:
        return f"Pieces({list.__repr__(self)}, excluded={self.excluded!r})"


def _interval(item: Any, pieces: Sequence[BSplineCurve], where: str) -> Interval:
    """`item` as a checked (piece, u_lo, u_hi) of `pieces`, or an AntipodalError naming `where`."""
    try:
        piece, lo, hi = item
        piece_i = operator.index(piece)
        lo_f, hi_f = float(lo), float(hi)
    except (TypeError, ValueError, OverflowError):
        raise AntipodalError(f"{where} must be (piece, u_lo, u_hi), got {item!r}") from None
    if not 0 <= piece_i < len(pieces):
        raise AntipodalError(f"{where}: piece {piece_i} does not exist ({len(pieces)} pieces)")
    a, b = pieces[piece_i].domain
    if not (math.isfinite(lo_f) and math.isfinite(hi_f)) or not (a <= lo_f < hi_f <= b):
        raise AntipodalError(f"{where}: need {a:g} <= u_lo < u_hi <= {b:g}, got ({lo_f}, {hi_f})")
    return (piece_i, lo_f, hi_f)


#: A planar object: one curve, or the open pieces of an occluded object.
Object2D = Union[BSplineCurve, list[BSplineCurve]]
#: What :func:`load` returns: a planar object, or a 3-D one (SphericalProduct, Superquadric).
AnyObject = Union[Object2D, "Surface3D"]

PathLike = Union[str, "os.PathLike[str]"]

_INFO_FIELDS = frozenset({"description", "paper_table_1", "pose"})
_FIELDS: dict[str, tuple[frozenset[str], frozenset[str]]] = {
    # type: (required fields, optional fields), besides "type" and the informational ones
    "bspline_curve": (frozenset({"control_points"}), frozenset({"closed"})),
    "bspline_pieces": (frozenset({"pieces"}), frozenset()),
    "spherical_product": (frozenset({"profile", "section"}), frozenset()),
    "superquadric": (frozenset({"radii", "exponents"}), frozenset()),
}
_PIECE_FIELDS = frozenset({"control_points", "closed", "description", "excluded"})

KNOWN_TYPES: tuple[str, ...] = tuple(_FIELDS)



def _short(value: Any) -> str:
    """A bounded repr for an error message: nesting and length are cut (a document nested 1 000
    deep, or a huge integer, must not turn into a RecursionError or a megabyte message)."""
    return _REPR.repr(value)


_REPR = reprlib.Repr()
_REPR.maxlevel, _REPR.maxlist, _REPR.maxdict, _REPR.maxstring, _REPR.maxother = 3, 6, 6, 40, 40
_REPR.maxlong = 40

def _check_fields(spec: Mapping[str, Any], required: frozenset[str], optional: frozenset[str], where: str) -> None:
    for key in spec:
        if not isinstance(key, str) or key not in required | optional:
            known = ", ".join(sorted(required | optional))
            raise FormatError(f"{where}unknown field {_short(key)} (known fields: {known})")
    missing = sorted(required - set(spec))
    if missing:
        raise FormatError(f"{where}missing field {_short(missing[0])}")


def _float(c: Any) -> float:
    """A JSON number as a float; an integer too large for a float becomes inf (then rejected as
    non-finite by the caller) instead of raising OverflowError."""
    try:
        return float(c)
    except OverflowError:
        return math.inf if c > 0 else -math.inf


def _points(value: Any, field: str, width: int, where: str) -> np.ndarray:
    """A list of `width`-vectors of finite numbers, as a float array."""
    if not isinstance(value, Sequence) or isinstance(value, (str, bytes)):
        raise FormatError(f"{where}field {field!r} must be a list of [{', '.join('xyz'[:width])}] points")
    rows = []
    for k, row in enumerate(value):
        ok = (
            isinstance(row, Sequence)
            and not isinstance(row, (str, bytes))
            and len(row) == width
            and all(isinstance(c, (int, float)) and not isinstance(c, bool) for c in row)
        )
        if not ok:
            raise FormatError(f"{where}field {field!r}: point {k} must be a list of {width} numbers, got {_short(row)}")
        coords = [_float(c) for c in row]
        if not all(math.isfinite(c) for c in coords):
            raise FormatError(f"{where}field {field!r}: point {k} has a non-finite coordinate (or one too large for a float): {_short(row)}")
        rows.append(coords)
    return np.asarray(rows, dtype=np.float64).reshape(len(rows), width)


def _numbers(value: Any, field: str, count: int, where: str) -> list[float]:
    ok = (
        isinstance(value, Sequence)
        and not isinstance(value, (str, bytes))
        and len(value) == count
        and all(isinstance(c, (int, float)) and not isinstance(c, bool) for c in value)
    )
    if not ok:
        raise FormatError(f"{where}field {field!r} must be a list of {count} numbers, got {_short(value)}")
    out = [_float(c) for c in value]
    if not all(math.isfinite(c) and c > 0 for c in out):
        raise FormatError(f"{where}field {field!r} must hold finite positive numbers, got {_short(out)}")
    return out


def _closed(spec: Mapping[str, Any], default: bool, where: str) -> bool:
    closed = spec.get("closed", default)
    if not isinstance(closed, bool):
        raise FormatError(f"{where}field 'closed' must be true or false, got {_short(closed)}")
    return closed


def _piece_intervals(value: Any, curve: BSplineCurve, where: str) -> list[tuple[float, float]]:
    """A piece's ``excluded`` field: a list of [u_lo, u_hi] inside the piece's domain."""
    if not isinstance(value, Sequence) or isinstance(value, (str, bytes)):
        raise FormatError(f"{where}field 'excluded' must be a list of [u_lo, u_hi] intervals, got {value!r}")
    a, b = curve.domain
    out = []
    for k, row in enumerate(value):
        ok = (
            isinstance(row, Sequence)
            and not isinstance(row, (str, bytes))
            and len(row) == 2
            and all(isinstance(c, (int, float)) and not isinstance(c, bool) for c in row)
        )
        if not ok:
            raise FormatError(f"{where}field 'excluded': interval {k} must be [u_lo, u_hi], got {row!r}")
        lo, hi = _float(row[0]), _float(row[1])
        if not (math.isfinite(lo) and math.isfinite(hi) and a <= lo < hi <= b):
            raise FormatError(
                f"{where}field 'excluded': interval {k} must have {a:g} <= u_lo < u_hi <= {b:g} "
                f"(the piece's parameter range), got {row!r}"
            )
        out.append((lo, hi))
    return out


def parse(spec: Any, source: str = "") -> AnyObject:
    """Validates an object description (a decoded JSON value) and builds the object.

    Parameters
    ----------
    spec : dict
        The description, in the file format (docs/object-format.md).
    source : str, optional
        A file name that prefixes error messages.

    Returns
    -------
    BSplineCurve, Pieces, SphericalProduct or Superquadric
        ``bspline_pieces`` gives a :class:`Pieces` (a list of open curves with the excluded
        intervals of the file).

    Raises
    ------
    FormatError
        For a description that breaks the format (an unknown field or type, a missing field,
        a bad value), naming the field.
    AntipodalError
        For a valid description of an invalid object (self-intersecting, irregular, ...).

    Examples
    --------
    >>> import antipodal as ap
    >>> ap.parse({"type": "superquadric", "radii": [3, 2, 1], "exponents": [1, 1]})
    Superquadric(radii=(3.0, 2.0, 1.0), exponents=(1.0, 1.0))
    """
    where = f"{source}: " if source else ""
    if not isinstance(spec, Mapping):
        raise FormatError(f"{where}an object must be a JSON object, got {type(spec).__name__}")
    kind = spec.get("type")
    if kind is None:
        raise FormatError(f"{where}missing field 'type' (one of: {', '.join(KNOWN_TYPES)})")
    if not isinstance(kind, str) or kind not in _FIELDS:
        raise FormatError(f"{where}unknown type {_short(kind)} in field 'type' (one of: {', '.join(KNOWN_TYPES)})")
    required, optional = _FIELDS[kind]
    _check_fields(spec, required, optional | _INFO_FIELDS | {"type"}, where)
    if "description" in spec and not isinstance(spec["description"], str):
        raise FormatError(f"{where}field 'description' must be a string")
    pose_of(spec, source)  # validated here, read by load_pose

    if kind == "bspline_curve":
        points = _points(spec["control_points"], "control_points", 2, where)
        return BSplineCurve(points, closed=_closed(spec, True, where))
    if kind == "bspline_pieces":
        pieces = spec["pieces"]
        if not isinstance(pieces, Sequence) or isinstance(pieces, (str, bytes)) or not pieces:
            raise FormatError(f"{where}field 'pieces' must be a non-empty list of pieces")
        curves = Pieces()
        for k, piece in enumerate(pieces):
            at = f"{where}pieces[{k}]: "
            if not isinstance(piece, Mapping):
                raise FormatError(f"{at}a piece must be a JSON object")
            _check_fields(piece, frozenset({"control_points"}), _PIECE_FIELDS - {"control_points"}, at)
            if _closed(piece, False, at):
                raise FormatError(f"{at}field 'closed': pieces are open curves")
            curve = BSplineCurve(_points(piece["control_points"], "control_points", 2, at), closed=False)
            curves.append(curve)
            curves.excluded.extend((k, lo, hi) for lo, hi in _piece_intervals(piece.get("excluded", []), curve, at))
        return curves
    from .surfaces import SphericalProduct, Superquadric

    if kind == "spherical_product":
        return SphericalProduct(_points(spec["profile"], "profile", 2, where), _points(spec["section"], "section", 2, where))
    radii = _numbers(spec["radii"], "radii", 3, where)
    exponents = _numbers(spec["exponents"], "exponents", 2, where)
    return Superquadric(radii=radii, exponents=exponents)


def loads(text: str, source: str = "") -> AnyObject:
    """Parses an object from a JSON string.

    Parameters
    ----------
    text : str
        The JSON document.
    source : str, optional
        A file name that prefixes error messages.

    Returns
    -------
    BSplineCurve, Pieces, SphericalProduct or Superquadric

    Raises
    ------
    FormatError
        For text that is not JSON or breaks the format.
    AntipodalError
        For a valid description of an invalid object.
    """
    where = f"{source}: " if source else ""
    try:
        spec = json.loads(text)
    except json.JSONDecodeError as e:
        raise FormatError(f"{where}not valid JSON: {e.msg} at line {e.lineno}, column {e.colno}") from None
    except RecursionError:
        raise FormatError(f"{where}the JSON document is nested too deeply") from None
    except ValueError as e:  # e.g. an integer literal longer than Python's digit limit
        raise FormatError(f"{where}not valid JSON: {e}") from None
    return parse(spec, source)


def load(path: PathLike) -> AnyObject:
    """Loads an object file.

    Parameters
    ----------
    path : str or path
        A JSON object file (docs/object-format.md).

    Returns
    -------
    BSplineCurve, Pieces, SphericalProduct or Superquadric
        A ``bspline_pieces`` file gives a :class:`Pieces`, whose ``excluded`` intervals
        :func:`antipodal.find_grasps` applies.

    Raises
    ------
    ObjectFileNotFoundError
        (a ``FileNotFoundError``) For a missing file.
    ObjectFileError
        (an ``OSError``) For one that cannot be read.
    FormatError
        For one that breaks the format.
    AntipodalError
        For a valid description of an invalid object. All four are :class:`AntipodalError`.
    """
    name = os.fspath(path)
    try:
        with open(name, encoding="utf-8") as f:
            text = f.read()
    except UnicodeDecodeError as e:
        raise FormatError(f"{name}: not a UTF-8 text file ({e.reason})") from None
    except FileNotFoundError as e:
        raise ObjectFileNotFoundError(e.errno, "no such object file", name) from None
    except OSError as e:
        raise ObjectFileError(e.errno, e.strerror or str(e), name) from None
    return loads(text, name)


def to_spec(obj: AnyObject, description: str | None = None) -> dict[str, Any]:
    """The JSON-ready description of an object (the file format).

    Parameters
    ----------
    obj : BSplineCurve, list of BSplineCurve, SphericalProduct or Superquadric
        The object (a :class:`Pieces` also writes its excluded intervals, per piece).
    description : str, optional
        Stored in the ``description`` field.

    Returns
    -------
    dict

    Raises
    ------
    AntipodalError
        For a list with a closed curve.
    ArgumentTypeError
        For anything else than an object.
    """
    spec: dict[str, Any]
    if isinstance(obj, BSplineCurve):
        spec = {"type": "bspline_curve", "closed": obj.closed, "control_points": obj.control_points.tolist()}
    elif isinstance(obj, Sequence) and obj and all(isinstance(p, BSplineCurve) for p in obj):
        if any(p.closed for p in obj):
            raise AntipodalError("bspline_pieces: every piece must be an open curve (closed=False)")
        spec = {"type": "bspline_pieces", "pieces": [{"control_points": p.control_points.tolist()} for p in obj]}
        for piece, lo, hi in getattr(obj, "excluded", []):
            spec["pieces"][piece].setdefault("excluded", []).append([lo, hi])
    else:
        from .surfaces import SphericalProduct, Superquadric, surface_spec

        if isinstance(obj, (SphericalProduct, Superquadric)):
            return surface_spec(obj, description)
        raise ArgumentTypeError(f"cannot describe {type(obj).__name__}: expected a BSplineCurve or a list of open ones")
    if description is not None:
        spec["description"] = description
    return spec


def pose_of(spec: Mapping[str, Any], source: str = "") -> Any:
    """The :class:`~antipodal.Pose` in an object description's ``pose`` field, or None.

    Parameters
    ----------
    spec : Mapping
        An object description (a parsed object file).
    source : str, optional
        Where it came from (a file name), prefixed to error messages.

    Returns
    -------
    Pose or None
        None when ``spec`` has no ``pose`` field.

    Raises
    ------
    FormatError
        A ``pose`` that is not an object with exactly ``rotation`` and ``translation``, or
        whose values do not make a valid :class:`~antipodal.Pose`.
    """
    from .pose import Pose

    if "pose" not in spec:
        return None
    where = f"{source}: " if source else ""
    p = spec["pose"]
    if not isinstance(p, Mapping) or set(p) != {"rotation", "translation"}:
        raise FormatError(f"{where}field 'pose' must be an object with 'rotation' and 'translation'")
    try:
        return Pose(p["rotation"], p["translation"])
    except (TypeError, ValueError, OverflowError) as e:
        raise FormatError(f"{where}field 'pose': {e}") from None


def load_pose(path: PathLike) -> Any:
    """The pose stored in an object file (None when it has none); see the module docs.

    Parameters
    ----------
    path : str or path
        A JSON object file (docs/object-format.md).

    Returns
    -------
    Pose or None
        The file's ``pose`` field, or None when it has none.

    Raises
    ------
    AntipodalError
        The errors of :func:`load` for a bad file, and a :class:`FormatError` for a bad
        ``pose`` field (see :func:`pose_of`).
    """
    name = os.fspath(path)
    load(name)  # the same errors as load for a bad file
    with open(name, encoding="utf-8") as f:
        return pose_of(json.load(f), name)


def dumps(obj: AnyObject, description: str | None = None, pose: Any = None) -> str:
    """The object as a JSON string (the file format).

    Parameters
    ----------
    obj : BSplineCurve, list of BSplineCurve, SphericalProduct or Superquadric
        The object.
    description : str, optional
        Stored in the ``description`` field.
    pose : Pose, optional
        Stored in the ``pose`` field (where the object's frame sits in the data's frame).

    Returns
    -------
    str
    """
    spec = to_spec(obj, description)
    if pose is not None:
        spec["pose"] = pose.to_dict()
    return json.dumps(spec, indent=1)


def save(obj: AnyObject, path: PathLike, description: str | None = None, pose: Any = None) -> None:
    """Writes the object to a file in the format that :func:`load` reads.

    Parameters
    ----------
    obj : BSplineCurve, list of BSplineCurve, SphericalProduct or Superquadric
        The object.
    path : str or path
        The file (overwritten).
    description : str, optional
        Stored in the ``description`` field.
    pose : Pose, optional
        Stored in the ``pose`` field (:func:`load_pose` reads it back).
    """
    text = dumps(obj, description, pose)
    with open(os.fspath(path), "w", encoding="utf-8") as f:
        f.write(text + "\n")
