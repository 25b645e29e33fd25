"""Rigid poses: where an object's own frame sits in the data's (world) frame.

A :class:`Pose` ``(R, t)`` maps object-frame points to data-frame points, ``x = R p + t``, and
directions (normals, approach axes) by ``n = R n_obj``; :meth:`Pose.inverse` maps data in,
``p = R^T (x - t)``. Fits return the pose of the object they build; ``find_grasps(obj,
pose=P)`` and ``plan_grasps(obj, pose=P)`` report contacts, normals and approach directions in
the data's frame.

    import antipodal as ap
    fit = ap.fit_curve(points)
    res = ap.find_grasps(fit.object, mu=0.3, pose=fit.pose)   # res.grasps[k].points: data frame
"""

from __future__ import annotations

from typing import Any

import numpy as np
import numpy.typing as npt

from .errors import AntipodalError

__all__ = ["Pose"]

FloatArray = npt.NDArray[np.float64]


class Pose:
    """A rotation and a translation in 2-D or 3-D.

    Parameters
    ----------
    rotation : array_like, shape (d, d)
        An orthogonal matrix with determinant +1 (d = 2 or 3).
    translation : array_like, shape (d,), optional
        The position of the object frame's origin in the data frame (default: zero).

    Raises
    ------
    ValueError
        When the shapes disagree, a value is not finite, or ``rotation`` is not a rotation.
    """

    __slots__ = ("_r", "_t")

    def __init__(self, rotation: npt.ArrayLike, translation: npt.ArrayLike | None = None) -> None:
        r = np.array(rotation, dtype=np.float64)
        if r.ndim != 2 or r.shape[0] != r.shape[1] or r.shape[0] not in (2, 3):
            raise AntipodalError(f"rotation must be a (2, 2) or (3, 3) matrix, got shape {r.shape}")
        d = r.shape[0]
        t = np.zeros(d) if translation is None else np.array(translation, dtype=np.float64)
        if t.shape != (d,):
            raise AntipodalError(f"translation must have shape ({d},) to match the rotation, got {t.shape}")
        if not (np.all(np.isfinite(r)) and np.all(np.isfinite(t))):
            raise AntipodalError("rotation and translation must be finite")
        if np.max(np.abs(r.T @ r - np.eye(d))) > 1e-9 or np.linalg.det(r) < 0:
            raise AntipodalError("rotation must be orthogonal with determinant +1 (a proper rotation)")
        r.setflags(write=False)
        t.setflags(write=False)
        self._r = r
        self._t = t

    @classmethod
    def identity(cls, dim: int = 2) -> Pose:
        """The identity pose.

        Parameters
        ----------
        dim : {2, 3}, optional
            The dimension (default 2).

        Returns
        -------
        Pose
        """
        if dim not in (2, 3):
            raise AntipodalError(f"dim must be 2 or 3, got {dim!r}")
        return cls(np.eye(dim))

    @classmethod
    def from_angle(cls, angle: float, translation: npt.ArrayLike | None = None) -> Pose:
        """A planar pose from a rotation angle.

        Parameters
        ----------
        angle : float
            Counter-clockwise rotation, in radians.
        translation : array_like, shape (2,), optional
            Where the object frame's origin sits (default: zero).

        Returns
        -------
        Pose

        Examples
        --------
        >>> from antipodal import Pose
        >>> Pose.from_angle(0.0, (1.0, 2.0)).apply([0.0, 0.0]).tolist()
        [1.0, 2.0]
        """
        c, s = np.cos(float(angle)), np.sin(float(angle))
        return cls([[c, -s], [s, c]], translation)

    @property
    def rotation(self) -> FloatArray:
        """The rotation matrix R, shape (d, d) (read-only)."""
        return self._r

    @property
    def translation(self) -> FloatArray:
        """The translation t, shape (d,) (read-only)."""
        return self._t

    @property
    def dim(self) -> int:
        """2 or 3."""
        return int(self._r.shape[0])

    def _points(self, points: npt.ArrayLike) -> FloatArray:
        p = np.asarray(points, dtype=np.float64)
        if p.shape[-1:] != (self.dim,):
            raise AntipodalError(f"points must have {self.dim} coordinates in their last axis, got shape {p.shape}")
        return p

    def apply(self, points: npt.ArrayLike) -> FloatArray:
        """Maps object-frame points to the data frame: ``R p + t``.

        Parameters
        ----------
        points : array_like, shape (..., d)
            Points in the object's frame.

        Returns
        -------
        ndarray, shape (..., d)

        Raises
        ------
        AntipodalError
            When the last axis is not of length d.
        """
        return self._points(points) @ self._r.T + self._t

    def apply_vector(self, vectors: npt.ArrayLike) -> FloatArray:
        """Maps object-frame directions (normals, approach axes) to the data frame: ``R n``.

        Parameters
        ----------
        vectors : array_like, shape (..., d)
            Directions in the object's frame.

        Returns
        -------
        ndarray, shape (..., d)
            Rotated, not translated.
        """
        return self._points(vectors) @ self._r.T

    def inverse(self) -> Pose:
        """The inverse pose ``(R^T, -R^T t)``.

        Returns
        -------
        Pose
            Maps data-frame points to the object frame.
        """
        return Pose(self._r.T, -(self._r.T @ self._t))

    def compose(self, other: Pose) -> Pose:
        """The composition ``self @ other``: ``other`` first, then ``self``.

        Parameters
        ----------
        other : Pose
            A pose of the same dimension.

        Returns
        -------
        Pose

        Raises
        ------
        AntipodalError
            When ``other`` is not a Pose of the same dimension.
        """
        if not isinstance(other, Pose) or other.dim != self.dim:
            raise AntipodalError("compose needs a Pose of the same dimension")
        return Pose(self._r @ other._r, self._r @ other._t + self._t)

    def __matmul__(self, other: Pose) -> Pose:
        return self.compose(other)

    def to_dict(self) -> dict[str, Any]:
        """The pose as JSON-ready data.

        Returns
        -------
        dict
            ``{"rotation": [[...]], "translation": [...]}``.
        """
        return {"rotation": self._r.tolist(), "translation": self._t.tolist()}

    @classmethod
    def from_dict(cls, d: dict[str, Any]) -> Pose:
        """Reads a pose written by :meth:`to_dict`.

        Parameters
        ----------
        d : dict
            ``{"rotation": [[...]], "translation": [...]}``.

        Returns
        -------
        Pose
        """
        return cls(d["rotation"], d["translation"])

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Pose) and np.array_equal(self._r, other._r) and np.array_equal(self._t, other._t)

    def __hash__(self) -> int:
        return hash((self._r.tobytes(), self._t.tobytes()))

    def __repr__(self) -> str:
        return f"Pose(rotation={self._r.tolist()}, translation={self._t.tolist()})"
