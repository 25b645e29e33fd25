"""The library's log: ``logging.getLogger("antipodal")``, silent unless the application (or
``antipodal -v``) configures it.

What is logged is what the library decided and why: the method a search used, what it found,
why a result is not certified, the rounds and boxes of the search, fallbacks, and the objects a
batch could not solve. INFO for the course of a search, WARNING for a certified search that
failed its certificate and for a batch failure, DEBUG for details.
"""

from __future__ import annotations

import logging
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from .results import GraspResult

__all__ = ["logger", "uncertified_reasons", "report", "enable"]

logger = logging.getLogger("antipodal")
logger.addHandler(logging.NullHandler())


def uncertified_reasons(res: GraspResult) -> list[str]:
    """Why ``res`` is not certified, one sentence per cause (empty when it is certified).

    Parameters
    ----------
    res : GraspResult
        A search's result.

    Returns
    -------
    list of str
    """
    if res.certified:
        return []
    reasons: list[str] = []
    method = res.proof.get("method", res.method)
    if method == "multistart":
        reasons.append("the search was a multistart, which checks the Morse identity but proves nothing")
    unresolved = int(res.proof.get("unresolved_boxes", res.unresolved_boxes))
    if unresolved:
        reasons.append(f"{unresolved} subdivision boxes were left unresolved")
    degenerate = res.count("degenerate")
    if degenerate:
        reasons.append(f"{degenerate} critical points are degenerate (singular Hessian)")
    unproved = [k for k, c in enumerate(res.critical_points) if not c.certified]
    if unproved and method != "multistart":
        reasons.append(f"{len(unproved)} critical points are not proved unique in their boxes")
    open_families = [f for f in res.families if getattr(f, "morse_term", None) is None]
    if open_families:
        reasons.append(f"{len(open_families)} families have no proved Morse term")
    if res.morse_expected is not None and res.morse_sum + res.morse_sum_families != res.morse_expected:
        reasons.append(
            f"the Morse identity fails: {res.morse_sum} + {res.morse_sum_families} != {res.morse_expected}"
        )
    if not reasons:
        reasons.append("the certificate's conditions did not all hold")
    return reasons


def report(res: GraspResult) -> None:
    """Logs what a search decided and found (INFO), and why it is not certified.

    Parameters
    ----------
    res : GraspResult
        A search's result.
    """
    if not logger.isEnabledFor(logging.INFO):
        return
    kinds = ", ".join(f"{res.count(k)} {k}" for k in ("min", "saddle", "max", "degenerate"))
    logger.info(
        "%s search (%s): %d critical points (%s), %d families, %d grasps; morse_sum %d, expected %s",
        res.method,
        res.object.get("type", "object"),
        len(res.critical_points),
        kinds,
        len(res.families),
        len(res.grasps),
        res.morse_sum,
        res.morse_expected,
    )
    p = res.proof
    logger.info(
        "proof: %s, %d boxes examined, %d unresolved, %d singular",
        p.get("method"),
        int(p.get("boxes_examined", 0)),
        int(p.get("unresolved_boxes", 0)),
        int(p.get("singular_boxes", 0)),
    )
    if res.starts is not None:
        logger.info("multistart: %d Newton starts in %d rounds", res.starts, res.rounds or 0)
    for s in res.subsets:
        logger.debug("subset %s: %s, %d found", s["subset"], s["how"], s["found"])
    for f in res.families:
        logger.info("family: %s", getattr(f, "proof", "") or f"{f.kind} of dimension {getattr(f, 'dimension', 1)}")
    if res.certified:
        logger.info("certified: complete, proved")
        return
    level = logging.WARNING if res.method == "certified" else logging.INFO
    logger.log(level, "not certified: %s", "; ".join(uncertified_reasons(res)))


def enable(verbosity: int) -> None:
    """Sends the library's log to stderr (the CLI's ``-v``: INFO; ``-vv``: DEBUG).

    Parameters
    ----------
    verbosity : int
        0 leaves the log as it is; 1 shows INFO and above; 2 or more DEBUG too.
    """
    if verbosity <= 0:
        return
    handler = logging.StreamHandler()
    handler.setFormatter(logging.Formatter("antipodal: %(levelname)s: %(message)s"))
    logger.addHandler(handler)
    logger.setLevel(logging.DEBUG if verbosity >= 2 else logging.INFO)
