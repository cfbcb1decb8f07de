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

__all__ = ["MeshFile", "read_mesh", "to_meshio", "to_pyvista", "write_mesh"]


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


def _cell_sets(triangle_attributes: NDArray[np.float64], markers: IndexArray) -> dict[str, Any]:
    """Named sets, for readers that select by name (scikit-fem's ``mesh.boundaries``):
    ``"boundary:<marker>"`` of the line cells, ``"region:<attribute>"`` of the triangles."""
    sets: dict[str, Any] = {}
    empty = np.zeros(0, dtype=np.int64)
    for m in np.unique(markers).tolist():
        sets[f"boundary:{m}"] = [empty, np.flatnonzero(markers == m)]
    for a in np.unique(triangle_attributes).tolist():
        name = f"{int(a)}" if a == int(a) else repr(a)
        sets[f"region:{name}"] = [np.flatnonzero(triangle_attributes == a), empty]
    return sets


def to_meshio(cdt: ConstrainedDelaunay, quadratic: bool = False, cell_sets: bool = False) -> Any:
    """``cdt`` as a ``meshio.Mesh`` (see the module's docstring for what it holds); with
    ``cell_sets``, also sets named ``"boundary:<marker>"`` and ``"region:<attribute>"``."""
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
        cell_sets=_cell_sets(cdt.triangle_attributes, facets.markers) if cell_sets else None,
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


def to_pyvista(cdt: ConstrainedDelaunay, quadratic: bool = False) -> Any:
    """``cdt`` as a ``pyvista.UnstructuredGrid``: :func:`to_meshio`'s cells and data."""
    try:
        import pyvista
    except ImportError:  # pragma: no cover - the extra is installed in the test environments
        raise ImportError(
            "to_pyvista needs pyvista: pip install 'pydelaunay[pyvista]' (or pip install pyvista)"
        ) from None
    return pyvista.from_meshio(to_meshio(cdt, quadratic))


def _gmsh_mesh(mesh: Any, version: str) -> Any:
    """``mesh`` (from :func:`to_meshio`) as meshio's Gmsh writer needs it: a field per
    attribute (Gmsh's fields have 1, 3 or 9 components) and, for 4.1, one cell block per
    physical group and each node's entity (``gmsh:dim_tags``), since meshio writes a block
    as one entity with one physical tag. ``cell_row`` keeps each cell's row, so that reading
    the file back gives the rows in their order."""
    meshio = _meshio()
    point_data = dict(mesh.point_data)
    attributes = point_data.pop("point_attributes", np.zeros((len(mesh.points), 0)))
    for k in range(attributes.shape[1]):
        point_data[f"point_attributes:{k}"] = attributes[:, k]
    if version == "2.2":
        # Its element tags carry the physical groups; meshio does not read back the float
        # ElementData it writes there.
        tags = {k: v for k, v in mesh.cell_data.items() if k.startswith("gmsh:")}
        return meshio.Mesh(mesh.points, mesh.cells, point_data=point_data, cell_data=tags)
    cells: list[tuple[str, NDArray[Any]]] = []
    cell_data: dict[str, list[NDArray[Any]]] = {name: [] for name in mesh.cell_data}
    cell_data["cell_row"] = []
    dim_tags = np.tile(np.array([2, 1], dtype=np.int64), (len(mesh.points), 1))
    for b, block in enumerate(mesh.cells):
        physical = mesh.cell_data["gmsh:physical"][b]
        for tag, value in enumerate(np.unique(physical).tolist(), start=1):
            rows = np.flatnonzero(physical == value)
            cells.append((block.type, block.data[rows]))
            for name in mesh.cell_data:
                cell_data[name].append(mesh.cell_data[name][b][rows])
            cell_data["gmsh:geometrical"][-1] = np.full(len(rows), tag, dtype=np.int32)
            cell_data["cell_row"].append(rows.astype(np.int64))
            if block.dim == 1:
                dim_tags[block.data[rows].reshape(-1)] = (1, tag)
            elif tag > 1:
                free = dim_tags[block.data[rows].reshape(-1), 0] == 2
                dim_tags[block.data[rows].reshape(-1)[free]] = (2, tag)
    point_data["gmsh:dim_tags"] = dim_tags
    # meshio writes the nodes grouped by entity (in order within each), reads them back in
    # that order, but reads the node data in node order: each node's entity, as node data,
    # tells read_mesh how to put the points back in their rows.
    point_data["node_entity"] = dim_tags[:, 0] * 2**31 + dim_tags[:, 1]
    return meshio.Mesh(mesh.points, cells, point_data=point_data, cell_data=cell_data)


