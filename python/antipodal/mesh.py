"""Exporting objects as meshes (surfaces) and polylines (curves), with their proven error.

    import antipodal as ap
    m = ap.to_mesh(fit.object, tol=1e-3 * fit.size, pose=fit.pose)   # in the data's frame
    m.error_bound          # the mesh is within this of the exact surface (proved)
    m.save("object.stl")   # .stl (binary), .obj or .ply (ASCII); no extra package needed

The tessellation is the library's own (the one the grasp planner's interference check uses):
each patch is refined until a bound on its distance from the exact surface is within ``tol``.
"""

from __future__ import annotations

import os
import struct
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Optional, Union

import numpy as np
import numpy.typing as npt

from . import _native
from ._curve import BSplineCurve
from .errors import AntipodalError, ArgumentTypeError
from .pose import Pose
from .surfaces import SphericalProduct, Superquadric

__all__ = ["Mesh", "to_mesh"]

FloatArray = npt.NDArray[np.float64]
PathLike = Union[str, "os.PathLike[str]"]


@dataclass(frozen=True, eq=False)
class Mesh:
    """A triangle mesh (surfaces) or a closed polygon (curves: ``triangles`` is None).

    Attributes
    ----------
    vertices : ndarray, shape (n, 3) or (n, 2)
        The mesh's vertices, or the polygon's vertices in order.
    triangles : ndarray of int64, shape (m, 3), or None
        Indices into ``vertices``, one row per triangle; None for a polygon.
    error_bound : float
        A proven bound on the Hausdorff distance between it and the exact object.
    """

    vertices: FloatArray
    triangles: Optional[npt.NDArray[np.int64]]
    error_bound: float

    def save(self, path: PathLike) -> Path:
        """Writes the mesh as ``.stl`` (binary), ``.obj`` or ``.ply`` (ASCII), a polygon as
        ``.obj`` (a closed line) or ``.csv`` (its vertices).

        Parameters
        ----------
        path : str or path
            The file (overwritten); its suffix (case-insensitive) chooses the format.

        Returns
        -------
        Path
            The file written.

        Raises
        ------
        AntipodalError
            (a ``ValueError``) A suffix that is not one of the above for a mesh or a polygon.
        """
        p = Path(os.fspath(path))
        suffix = p.suffix.lower()
        v = self.vertices
        if self.triangles is None:
            if suffix == ".csv":
                np.savetxt(p, v, delimiter=",")
            elif suffix == ".obj":
                lines = [f"v {x:.17g} {y:.17g} 0" for x, y in v]
                lines.append("l " + " ".join(str(i + 1) for i in range(len(v))) + " 1")
                p.write_text("\n".join(lines) + "\n")
            else:
                raise AntipodalError(f"{p}: a polygon is written as .obj or .csv, not {suffix!r}")
            return p
        t = self.triangles
        if suffix == ".stl":
            a, b, c = v[t[:, 0]], v[t[:, 1]], v[t[:, 2]]
            n = np.cross(b - a, c - a)
            ln = np.linalg.norm(n, axis=1, keepdims=True)
            n = np.divide(n, ln, out=np.zeros_like(n), where=ln > 0)
            rec = np.zeros(len(t), dtype=[("n", "<f4", 3), ("v", "<f4", (3, 3)), ("attr", "<u2")])
            rec["n"] = n
            rec["v"] = np.stack([a, b, c], axis=1)
            with open(p, "wb") as f:
                f.write(b"antipodal mesh".ljust(80, b" "))
                f.write(struct.pack("<I", len(t)))
                f.write(rec.tobytes())
        elif suffix == ".obj":
            lines = [f"v {x:.17g} {y:.17g} {z:.17g}" for x, y, z in v]
            lines += [f"f {i + 1} {j + 1} {k + 1}" for i, j, k in t]
            p.write_text("\n".join(lines) + "\n")
        elif suffix == ".ply":
            head = ["ply", "format ascii 1.0", f"element vertex {len(v)}", "property double x", "property double y",
                    "property double z", f"element face {len(t)}", "property list uchar int vertex_indices", "end_header"]
            body = [f"{x:.17g} {y:.17g} {z:.17g}" for x, y, z in v] + [f"3 {i} {j} {k}" for i, j, k in t]
            p.write_text("\n".join(head + body) + "\n")
        else:
            raise AntipodalError(f"{p}: a mesh is written as .stl, .obj or .ply, not {suffix!r}")
        return p

    def to_trimesh(self) -> Any:
        """The mesh as a ``trimesh.Trimesh`` (needs ``pip install antipodal[mesh]``).

        Returns
        -------
        trimesh.Trimesh
            Built from ``vertices`` and ``triangles`` without processing (no merging or
            reordering).

        Raises
        ------
        AntipodalError
            (a ``ValueError``) For a polygon (no triangles), or without trimesh installed.
        """
        if self.triangles is None:
            raise AntipodalError("a polygon has no triangles")
        from .readers import _trimesh

        return _trimesh().Trimesh(vertices=self.vertices, faces=self.triangles, process=False)


