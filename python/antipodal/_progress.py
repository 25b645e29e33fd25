"""The ``progress=`` and ``time_limit=`` arguments of the long calls.

``progress`` may be ``None``/``False`` (no report), a callable ``progress(done, total)`` called
from the calling thread about every 50 ms while the native work runs (units: segment pairs in
2-D, patch-pair jobs or Newton starts in 3-D, scenarios in the Monte Carlo; ``total`` may grow
when a multistart adds a round), or ``True`` for a text progress bar (tqdm, when it is
installed; otherwise a ``ValueError`` saying so). An exception raised by the callable cancels
the call and propagates, as Ctrl-C does (``KeyboardInterrupt``).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any, Optional, Union

from .errors import AntipodalError, ArgumentTypeError

__all__ = ["Progress", "callback", "time_limit"]

#: What ``progress=`` accepts.
Progress = Union[None, bool, Callable[[int, int], Any]]


class _Bar:
    """A tqdm bar fed with ``(done, total)``; closed when the work is complete."""

    def __init__(self, desc: str) -> None:
        from tqdm.auto import tqdm  # type: ignore[import-untyped]

        self._bar = tqdm(total=0, desc=desc, unit="job", leave=False)

    def __call__(self, done: int, total: int) -> None:
        if self._bar.total != total:
            self._bar.total = total
        self._bar.n = done
        self._bar.refresh()
        if total and done >= total:
            self._bar.close()


def callback(progress: Progress, desc: str) -> Optional[Callable[[int, int], Any]]:
    """The callable the native module calls for ``progress`` (None: no report)."""
    if progress is None or progress is False:
        return None
    if progress is True:
        try:
            return _Bar(desc)
        except ImportError:
            raise AntipodalError("progress=True needs tqdm (pip install tqdm); pass a callable(done, total) instead") from None
    if callable(progress):
        return progress
    raise ArgumentTypeError(f"progress must be None, a bool or a callable(done, total), got {type(progress).__name__}")


def time_limit(value: Any) -> Optional[float]:
    """A time limit in seconds: None, or a finite number > 0 (at most a year)."""
    if value is None:
        return None
    if isinstance(value, (bool, complex)):
        raise AntipodalError(f"time_limit must be a number of seconds, got {value!r}")
    try:
        t = float(value)
    except (TypeError, ValueError, OverflowError):
        raise AntipodalError(f"time_limit must be a number of seconds, got {value!r}") from None
    if not (math.isfinite(t) and 0 < t <= 365 * 24 * 3600):
        raise AntipodalError(f"time_limit must be > 0 s and at most a year, got {value!r}")
    return t