def write_mesh(
    path: str | os.PathLike[str],
    mesh: ConstrainedDelaunay,
    file_format: str | None = None,
    *,
    quadratic: bool = False,
) -> None:
    """Write ``mesh`` with meshio, in the format its extension says or ``file_format``
    (meshio's names: ``"gmsh"`` is Gmsh 4.1, ``"gmsh22"`` Gmsh 2.2, ``"vtu"``, ...). Gmsh
    files are binary (meshio's text writer spells numpy 2's numbers wrong)."""
    meshio = _meshio()
    out = to_meshio(mesh, quadratic)
    name = os.fspath(path)
    if file_format is None and name.endswith(".msh"):
        file_format = "gmsh"
    if file_format in ("gmsh", "gmsh22"):
        version = "2.2" if file_format == "gmsh22" else "4.1"
        meshio.gmsh.write(name, _gmsh_mesh(out, version), fmt_version=version, binary=True)
        return
    meshio.write(name, out, file_format=file_format)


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
    except (Exception, SystemExit) as exc:  # meshio raises ReadError, KeyError, ... or exits
        raise ValueError(f"{os.fspath(path)}: not a mesh meshio can read ({exc})") from None
    name = os.fspath(path)
    kinds = [block.type for block in mesh.cells]

    if not {"triangle", "triangle6"} & set(kinds):
        raise ValueError(f"{name}: holds no triangle cells (only {kinds})")
    n = len(mesh.points)
    triangles, triangle_data = _blocks(mesh, ("triangle", "triangle6"))
    lines, line_data = _blocks(mesh, ("line", "line3"))
    points, point_data = mesh.points[:, :2], dict(mesh.point_data)
    entity = point_data.pop("node_entity", None)
    if entity is not None:  # a Gmsh 4.1 file of ours: nodes in file order, back to their rows
        row = np.argsort(np.asarray(entity).reshape(-1), kind="stable")
        restored = np.empty_like(points)
        restored[row] = points
        points, triangles, lines = restored, row[triangles], row[lines]
    return MeshFile(
        _frozen(np.ascontiguousarray(points, dtype=np.float64)),
        _frozen(triangles.astype(np.int32)),
        _frozen(triangle_data("triangle_attributes", np.float64)),
        _frozen(triangle_data("gmsh:physical", np.int32)),
        _frozen(lines[:, :2].astype(np.int32)),
        _frozen(line_data("gmsh:physical", np.int32)),
        _frozen(np.asarray(point_data.get("point_markers", np.zeros(n)), dtype=np.int32)),
        _frozen(_point_attributes(point_data, n)),
    )


def _blocks(mesh: Any, types: tuple[str, ...]) -> tuple[NDArray[Any], Any]:
    """The cells of these types, all blocks together in their rows (``cell_row`` where the
    file has it), and a getter of their cell data by name (empty where the file has none)."""
    blocks = [b for b, block in enumerate(mesh.cells) if block.type in types]
    if not blocks:
        cells = np.zeros((0, 3 if types[0] == "triangle" else 2), dtype=np.int64)
    else:
        cells = np.concatenate([mesh.cells[b].data for b in blocks])
    rows = mesh.cell_data.get("cell_row")
    order = (
        np.argsort(np.concatenate([rows[b] for b in blocks]), kind="stable")
        if rows is not None and blocks
        else np.arange(len(cells))
    )

    def data(name: str, dtype: Any) -> NDArray[Any]:
        values = mesh.cell_data.get(name)
        if values is None or not blocks:
            return np.zeros(len(cells) if values is None else 0, dtype=dtype)
        joined = np.concatenate([np.asarray(values[b]).reshape(-1) for b in blocks])
        return joined[order].astype(dtype)

    return cells[order], data


def _point_attributes(point_data: dict[str, Any], n: int) -> NDArray[np.float64]:
    """The point attributes: one field (VTK) or a field per column (Gmsh)."""
    if "point_attributes" in point_data:
        return np.asarray(point_data["point_attributes"], dtype=np.float64).reshape(n, -1)
    columns: list[NDArray[np.float64]] = []
    while f"point_attributes:{len(columns)}" in point_data:
        columns.append(np.asarray(point_data[f"point_attributes:{len(columns)}"], np.float64))
    return np.stack(columns, axis=1).reshape(n, -1) if columns else np.zeros((n, 0))
