"""Reading real data: meshes (OBJ, STL, PLY) sampled to point clouds, and point clouds from
``.ply`` / ``.npy`` / ``.csv`` files.

    import antipodal as ap
    pts = ap.read_points("mug.obj", count=2000)    # a mesh: area-uniform samples of its surface
    pts = ap.read_points("scan.ply")               # a PLY without faces: its vertices
    pts = ap.read_points("cloud.npy")              # (n, 2) or (n, 3)

Meshes are read with trimesh, an optional extra (``pip install antipodal[mesh]``); ``.npy``
and ``.csv`` need nothing beyond numpy. Sampling is seeded (same file, count and seed: the same
points).
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any, Union

import numpy as np
import numpy.typing as npt

from .errors import AntipodalError

__all__ = ["MESH_SUFFIXES", "POINT_SUFFIXES", "load_mesh", "read_points", "sample_mesh"]

FloatArray = npt.NDArray[np.float64]
PathLike = Union[str, "os.PathLike[str]"]

#: Files read as meshes (and sampled), by trimesh.
MESH_SUFFIXES = (".obj", ".stl", ".ply", ".off", ".glb", ".gltf")
#: Files read as point arrays.
POINT_SUFFIXES = (".npy", ".csv", ".txt", ".xyz")


def _trimesh() -> Any:
    try:
        import trimesh
    except ImportError:
        raise AntipodalError("reading meshes needs trimesh: pip install antipodal[mesh]") from None
    return trimesh


def load_mesh(path: PathLike) -> Any:
    """The mesh (or, for a PLY without faces, the point cloud) in ``path`` as a trimesh object;
    a scene of several meshes is merged into one.

    Parameters
    ----------
    path : str or path
        A mesh file that trimesh reads (see ``MESH_SUFFIXES``); loaded without processing.

    Returns
    -------
    trimesh.Trimesh or trimesh.PointCloud
        The mesh, the triangle meshes of a scene concatenated, or a PLY's point cloud.

    Raises
    ------
    ValueError
        Without trimesh installed, for a missing file, one trimesh cannot read, or a scene with
        no triangle mesh.
    """
    trimesh = _trimesh()
    name = os.fspath(path)
    if not os.path.exists(name):
        raise AntipodalError(f"no such file: {name}")
    try:
        geom = trimesh.load(name, process=False)
    except Exception as e:  # trimesh raises many kinds on a bad file
        raise AntipodalError(f"{name}: cannot be read as a mesh ({type(e).__name__}: {e})") from None
    if isinstance(geom, trimesh.Scene):
        parts = [g for g in geom.dump() if isinstance(g, trimesh.Trimesh)]
        if not parts:
            raise AntipodalError(f"{name}: the file holds no triangle mesh")
        geom = trimesh.util.concatenate(parts)
    return geom


def sample_mesh(mesh: Any, count: int = 2000, seed: int = 0) -> FloatArray:
    """``count`` points sampled uniformly by area on a trimesh mesh's surface (seeded).

    Parameters
    ----------
    mesh : trimesh.Trimesh
        The mesh (for example from :func:`load_mesh`).
    count : int, optional
        How many points (default 2000).
    seed : int, optional
        Seeds the generator (default 0): the same mesh, count and seed give the same points.

    Returns
    -------
    ndarray, shape (count, 3)

    Raises
    ------
    ValueError
        A ``count`` below 1, a mesh without faces, or one without area (degenerate or
        non-finite faces).
    """
    if int(count) < 1:
        raise AntipodalError(f"count must be >= 1, got {count}")
    faces = getattr(mesh, "faces", None)
    if faces is None or len(faces) == 0:
        raise AntipodalError("the mesh has no faces to sample")
    area = np.asarray(mesh.area_faces, dtype=np.float64)
    if not np.all(np.isfinite(area)) or area.sum() <= 0:
        raise AntipodalError("the mesh has no area (degenerate or non-finite faces)")
    rng = np.random.default_rng(seed)
    tri = np.asarray(mesh.triangles, dtype=np.float64)
    idx = rng.choice(len(tri), size=int(count), p=area / area.sum())
    r1, r2 = rng.random(int(count)), rng.random(int(count))
    s = np.sqrt(r1)
    a, b, c = tri[idx, 0], tri[idx, 1], tri[idx, 2]
    return np.ascontiguousarray((1 - s)[:, None] * a + (s * (1 - r2))[:, None] * b + (s * r2)[:, None] * c)


def _array_file(path: Path) -> FloatArray:
    if path.suffix.lower() == ".npy":
        try:
            arr = np.load(path, allow_pickle=False)
        except (ValueError, OSError) as e:
            raise AntipodalError(f"{path}: not a numpy array file ({e})") from None
    else:
        delim = "," if path.suffix.lower() == ".csv" else None
        try:
            arr = np.loadtxt(path, delimiter=delim, ndmin=2)
        except ValueError:
            try:
                arr = np.loadtxt(path, delimiter=delim, ndmin=2, skiprows=1)  # a header line
            except ValueError as e:
                raise AntipodalError(f"{path}: not a table of numbers ({e})") from None
    try:
        out = np.asarray(arr, dtype=np.float64)
    except (TypeError, ValueError, OverflowError):
        raise AntipodalError(f"{path}: the array is not numeric") from None
    if out.ndim != 2 or out.shape[1] not in (2, 3):
        raise AntipodalError(f"{path}: expected points of shape (n, 2) or (n, 3), got {out.shape}")
    return out


def read_points(path: PathLike, count: int = 2000, seed: int = 0) -> FloatArray:
    """The points of a file: a mesh's surface sampled to ``count`` points, a PLY point cloud's
    vertices, or the rows of a ``.npy`` / ``.csv`` / ``.txt`` / ``.xyz`` array.

    Parameters
    ----------
    path : str or path
        The file; its suffix chooses how it is read (``MESH_SUFFIXES`` or ``POINT_SUFFIXES``).
        A text table may have one header line.
    count : int, optional
        How many points to sample on a mesh's surface (default 2000); unused for point files.
    seed : int, optional
        Seeds the sampling (default 0).

    Returns
    -------
    ndarray, shape (n, 2) or (n, 3)

    Raises
    ------
    ValueError
        A missing or unreadable file, an unknown suffix, or an array that is not (n, 2) or
        (n, 3).
    """
    p = Path(os.fspath(path))
    suffix = p.suffix.lower()
    if suffix in POINT_SUFFIXES:
        if not p.exists():
            raise AntipodalError(f"no such file: {p}")
        return _array_file(p)
    if suffix in MESH_SUFFIXES:
        geom = load_mesh(p)
        faces = getattr(geom, "faces", None)
        if faces is None or len(faces) == 0:
            v = np.asarray(geom.vertices, dtype=np.float64)
            if v.ndim != 2 or v.shape[1] != 3 or len(v) == 0:
                raise AntipodalError(f"{p}: no points in the file")
            return np.ascontiguousarray(v)
        return sample_mesh(geom, count, seed)
    raise AntipodalError(
        f"{p}: unknown suffix {suffix!r}; expected a mesh ({', '.join(MESH_SUFFIXES)}) or points "
        f"({', '.join(POINT_SUFFIXES)})"
    )
