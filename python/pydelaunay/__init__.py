"""pydelaunay: exact, fast 2D Delaunay triangulations for Python, over CGAL.

>>> import pydelaunay as pdl
>>> tri = pdl.Delaunay([[0, 0], [1, 0], [0, 1], [1, 1]])
>>> tri.dimension, len(tri.simplices)
(2, 2)

Meshes for solvers and files
----------------------------
ConstrainedDelaunay's point_markers, edge_markers, boundary_edges, triangle_attributes,
point_attributes, point_kind, point_segment, point_parameter, quadratic(), to_meshio(),
to_pyvista() (see ``pydelaunay.mesh_data``):

NO_INDEX, PointKind, BoundaryEdges, QuadraticMesh, MeshInput
    "No segment / no triangle" (an index no array accepts), where a point came from, the
    facets a solver needs, a 6-node mesh, the input's markers.
read_mesh, write_mesh, MeshFile
    Any format meshio writes (Gmsh 2.2 and 4.1, VTK, ...), markers and regions kept.

scipy's names
-------------
Modules imported on their own, whose names and conventions are scipy's (change the import):

``pydelaunay.interpolate``
    LinearNDInterpolator, NearestNDInterpolator and griddata in 2-D, on the exact
    triangulation, and NaturalNeighborInterpolator (Sibson's), which scipy has not
    (``from pydelaunay.interpolate import griddata``).
``pydelaunay.spatial``
    ConvexHull in 2-D, exact (``from pydelaunay.spatial import ConvexHull``).

Files
-----
Triangle's own file formats, read and written (``pydelaunay.triangle_files``):

read_node, read_poly, read_ele, read_edge, read_neigh, read_area
    Read a ``.node``, ``.poly``, ``.ele``, ``.edge`` (or ``.v.edge``), ``.neigh`` or ``.area``
    file (``read_area``: the per-triangle maximum areas, NaN for none).
write_node, write_poly, write_ele, write_edge, write_neigh, write_area
    Write one.
NodeFile, PolyFile, EleFile, EdgeFile, NeighFile
    What the readers return: frozen dataclasses of read-only arrays, indices 0-based.
"""

from ._core import CGALError
from .batch import (
    DelaunayBatch,
    PolygonBatch,
    iter_triangulate_many,
    triangulate_many,
    triangulate_many_polygons,
)
from .constrained import ConstrainedDelaunay, IntersectingConstraintsError, triangulate_polygon
from .delaunay import Delaunay
from .empty_circle import LargestEmptyCircle, largest_empty_circle
from .graphs import (
    Graph,
    SpanningTree,
    euclidean_mst,
    gabriel_graph,
    relative_neighborhood_graph,
)
from .mesh_data import NO_INDEX, BoundaryEdges, MeshInput, PointKind, QuadraticMesh
from .mesh_files import MeshFile, read_mesh, write_mesh
from .neighbors import knn, nearest_neighbors
from .predicates import incircle, orient2d
from .triangle_files import (
    EdgeFile,
    EleFile,
    NeighFile,
    NodeFile,
    PolyFile,
    read_area,
    read_edge,
    read_ele,
    read_neigh,
    read_node,
    read_poly,
    write_area,
    write_edge,
    write_ele,
    write_neigh,
    write_node,
    write_poly,
)
from .voronoi import Voronoi, VoronoiCells

__version__ = "0.1.0"

__all__ = [
    "NO_INDEX",
    "BoundaryEdges",
    "CGALError",
    "ConstrainedDelaunay",
    "Delaunay",
    "DelaunayBatch",
    "EdgeFile",
    "EleFile",
    "Graph",
    "IntersectingConstraintsError",
    "LargestEmptyCircle",
    "MeshFile",
    "MeshInput",
    "NeighFile",
    "NodeFile",
    "PointKind",
    "PolyFile",
    "PolygonBatch",
    "QuadraticMesh",
    "SpanningTree",
    "Voronoi",
    "VoronoiCells",
    "__version__",
    "euclidean_mst",
    "gabriel_graph",
    "incircle",
    "iter_triangulate_many",
    "knn",
    "largest_empty_circle",
    "nearest_neighbors",
    "orient2d",
    "read_area",
    "read_edge",
    "read_ele",
    "read_mesh",
    "read_neigh",
    "read_node",
    "read_poly",
    "relative_neighborhood_graph",
    "triangulate_many",
    "triangulate_many_polygons",
    "triangulate_polygon",
    "write_area",
    "write_edge",
    "write_ele",
    "write_mesh",
    "write_neigh",
    "write_node",
    "write_poly",
]
