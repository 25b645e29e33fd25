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
numerical solver (the conic program of a force-closure certificate) did not reach an answer,
or the native module hit an internal error (a Rust panic, caught at the boundary: no panic
reaches Python as pyo3's ``PanicException``, which is a ``BaseException``). Retrying with other
options, or reporting it, is the remedy; correcting the input is not. Both classes are defined
by the native module (``antipodal._native``), so they pickle and cross process boundaries
(Dask workers) unchanged.

A search given a ``time_limit`` that runs out is not an error: it returns its incomplete
result (``certified`` False, ``proof['stopped'] == 'time_limit'``). Ctrl-C during a long
native call raises ``KeyboardInterrupt`` once the workers have stopped.
"""

from __future__ import annotations

from ._native import AntipodalError, SolverError

__all__ = [
    "AntipodalError",
    "ArgumentTypeError",
    "FormatError",
    "ObjectFileError",
    "ObjectFileNotFoundError",
    "SolverError",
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