def _default_tol(obj: Any) -> float:
    if isinstance(obj, Superquadric):
        return 1e-3 * float(np.linalg.norm(obj.radii)) * 2
    if isinstance(obj, SphericalProduct):
        x, y, z = obj.grid(16, 16)
        pts = np.stack([x.ravel(), y.ravel(), z.ravel()], axis=1)
    else:
        pts = obj.control_points
    return 1e-3 * float(np.linalg.norm(pts.max(axis=0) - pts.min(axis=0)))


def to_mesh(obj: Union[BSplineCurve, SphericalProduct, Superquadric], tol: Optional[float] = None,
            pose: Optional[Pose] = None) -> Mesh:
    """The object as a triangle mesh (surfaces) or a closed polygon (a closed curve) whose
    proven distance from the exact object is at most ``tol`` (default: 0.1 % of its size),
    in its own frame or, with ``pose``, in the data's frame (a rigid motion keeps the bound).

    Parameters
    ----------
    obj : BSplineCurve, SphericalProduct or Superquadric
        The object (a curve must be closed).
    tol : float, optional
        The distance bound to refine to; default 0.1 % of the object's size (its bounding-box
        diagonal, for a superquadric twice the norm of its radii).
    pose : Pose, optional
        Maps the vertices into the data's frame; its dimension must match the object's.

    Returns
    -------
    Mesh
        A triangle mesh for a surface, a polygon (``triangles`` None) for a closed curve, with
        the proven ``error_bound``.

    Raises
    ------
    ArgumentTypeError
        (a ``TypeError``) An ``obj`` that is not one of the classes above.
    ValueError
        A ``tol`` that is not finite and > 0, an object that cannot be tessellated (an open
        curve), or a ``pose`` that is not a Pose of the object's dimension.
    """
    if not isinstance(obj, (BSplineCurve, SphericalProduct, Superquadric)):
        raise ArgumentTypeError(f"to_mesh: expected a BSplineCurve, SphericalProduct or Superquadric, got {type(obj).__name__}")
    t = _default_tol(obj) if tol is None else float(tol)
    if not (np.isfinite(t) and t > 0):
        raise AntipodalError(f"tol must be finite and > 0, got {tol}")
    if isinstance(obj, BSplineCurve) and not obj.closed:
        raise AntipodalError("to_mesh: only a closed curve bounds a polygon")
    d = _native.tessellate(obj.native, t)
    v = np.asarray(d["vertices"], dtype=np.float64)
    tri = np.asarray(d["triangles"], dtype=np.int64) if "triangles" in d else None
    if pose is not None:
        if not isinstance(pose, Pose) or pose.dim != v.shape[1]:
            raise AntipodalError(f"pose must be a {v.shape[1]}-D Pose")
        v = pose.apply(v)
    return Mesh(vertices=np.ascontiguousarray(v), triangles=tri, error_bound=float(d["error_bound"]))
