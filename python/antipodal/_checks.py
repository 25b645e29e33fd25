"""Argument checks shared by the public functions.

Each check returns the value in the type the native module takes, or raises a ``ValueError``
(an :class:`antipodal.AntipodalError`) that names the argument. Integers are range-checked here,
before they reach the native module, so that ``2**64`` is an error that says which argument is
too large rather than an ``OverflowError`` from the conversion.
"""

from __future__ import annotations

import functools
import inspect
import math
import operator
import os
from collections.abc import Callable
from typing import Any, Literal, Optional, TypeVar, cast

from .errors import AntipodalError, ArgumentTypeError

__all__ = [
    "MAX_COUNT",
    "MAX_STARTS_PER_PAIR",
    "integer",
    "checked_call",
    "count",
    "finite",
    "max_threads",
    "method",
    "non_negative",
    "positive",
    "seed",
    "threads",
]

#: The largest value accepted for a count (boxes, starts, samples): what fits an unsigned 32-bit
#: integer. The solvers bound their own work below this; the limit only keeps the conversion
#: to the native integer types exact.
MAX_COUNT = 2**32 - 1

#: The most multistart Newton starts per segment or patch pair: far more than any object needs
#: (36 is the default), and few enough that a whole run stays bounded.
MAX_STARTS_PER_PAIR = 100_000

#: The methods of the 3-D solvers (2-D curves are always certified by subdivision); 'auto' picks
#: 'certified' where it is as fast as the multistart (superquadrics), else 'multistart'.
METHODS = ("auto", "multistart", "certified")
#: Their type.
SolverMethod = Literal["auto", "multistart", "certified"]


def max_threads() -> int:
    """The largest thread count accepted: four times the machine's cores (at least 8)."""
    return max(8, 4 * (os.cpu_count() or 1))


def integer(value: Any, name: str, lo: int = 0, hi: int = MAX_COUNT) -> int:
    """`value` as an int in [lo, hi], or a ValueError naming `name`."""
    if isinstance(value, bool):
        raise AntipodalError(f"{name} must be an integer, got {value!r}")
    try:
        v = operator.index(value)
    except TypeError:
        raise AntipodalError(f"{name} must be an integer, got {value!r}") from None
    if not lo <= v <= hi:
        raise AntipodalError(f"{name} must be an integer in [{lo}, {hi}], got {v}")
    return v


def count(value: Optional[int], name: str) -> Optional[int]:
    """A positive count (None stays None)."""
    return None if value is None else integer(value, name, lo=1)


def seed(value: Any, name: str = "seed") -> int:
    """A seed: an integer in [0, 2**64 - 1]."""
    return integer(value, name, lo=0, hi=2**64 - 1)


def threads(value: Optional[int]) -> Optional[int]:
    """A thread count in [1, max_threads()] (None: all cores)."""
    if value is None:
        return None
    hi = max_threads()
    if isinstance(value, bool):
        raise AntipodalError(f"threads must be an integer in [1, {hi}], got {value!r}")
    try:
        t = operator.index(value)
    except TypeError:
        raise AntipodalError(f"threads must be a positive integer, got {value!r}") from None
    if not 1 <= t <= hi:
        raise AntipodalError(f"threads must be an integer in [1, {hi}] (4 x the {os.cpu_count()} cores), got {t}")
    return t


def finite(x: Any, name: str) -> float:
    """`x` as a finite float."""
    if isinstance(x, complex):
        raise AntipodalError(f"{name} must be a real number, got {x!r}")
    try:
        v = float(x)
    except OverflowError:
        raise AntipodalError(f"{name} must be a finite number, got an integer too large for a float") from None
    except (TypeError, ValueError):
        raise AntipodalError(f"{name} must be a number, got {x!r}") from None
    if not math.isfinite(v):
        raise AntipodalError(f"{name} must be finite, got {v}")
    return v


def positive(x: Any, name: str) -> float:
    """`x` as a float, finite and > 0."""
    v = finite(x, name)
    if v <= 0:
        raise AntipodalError(f"{name} must be > 0, got {v}")
    return v


def non_negative(x: Any, name: str) -> float:
    """`x` as a float, finite and >= 0."""
    v = finite(x, name)
    if v < 0:
        raise AntipodalError(f"{name} must be finite and >= 0, got {x!r}")
    return v


def method(value: Any) -> SolverMethod:
    """One of :data:`METHODS`."""
    if not isinstance(value, str) or value not in METHODS:
        raise AntipodalError(f"method must be one of {', '.join(map(repr, METHODS))}, got {value!r}")
    return cast(SolverMethod, value)


F = TypeVar("F", bound=Callable[..., Any])


def checked_call(f: F) -> F:
    """Makes a call with an unknown keyword or a missing argument raise
    :class:`antipodal.ArgumentTypeError` (an :class:`antipodal.AntipodalError`, so a
    ``ValueError``, and also the ``TypeError`` Python raises for such calls) naming the function
    and the argument.
    The signature, name and docstring of `f` are kept (``help()`` shows them)."""
    sig = inspect.signature(f)

    @functools.wraps(f)
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        try:
            sig.bind(*args, **kwargs)
        except TypeError as e:
            raise ArgumentTypeError(f"{f.__name__}(): {e}") from None
        return f(*args, **kwargs)

    return wrapper  # type: ignore[return-value]
