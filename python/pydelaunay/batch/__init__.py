"""Batches of many small triangulations in one call: every core, no per-set Python overhead.

A batch is triangulated by a C++ thread pool without the GIL; each set goes through the very
core :class:`~pydelaunay.Delaunay` (or :func:`~pydelaunay.triangulate_polygon`) uses, so
``batch[i]`` equals the single triangulation of set ``i`` exactly, row order included, whatever
the number of workers. The results are flat ragged arrays (``simplices`` with
``simplex_offsets``, ...), and ``batch[i]`` is a light view into them.
"""

from .delaunay import DelaunayBatch, iter_triangulate_many, triangulate_many
from .polygons import PolygonBatch, PolygonMesh, triangulate_many_polygons

__all__ = [
    "DelaunayBatch",
    "PolygonBatch",
    "PolygonMesh",
    "iter_triangulate_many",
    "triangulate_many",
    "triangulate_many_polygons",
]
