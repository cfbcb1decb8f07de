"""Meshes to and from files in any format meshio writes (Gmsh ``.msh``, VTK ``.vtu``, ...).

Needs meshio (the ``[io]`` extra). A mesh goes out as ``triangle`` (or ``triangle6``) cells
and its boundary edges (:attr:`~pydelaunay.ConstrainedDelaunay.boundary_edges`) as ``line``
(or ``line3``) cells, with

- ``gmsh:physical``: the triangle attribute of each triangle (its region's, rounded to an
  integer only where every attribute is one; otherwise the region number + 1) and the marker
  of each boundary edge, so that Gmsh's physical groups and scikit-fem's
  ``int_data_to_sets`` select boundaries by marker;
- ``gmsh:geometrical``: the region (+ 1) of each triangle and the input segment (+ 1; 0 for
  hull edges) of each boundary edge;
- ``triangle_attributes`` (float) per triangle; ``point_markers`` and ``point_attributes`` per
  point.

Points are written with z = 0 (Gmsh and VTK files hold 3D points; readers of 2D meshes, as
scikit-fem's, drop it).
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from ._arrays import IndexArray, _frozen

if TYPE_CHECKING:
    from .constrained import ConstrainedDelaunay

__all__ = ["MeshFile", "read_mesh", "to_meshio", "write_mesh"]


def _meshio() -> Any:
    try:
        import meshio
    except ImportError:  # pragma: no cover - the extra is installed in the test environments
        raise ImportError(
            "mesh files need meshio: pip install 'pydelaunay[io]' (or pip install meshio)"
        ) from None
    return meshio


def _physical(attributes: NDArray[np.float64], region: IndexArray) -> IndexArray:
    whole = len(attributes) == 0 or bool(
        np.all(np.isfinite(attributes) & (attributes == np.round(attributes)))
    )
    values = attributes if whole else region + 1
    return np.asarray(values, dtype=np.int32)


def to_meshio(cdt: ConstrainedDelaunay, quadratic: bool = False) -> Any:
    """``cdt`` as a ``meshio.Mesh`` (see the module's docstring for what it holds)."""
    meshio = _meshio()
    facets = cdt.boundary_edges
    if quadratic:
        quad = cdt.quadratic()
        points, triangles = quad.points, quad.triangles
        markers, attributes = quad.point_markers, quad.point_attributes
        # The midside node of each boundary edge: the triangle's node on that side.
        t, side = facets.triangles[:, 0], facets.sides[:, 0]
        midside = triangles[t, 3 + (side + 1) % 3]
        lines = np.column_stack([facets.edges, midside])
        cells = [("triangle6", triangles), ("line3", lines)]
    else:
        points, markers, attributes = cdt.points, cdt.point_markers, cdt.point_attributes
        cells = [("triangle", np.asarray(cdt.simplices)), ("line", np.asarray(facets.edges))]
    region = np.asarray(cdt.region)
    source = np.where(facets.source < 0, -1, facets.source) + 1
    point_data: dict[str, Any] = {"point_markers": np.asarray(markers)}
    if attributes.shape[1]:
        point_data["point_attributes"] = np.asarray(attributes)
    return meshio.Mesh(
        np.column_stack([points, np.zeros(len(points))]),
        cells,
        point_data=point_data,
        cell_data={
            "gmsh:physical": [_physical(cdt.triangle_attributes, region), facets.markers],
            "gmsh:geometrical": [(region + 1).astype(np.int32), source.astype(np.int32)],
            "triangle_attributes": [
                np.asarray(cdt.triangle_attributes),
                np.zeros(len(facets.edges)),
            ],
        },
    )


def write_mesh(
    path: str | os.PathLike[str],
    mesh: ConstrainedDelaunay,
    file_format: str | None = None,
    *,
    quadratic: bool = False,
) -> None:
    """Write ``mesh`` with meshio (the format from the file's extension, or ``file_format``:
    meshio's names, e.g. ``"gmsh22"`` for Gmsh 2.2, ``"gmsh"`` for 4.1, ``"vtu"``)."""
    meshio = _meshio()
    out = to_meshio(mesh, quadratic)
    if file_format is not None and file_format.startswith("gmsh"):
        # meshio's Gmsh writer takes the format's version and binary flag apart.
        version = "2.2" if file_format == "gmsh22" else "4.1"
        meshio.gmsh.write(os.fspath(path), out, fmt_version=version, binary=False)
        return
    if file_format is None and os.fspath(path).endswith(".msh"):
        meshio.gmsh.write(os.fspath(path), out, fmt_version="4.1", binary=False)
        return
    meshio.write(path, out, file_format=file_format)


@dataclass(frozen=True)
class MeshFile:
    """A triangle mesh read back from a file: points (2D), triangles (3 or 6 nodes), the
    boundary edges with their markers, and what the file carried beside them (the names of
    :func:`to_meshio`'s data; empty arrays where the file had none)."""

    points: NDArray[np.float64]
    triangles: IndexArray
    triangle_attributes: NDArray[np.float64]
    triangle_physical: IndexArray
    edges: IndexArray
    edge_markers: IndexArray
    point_markers: IndexArray
    point_attributes: NDArray[np.float64]


def read_mesh(path: str | os.PathLike[str], file_format: str | None = None) -> MeshFile:
    """Read a triangle mesh that meshio reads (a ValueError naming the file if it holds no
    triangles)."""
    meshio = _meshio()
    try:
        mesh = meshio.read(path, file_format=file_format)
    except Exception as exc:  # meshio raises its own ReadError, KeyError, ...
        raise ValueError(f"{os.fspath(path)}: not a mesh meshio can read ({exc})") from None
    kinds = [block.type for block in mesh.cells]
    tri = next((k for k, kind in enumerate(kinds) if kind in ("triangle", "triangle6")), None)
    if tri is None:
        raise ValueError(f"{os.fspath(path)}: holds no triangle cells (only {kinds})")
    line = next((k for k, kind in enumerate(kinds) if kind in ("line", "line3")), None)

    def cell_values(name: str, block: int | None, dtype: Any) -> Any:
        data = mesh.cell_data.get(name)
        if block is None or data is None:
            return np.zeros(0 if block is None else len(mesh.cells[block].data), dtype=dtype)
        return np.asarray(data[block], dtype=dtype).reshape(-1)

    n = len(mesh.points)
    attributes = np.asarray(mesh.point_data.get("point_attributes", np.zeros((n, 0))), float)
    return MeshFile(
        _frozen(np.ascontiguousarray(mesh.points[:, :2], dtype=np.float64)),
        _frozen(np.asarray(mesh.cells[tri].data, dtype=np.int32)),
        _frozen(cell_values("triangle_attributes", tri, np.float64)),
        _frozen(cell_values("gmsh:physical", tri, np.int32)),
        _frozen(
            np.asarray(
                mesh.cells[line].data[:, :2] if line is not None else np.zeros((0, 2))
            ).astype(np.int32)
        ),
        _frozen(cell_values("gmsh:physical", line, np.int32)),
        _frozen(np.asarray(mesh.point_data.get("point_markers", np.zeros(n)), dtype=np.int32)),
        _frozen(attributes.reshape(n, -1) if attributes.size else np.zeros((n, 0))),
    )
