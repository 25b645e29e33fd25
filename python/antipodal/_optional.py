"""Optional dependencies: imported when a feature needs them, with an error that says how to
install them when they are missing.

matplotlib is the ``plot`` extra (``pip install 'antipodal[plot]'``) and plotly the ``html`` one
(the HTML view, ``pip install 'antipodal[html]'``): ``import antipodal``, the searches and the
command line tool without a figure or HTML option work without them.
"""

from __future__ import annotations

import importlib
from types import ModuleType
from typing import Any

__all__ = ["MissingDependencyError", "require", "pyplot"]

#: The extra that installs each optional module.
EXTRAS = {"matplotlib": "plot", "plotly": "html"}


class MissingDependencyError(ImportError):
    """An optional dependency a feature needs is not installed; the message names the
    ``pip install`` command that installs it."""


def require(module: str, purpose: str) -> ModuleType:
    """Imports an optional module.

    Parameters
    ----------
    module : str
        The module (a key of :data:`EXTRAS`).
    purpose : str
        What needs it, for the message ("drawing a figure").

    Returns
    -------
    module

    Raises
    ------
    MissingDependencyError
        (an ``ImportError``) When the module cannot be imported, naming the extra to install.
    """
    try:
        return importlib.import_module(module)
    except ImportError as e:
        extra = EXTRAS.get(module)
        how = f"pip install 'antipodal[{extra}]'" if extra else f"pip install {module}"
        raise MissingDependencyError(f"{purpose} needs {module}, which is not installed: {how}") from e


def pyplot(purpose: str = "drawing a figure") -> Any:
    """matplotlib's pyplot on the Agg backend (files, no display), or a
    :class:`MissingDependencyError` naming ``pip install 'antipodal[plot]'``.

    Parameters
    ----------
    purpose : str, optional
        What needs it, for the message.

    Returns
    -------
    module
        ``matplotlib.pyplot``.
    """
    mpl = require("matplotlib", purpose)
    mpl.use("Agg", force=False)
    return importlib.import_module("matplotlib.pyplot")
