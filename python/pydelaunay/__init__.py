"""pydelaunay: exact, fast 2D Delaunay triangulations for Python, over CGAL.

>>> import pydelaunay as pdl
>>> tri = pdl.Delaunay([[0, 0], [1, 0], [0, 1], [1, 1]])
>>> tri.dimension, len(tri.simplices)
(2, 2)
"""

from ._core import CGALError
from .constrained import ConstrainedDelaunay, IntersectingConstraintsError, triangulate_polygon
from .delaunay import Delaunay
from .predicates import incircle, orient2d
from .voronoi import Voronoi, VoronoiCells

__version__ = "0.1.0"

__all__ = [
    "CGALError",
    "ConstrainedDelaunay",
    "Delaunay",
    "IntersectingConstraintsError",
    "Voronoi",
    "VoronoiCells",
    "__version__",
    "incircle",
    "orient2d",
    "triangulate_polygon",
]
