"""The object file format (JSON): parse, validate, load and save.

One object per file, a JSON object whose ``type`` names its kind:

``{"type": "bspline_curve", "closed": true, "control_points": [[x, y], ...]}``
    a closed (or open) uniform cubic B-spline curve in the plane;
``{"type": "bspline_pieces", "pieces": [{"control_points": [[x, y], ...]}, ...]}``
    a planar object seen as several open B-spline pieces (occluded parts left out);
``{"type": "spherical_product", "profile": [[r, z], ...], "section": [[x, y], ...]}``
``{"type": "superquadric", "radii": [a, b, c], "exponents": [e1, e2]}``
    3-D objects (:class:`antipodal.SphericalProduct`, :class:`antipodal.Superquadric`).

Every object may also carry the informational fields ``description`` (a string) and
``paper_table_1`` (any JSON value). Any other field, and any other type, is an error naming it.
"""

from __future__ import annotations

import json
import math
import os
from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING, Any, Union

import numpy as np

from ._curve import BSplineCurve
from .errors import AntipodalError, ArgumentTypeError, FormatError, ObjectFileError, ObjectFileNotFoundError

if TYPE_CHECKING:
    from .surfaces import Surface3D

__all__ = [
    "FormatError",
    "Object2D",
    "AnyObject",
    "KNOWN_TYPES",
    "parse",
    "loads",
    "load",
    "to_spec",
    "dumps",
    "save",
]

#: A planar object: one curve, or the open pieces of an occluded object.
Object2D = Union[BSplineCurve, list[BSplineCurve]]
#: What :func:`load` returns: a planar object, or a 3-D one (SphericalProduct, Superquadric).
AnyObject = Union[Object2D, "Surface3D"]

PathLike = Union[str, "os.PathLike[str]"]

_INFO_FIELDS = frozenset({"description", "paper_table_1"})
_FIELDS: dict[str, tuple[frozenset[str], frozenset[str]]] = {
    # type: (required fields, optional fields), besides "type" and the informational ones
    "bspline_curve": (frozenset({"control_points"}), frozenset({"closed"})),
    "bspline_pieces": (frozenset({"pieces"}), frozenset()),
    "spherical_product": (frozenset({"profile", "section"}), frozenset()),
    "superquadric": (frozenset({"radii", "exponents"}), frozenset()),
}
_PIECE_FIELDS = frozenset({"control_points", "closed", "description"})

KNOWN_TYPES: tuple[str, ...] = tuple(_FIELDS)


def _check_fields(spec: Mapping[str, Any], required: frozenset[str], optional: frozenset[str], where: str) -> None:
    for key in spec:
        if not isinstance(key, str) or key not in required | optional:
            known = ", ".join(sorted(required | optional))
            raise FormatError(f"{where}unknown field {key!r} (known fields: {known})")
    missing = sorted(required - set(spec))
    if missing:
        raise FormatError(f"{where}missing field {missing[0]!r}")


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
            raise FormatError(f"{where}field {field!r}: point {k} must be a list of {width} numbers, got {row!r}")
        coords = [_float(c) for c in row]
        if not all(math.isfinite(c) for c in coords):
            raise FormatError(f"{where}field {field!r}: point {k} has a non-finite coordinate (or one too large for a float): {row!r}")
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
        raise FormatError(f"{where}field {field!r} must be a list of {count} numbers, got {value!r}")
    out = [_float(c) for c in value]
    if not all(math.isfinite(c) and c > 0 for c in out):
        raise FormatError(f"{where}field {field!r} must hold finite positive numbers, got {out!r}")
    return out


def _closed(spec: Mapping[str, Any], default: bool, where: str) -> bool:
    closed = spec.get("closed", default)
    if not isinstance(closed, bool):
        raise FormatError(f"{where}field 'closed' must be true or false, got {closed!r}")
    return closed


