"""SMPL meshes out to PLY or OBJ through open3d (imported only here, when a mesh is written).

open3d chooses the format by the file's extension and writes to a name it is given, so it
writes into a private temporary folder and the bytes then go to the target through
io.atomic: a mesh file is whole or absent, never half-written.
"""

from __future__ import annotations

import tempfile
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from clinic_app.domain.errors import InvalidInput
from clinic_app.io.atomic import write_bytes

MESH_FORMATS = (".ply", ".obj")


def check_mesh_path(path: str | Path) -> Path:
    """`path` if open3d can write a mesh there by its extension, else InvalidInput."""
    target = Path(path)
    if target.suffix.lower() not in MESH_FORMATS:
        kind = target.suffix or "a file without extension"
        raise InvalidInput("A mesh is written as .ply or .obj, not {kind}; choose another file "
                           "name.", kind=kind)
    return target


def write_meshes(path: str | Path, bodies: Sequence[np.ndarray], faces: np.ndarray) -> Path:
    """Every body ((V, 3) m, camera axes) as one triangle mesh file; faces (F, 3) per body."""
    import open3d as o3d

    target = check_mesh_path(path)
    suffix = target.suffix.lower()
    if not bodies:
        raise InvalidInput("There is no body to write: nobody was found in that frame.")
    verts = np.concatenate([np.asarray(b, dtype=np.float64) for b in bodies])
    tris = np.concatenate([np.asarray(faces, dtype=np.int32) + i * len(bodies[0])
                           for i in range(len(bodies))])
    mesh = o3d.geometry.TriangleMesh(o3d.utility.Vector3dVector(verts),
                                     o3d.utility.Vector3iVector(tris))
    mesh.compute_vertex_normals()
    with tempfile.TemporaryDirectory(prefix="clinic_mesh_") as tmp:
        scratch = Path(tmp) / f"mesh{suffix}"
        if not o3d.io.write_triangle_mesh(scratch, mesh, write_ascii=False):
            raise InvalidInput("open3d could not write the mesh as {suffix}.", suffix=suffix)
        return write_bytes(target, scratch.read_bytes())
