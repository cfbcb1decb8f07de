"""pydelaunay: exact, fast 2D Delaunay triangulations for Python, over CGAL.

>>> import pydelaunay as pdl
>>> tri = pdl.Delaunay([[0, 0], [1, 0], [0, 1], [1, 1]])
>>> tri.dimension, len(tri.simplices)
(2, 2)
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
from .voronoi import Voronoi, VoronoiCells

__version__ = "0.1.0"

__all__ = [
    "NO_INDEX",
    "BoundaryEdges",
    "CGALError",
    "ConstrainedDelaunay",
    "Delaunay",
    "DelaunayBatch",
    "Graph",
    "IntersectingConstraintsError",
    "LargestEmptyCircle",
    "MeshFile",
    "MeshInput",
    "PointKind",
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
    "read_mesh",
    "relative_neighborhood_graph",
    "triangulate_many",
    "triangulate_many_polygons",
    "triangulate_polygon",
    "write_mesh",
]