def parse(spec: Any, source: str = "") -> AnyObject:
    """Validates an object description (a decoded JSON value) and builds the object.

    ``source`` (a file name) prefixes error messages. Raises :class:`FormatError` for a
    description that breaks the format, and :class:`~antipodal.AntipodalError` for a valid
    description of an invalid curve (self-intersecting, irregular, ...).
    """
    where = f"{source}: " if source else ""
    if not isinstance(spec, Mapping):
        raise FormatError(f"{where}an object must be a JSON object, got {type(spec).__name__}")
    kind = spec.get("type")
    if kind is None:
        raise FormatError(f"{where}missing field 'type' (one of: {', '.join(KNOWN_TYPES)})")
    if not isinstance(kind, str) or kind not in _FIELDS:
        raise FormatError(f"{where}unknown type {kind!r} in field 'type' (one of: {', '.join(KNOWN_TYPES)})")
    required, optional = _FIELDS[kind]
    _check_fields(spec, required, optional | _INFO_FIELDS | {"type"}, where)
    if "description" in spec and not isinstance(spec["description"], str):
        raise FormatError(f"{where}field 'description' must be a string")

    if kind == "bspline_curve":
        points = _points(spec["control_points"], "control_points", 2, where)
        return BSplineCurve(points, closed=_closed(spec, True, where))
    if kind == "bspline_pieces":
        pieces = spec["pieces"]
        if not isinstance(pieces, Sequence) or isinstance(pieces, (str, bytes)) or not pieces:
            raise FormatError(f"{where}field 'pieces' must be a non-empty list of pieces")
        curves = []
        for k, piece in enumerate(pieces):
            at = f"{where}pieces[{k}]: "
            if not isinstance(piece, Mapping):
                raise FormatError(f"{at}a piece must be a JSON object")
            _check_fields(piece, frozenset({"control_points"}), _PIECE_FIELDS - {"control_points"}, at)
            if _closed(piece, False, at):
                raise FormatError(f"{at}field 'closed': pieces are open curves")
            curves.append(BSplineCurve(_points(piece["control_points"], "control_points", 2, at), closed=False))
        return curves
    from .surfaces import SphericalProduct, Superquadric

    if kind == "spherical_product":
        return SphericalProduct(_points(spec["profile"], "profile", 2, where), _points(spec["section"], "section", 2, where))
    radii = _numbers(spec["radii"], "radii", 3, where)
    exponents = _numbers(spec["exponents"], "exponents", 2, where)
    return Superquadric(radii=radii, exponents=exponents)


def loads(text: str, source: str = "") -> AnyObject:
    """Parses an object from a JSON string."""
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

    Raises :class:`~antipodal.errors.ObjectFileNotFoundError` (a ``FileNotFoundError``) for a
    missing file, :class:`~antipodal.errors.ObjectFileError` (an ``OSError``) for one that cannot be
    read, :class:`FormatError` for one that breaks the format, and
    :class:`~antipodal.AntipodalError` for a valid description of an invalid object; all of them
    are :class:`~antipodal.AntipodalError`.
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
    """The JSON-ready description of a curve, of a list of open pieces, or of a 3-D object."""
    spec: dict[str, Any]
    if isinstance(obj, BSplineCurve):
        spec = {"type": "bspline_curve", "closed": obj.closed, "control_points": obj.control_points.tolist()}
    elif isinstance(obj, Sequence) and obj and all(isinstance(p, BSplineCurve) for p in obj):
        if any(p.closed for p in obj):
            raise AntipodalError("bspline_pieces: every piece must be an open curve (closed=False)")
        spec = {"type": "bspline_pieces", "pieces": [{"control_points": p.control_points.tolist()} for p in obj]}
    else:
        from .surfaces import SphericalProduct, Superquadric, surface_spec

        if isinstance(obj, (SphericalProduct, Superquadric)):
            return surface_spec(obj, description)
        raise ArgumentTypeError(f"cannot describe {type(obj).__name__}: expected a BSplineCurve or a list of open ones")
    if description is not None:
        spec["description"] = description
    return spec


def dumps(obj: AnyObject, description: str | None = None) -> str:
    """The object as a JSON string (the file format)."""
    return json.dumps(to_spec(obj, description), indent=1)


def save(obj: AnyObject, path: PathLike, description: str | None = None) -> None:
    """Writes the object to a file in the format that :func:`load` reads."""
    text = dumps(obj, description)
    with open(os.fspath(path), "w", encoding="utf-8") as f:
        f.write(text + "\n")
