"""The largest empty circle: the biggest circle free of input points whose centre lies in the
convex hull, or in a polygon with holes.

The distance to the nearest point is, in each Voronoi cell, the distance to one point: convex,
so over a cell clipped to the domain it peaks at a corner of the clipped cell. The corners are
Voronoi vertices (the circumcentres of the Delaunay triangles) inside the domain, the points
where Voronoi edges cross the domain's boundary, and the domain's own corners. The crossings
are found by walking each boundary edge through the cells it passes (in the compiled core).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from . import _core
from ._arrays import IndexArray, _frozen
from ._polygons import PolygonDomain, polygon_domain
from ._progress import ProgressArg
from ._proximity import Box, Watch, bounds, chunked, point_bounds, reading, scaled
from .delaunay import Delaunay

__all__ = ["LargestEmptyCircle", "largest_empty_circle"]

#: Points this much further than the radius (relatively) still count as on the circle: the
#: centre is rounded, so cocircular points are at distances a few ulps apart.
ON_CIRCLE = 1e-10

#: The largest circumcircles are checked against the domain this many at a time at first.
BATCH = 64


@dataclass(frozen=True, eq=False)
class LargestEmptyCircle:
    """A largest empty circle.

    Attributes
    ----------
    center : ndarray of float64, shape (2,)
    radius : float
    sites : ndarray of int32
        The input points on the circle (duplicates included), ascending.
    """

    center: NDArray[np.float64]
    radius: float
    sites: IndexArray


def largest_empty_circle(
    points: Any, within: Any = None, *, progress: ProgressArg = False
) -> LargestEmptyCircle:
    """The largest circle with no input point inside, centred in the hull or in ``within``.

    Parameters
    ----------
    points : array_like, shape (n, 2), or Delaunay
        The points (at least one), or a triangulation of them (reused, not rebuilt).
    within : optional
        Where the centre may lie. None: the convex hull of the points (a segment for collinear
        points, the point itself for one distinct point). Otherwise a polygon with holes: a
        shapely Polygon or MultiPolygon, a ring as array_like (k, 2), or a sequence of rings
        whose first is the exterior and the rest holes. The points may lie anywhere.
        Self-intersecting rings, and rings that are no valid polygon (as
        :func:`~pydelaunay.triangulate_polygon` checks them), are a ValueError.
    progress : bool or callable, optional
        Report progress: True shows a tqdm bar (a line on stderr without tqdm), a callable is
        called as ``progress(done, total)``, and an exception it raises stops the call. ``done``
        counts the points inserted when ``points`` are points (not a Delaunay), then the
        triangles' circumcircles computed, scaled to n: ``total`` is 2n, or n for a Delaunay.
        Ctrl-C stops the call within milliseconds from the main thread, with or without it,
        and leaves a given Delaunay as it was.

    Returns
    -------
    LargestEmptyCircle
        ``center``, ``radius`` and the ``sites`` on the circle. Among equal radii one circle
        is chosen. The radius is the distance from the centre as rounded to its nearest point,
        so the circle's interior holds no input point.

    Examples
    --------
    >>> import pydelaunay as pdl
    >>> square = [[0, 0], [2, 0], [2, 2], [0, 2]]
    >>> circle = pdl.largest_empty_circle(square)
    >>> circle.center.tolist(), round(circle.radius, 12), circle.sites.tolist()
    ([1.0, 1.0], 1.414213562373, [0, 1, 2, 3])
    >>> pdl.largest_empty_circle(square, within=[[0, 0], [4, 0], [4, 4], [0, 4]]).center.tolist()
    [4.0, 4.0]
    """
    watch = Watch.over(progress, points, "largest_empty_circle", lambda n: n)
    with watch, reading(watch.points, watch) as tri:  # its core finds the nearest vertices
        return _largest_empty_circle(tri, within, watch)


def _largest_empty_circle(tri: Delaunay, within: Any, watch: Watch) -> LargestEmptyCircle:
    if tri.npoints == 0:
        raise ValueError("points must have at least one point")
    if within is None:
        if tri.dimension == 0:
            return _circle(tri, tri.points[0])
        segments, corners = tri.convex_hull, tri.points
        start = segments[:, 0]
        contains: Callable[[NDArray[np.float64]], NDArray[np.bool_]] = _in(tri)
    else:
        domain = polygon_domain(within, "within")
        segments, corners = domain.constraint_edges, domain.points
        start = chunked(tri.nearest_vertex, np.ascontiguousarray(corners[segments[:, 0]]))
        contains = _in(domain)
    a, b = corners[segments[:, 0]], corners[segments[:, 1]]
    center, radius = _on_boundary(tri, a, b, start, watch)
    if tri.dimension == 2:
        box = point_bounds(tri) if within is None else bounds(corners)
        center, radius = _at_voronoi_vertex(tri, box, contains, center, radius, watch)
    return _circle(tri, center)


def _in(domain: Delaunay | PolygonDomain) -> Callable[[NDArray[np.float64]], NDArray[Any]]:
    return lambda xy: domain.find_simplex(xy) >= 0


def _on_boundary(
    tri: Delaunay, a: NDArray[np.float64], b: NDArray[np.float64], start: IndexArray, watch: Watch
) -> tuple[NDArray[np.float64], float]:
    """The best centre on the boundary segments a-b: a corner or a crossing of a Voronoi edge."""
    factor, pts = scaled(tri, a, b)
    if tri.dimension == 2:  # the core turns around vertices in the triangles
        indptr = indices = np.zeros(1, dtype=np.int32)
    else:
        indptr, indices = tri.vertex_neighbor_vertices
    crossings = _core.voronoi_crossings(
        pts,
        tri.simplices,
        tri.neighbors,
        indptr,
        indices,
        np.ascontiguousarray(a * factor),
        np.ascontiguousarray(b * factor),
        np.ascontiguousarray(start, dtype=np.int32),
        check_interrupts=watch.check_interrupts,
    )
    xy, radius = crossings.centers, crossings.radii
    # Segments may run either way round a corner: a corner that starts none is an end.
    ends = np.ascontiguousarray(b)
    nearest = chunked(tri.nearest_vertex, ends)
    gap = (ends - tri.points[nearest]) * factor
    xy = np.concatenate([xy / factor, ends])
    radius = np.concatenate([radius, np.hypot(gap[:, 0], gap[:, 1])]) / factor
    best = int(np.argmax(radius))
    return xy[best], float(radius[best])


def _at_voronoi_vertex(
    tri: Delaunay,
    box: Box | None,
    contains: Callable[[NDArray[np.float64]], NDArray[np.bool_]],
    center: NDArray[np.float64],
    radius: float,
    watch: Watch,
) -> tuple[NDArray[np.float64], float]:
    """The largest circumcircle centred in the domain, if it beats ``radius``.

    Only the largest few need a point location: they are checked in growing batches.
    """
    if box is None:
        return center, radius
    factor, pts = scaled(tri)
    per_triangle = tri.npoints / max(tri.nsimplex, 1)  # reported as a share of the points
    circles = _core.circumcircles(
        pts, tri.simplices, watch.core(per_item=per_triangle), watch.check_interrupts
    )
    cc, r = circles.centers, circles.radii
    if factor != 1.0:
        cc, r = cc / factor, r / factor
    # Outside the domain's box is outside the domain: that rules out the huge circles of the
    # slivers along the hull without a point location (and a rounded sliver's inf).
    lo, hi = box
    in_box = (cc[:, 0] >= lo[0]) & (cc[:, 0] <= hi[0]) & (cc[:, 1] >= lo[1]) & (cc[:, 1] <= hi[1])
    left = np.flatnonzero(in_box & (r > radius))
    batch = BATCH
    while len(left):
        if len(left) > batch:
            split = np.argpartition(-r[left], batch)
            top, left = left[split[:batch]], left[split[batch:]]
        else:
            top, left = left, left[:0]
        inside = top[contains(cc[top])]
        if len(inside):
            best = inside[np.argmax(r[inside])]
            return cc[best], float(r[best])
        batch *= 4
    return center, radius


def _circle(tri: Delaunay, center: NDArray[np.float64]) -> LargestEmptyCircle:
    """The circle about ``center`` through its nearest input points.

    The radius is measured from the centre as rounded, so that the circle is empty. One pass
    over the points: cheaper than the adjacency a graph search would need.
    """
    xy = np.asarray(center, dtype=np.float64).reshape(1, 2)
    factor, pts = scaled(tri, xy)
    gap = pts - xy * factor
    distance = np.hypot(gap[:, 0], gap[:, 1])
    radius = float(distance.min())
    sites = np.flatnonzero(distance <= radius * (1 + ON_CIRCLE)).astype(np.int32)
    return LargestEmptyCircle(_frozen(xy[0].copy()), radius / factor, _frozen(sites))
