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
from .predicates import incircle, orient2d

__version__ = "0.1.0"

__all__ = [
    "CGALError",
    "ConstrainedDelaunay",
    "Delaunay",
    "DelaunayBatch",
    "IntersectingConstraintsError",
    "PolygonBatch",
    "__version__",
    "incircle",
    "iter_triangulate_many",
    "orient2d",
    "triangulate_many",
    "triangulate_many_polygons",
    "triangulate_polygon",
]
