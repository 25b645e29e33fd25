"""Every public callable of the package has a numpy-style docstring: a ``Parameters`` section
when it takes arguments and a ``Returns`` section when it returns something, so that
``help(ap.find_grasps)`` reads like a manual page.

The walk covers ``antipodal.__all__`` and the ``__all__`` of the public modules, and for each
class defined in Python its public methods (properties are attributes: a one-line docstring is
enough). A dataclass documents its fields under ``Attributes`` (its constructor's arguments);
an exception and a class the native module defines need a docstring only.
"""

from __future__ import annotations

import dataclasses
import importlib
import inspect
import pydoc
import re
from collections.abc import Callable, Iterator
from typing import Any

import pytest

import antipodal as ap

MODULES = [
    "antipodal",
    "antipodal.batch",
    "antipodal.feasibility",
    "antipodal.fit",
    "antipodal.formats",
    "antipodal.plotting",
    "antipodal.plotting3d",
    "antipodal.pose",
    "antipodal.results",
    "antipodal.solve",
    "antipodal.surfaces",
    "antipodal.tactile",
]


def _section(doc: str, name: str) -> bool:
    return re.search(rf"^\s*{name}\n\s*-{{{len(name)}}}\s*$", doc, re.MULTILINE) is not None


def _public() -> Iterator[tuple[str, Any]]:
    seen: set[int] = set()
    for mod_name in MODULES:
        mod = importlib.import_module(mod_name)
        for name in mod.__all__:
            obj = getattr(mod, name)
            if id(obj) in seen or not callable(obj) or getattr(obj, "__origin__", None) is not None:
                continue  # already walked, a constant, or a typing alias
            seen.add(id(obj))
            yield f"{mod_name}.{name}", obj
            if inspect.isclass(obj) and obj.__module__.startswith("antipodal") and not obj.__module__.endswith("_native"):
                for attr, member in vars(obj).items():
                    if attr.startswith("_") or isinstance(member, property):
                        continue
                    func = member.__func__ if isinstance(member, (classmethod, staticmethod)) else member
                    if inspect.isfunction(func):
                        yield f"{mod_name}.{name}.{attr}", func


def _takes_arguments(f: Callable[..., Any]) -> bool:
    try:
        params = list(inspect.signature(f).parameters.values())
    except (TypeError, ValueError):
        return False
    return any(p.name not in ("self", "cls") for p in params)


def _returns_something(f: Callable[..., Any]) -> bool:
    try:
        ann = inspect.signature(f).return_annotation
    except (TypeError, ValueError):
        return True
    return ann not in (None, "None")  # no annotation: assume it returns something


PUBLIC = list(_public())


def test_the_walk_covers_the_public_api() -> None:
    names = {n for n, _ in PUBLIC}
    for expected in ("antipodal.find_grasps", "antipodal.BSplineCurve.evaluate", "antipodal.GraspResult.to_json",
                     "antipodal.tactile.monte_carlo", "antipodal.plotting.write_figures", "antipodal.Pose.apply"):
        assert expected in names
    assert len(PUBLIC) > 100


@pytest.mark.parametrize("name,obj", PUBLIC, ids=[n for n, _ in PUBLIC])
def test_public_callable_has_numpy_sections(name: str, obj: Any) -> None:
    doc = inspect.getdoc(obj) or ""
    assert doc.strip(), f"{name} has no docstring"
    if inspect.isclass(obj):
        native = obj.__module__.endswith("_native") or not obj.__module__.startswith("antipodal")
        if native or issubclass(obj, BaseException):
            return
        if dataclasses.is_dataclass(obj):
            assert _section(doc, "Attributes") or _section(doc, "Parameters"), (
                f"{name}: a dataclass documents its fields under Attributes (or Parameters)"
            )
            return
        if _takes_arguments(obj):
            assert _section(doc, "Parameters"), f"{name}: no Parameters section for its constructor"
        return
    if _takes_arguments(obj):
        assert _section(doc, "Parameters"), f"{name}: takes arguments but has no Parameters section"
    if _returns_something(obj):
        assert _section(doc, "Returns") or _section(doc, "Yields"), f"{name}: returns a value but has no Returns section"


def test_a_missing_section_is_caught() -> None:
    """The check itself fails on a docstring without the sections (it is not vacuous)."""

    def prose(x: int) -> int:
        """Adds one."""
        return x + 1

    with pytest.raises(AssertionError, match="Parameters"):
        test_public_callable_has_numpy_sections("prose", prose)


def test_help_of_find_grasps_reads_like_a_manual_page() -> None:
    text = pydoc.render_doc(ap.find_grasps, renderer=pydoc.plaintext)
    for heading in ("Parameters", "Returns", "Raises", "Examples"):
        assert heading in text
    for arg in ("mu", "kappa", "threads", "excluded", "method", "seed", "max_boxes", "starts_per_pair"):
        assert re.search(rf"^\s*{arg}\b.*:", text, re.MULTILINE), arg
    # the wrapper that checks the call keeps the real signature
    assert "starts_per_pair" in str(inspect.signature(ap.find_grasps))


@pytest.mark.parametrize("module", ["antipodal.solve", "antipodal._curve", "antipodal.surfaces", "antipodal.formats"])
def test_docstring_examples_run(module: str) -> None:
    import doctest

    mod = importlib.import_module(module)
    failures, tried = doctest.testmod(mod, optionflags=doctest.NORMALIZE_WHITESPACE)
    assert tried > 0 and failures == 0
