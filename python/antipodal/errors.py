"""The exceptions antipodal raises: one class for every problem with the input, one for solver
failures.

::

    AntipodalError (a ValueError)                 anything wrong with what the caller passed in
    ├── FormatError                               an object file or description that breaks the format
    ├── ArgumentTypeError (also a TypeError)      an argument of the wrong type (not a curve, not a Gripper, ...)
    └── ObjectFileError (also an OSError)         an object file that cannot be read
        └── ObjectFileNotFoundError (also a FileNotFoundError)
    SolverError (a RuntimeError)                  a solver failed on valid input: not the caller's fault

``except antipodal.AntipodalError`` catches every input problem, whether the Python layer or the
native module found it (non-finite coordinates, too few points, an irregular or self-intersecting
curve, zero area, R-1..R-3 violated, mu or kappa not > 0, bad options). Because each class also
derives from the built-in class it refines, existing ``except ValueError``, ``except TypeError``
and ``except FileNotFoundError`` handlers keep working. A missing object file is both an input
problem and a missing file: :func:`antipodal.load` raises :class:`ObjectFileNotFoundError`.
An unknown or missing keyword argument of a public function is an :class:`ArgumentTypeError`
naming it: a ``TypeError`` as for any Python function, and an :class:`AntipodalError` too.

:class:`SolverError` is deliberately not an :class:`AntipodalError`: the input was valid and a
numerical solver (the conic program of a force-closure certificate) did not reach an answer.
Retrying with other options, or reporting it, is the remedy; correcting the input is not.
"""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager

from ._native import AntipodalError

__all__ = [
    "AntipodalError",
    "ArgumentTypeError",
    "FormatError",
    "ObjectFileError",
    "ObjectFileNotFoundError",
    "SolverError",
    "solver_errors",
]


class FormatError(AntipodalError):
    """An object file or object description that does not follow the format."""


class ArgumentTypeError(TypeError, AntipodalError):
    """An argument of the wrong type, such as a list of points where a curve is expected."""


class ObjectFileError(OSError, AntipodalError):
    """An object file that cannot be read (``errno``, ``strerror`` and ``filename`` as for
    ``OSError``)."""


class ObjectFileNotFoundError(FileNotFoundError, ObjectFileError):
    """An object file that does not exist."""


class SolverError(RuntimeError):
    """A solver failed on valid input (for instance the conic solver of a force-closure
    certificate did not converge). Never raised for bad input."""


#: How the native module words a solver failure (its ``SolverFailed`` error).
_SOLVER_FAILED = "the conic solver failed"


@contextmanager
def solver_errors() -> Iterator[None]:
    """Re-raises a solver failure reported by the native module as :class:`SolverError`; every
    other native error (an :class:`AntipodalError` about the input) passes unchanged."""
    try:
        yield
    except AntipodalError as e:
        if str(e).startswith(_SOLVER_FAILED):
            raise SolverError(str(e)) from e
        raise
