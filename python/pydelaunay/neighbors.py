"""Nearest neighbours by best-first search over the Delaunay graph.

The nearest neighbour of a point is one of its Delaunay neighbours, and its k-th nearest is a
Delaunay neighbour of one of the k - 1 nearer ones (for a query point too: from any point
further away, a Delaunay neighbour is strictly closer to the query). So a search from the
vertex nearest to each query, always expanding the nearest point seen so far, meets the
neighbours in order and looks at only a few dozen points.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from . import _core
from ._arrays import IndexArray, _frozen
from ._progress import ProgressArg
from ._proximity import (
    Watch,
    adjacency,
    chunked,
    duplicate_groups,
    gathered,
    reading,
    scaled,
    triangulation,
)
from ._validation import ArgumentTypeError, as_count, as_points
from .delaunay import Delaunay

__all__ = ["knn", "nearest_neighbors"]


def nearest_neighbors(points: Any) -> tuple[IndexArray, NDArray[np.float64]]:
    """The nearest other point of each point, and its distance.

    Parameters
    ----------
    points : array_like, shape (n, 2), or Delaunay
        The points, or a triangulation of them (reused, not rebuilt).

    Returns
    -------
    index : ndarray of int32, shape (n,)
        The nearest other point; on ties the lowest index. A duplicate's nearest point is its
        twin, at distance 0. -1 when there is no other point.

        Found among the Delaunay neighbours (and twins), which include every exactly nearest
        point; ties are decided on the computed distances. A farther point whose distance
        merely rounds to the same double (1 + 1e-17 against 1) is not a tie unless it is a
        Delaunay neighbour too. :func:`knn` with ``k=1`` looks at those as well, and is
        several times slower.
    distance : ndarray of float64, shape (n,)
        The Euclidean distance to it (``inf`` where ``index`` is -1).

    Examples
    --------
    >>> import pydelaunay as pdl
    >>> index, distance = pdl.nearest_neighbors([[0, 0], [1, 0], [3, 0], [3, 0]])
    >>> index.tolist(), distance.tolist()
    ([1, 0, 3, 2], [1.0, 1.0, 0.0, 0.0])
    """
    tri = triangulation(points)
    factor, pts = scaled(tri)
    if tri.dimension == 2:  # straight from the triangles: building the edge list costs as much
        nearest = _core.nearest_by_triangles(pts, tri.simplices, tri.neighbors)
    else:
        nearest = _core.nearest_by_edges(pts, tri.edges)
    index, distance = nearest.indices, nearest.distances
    if factor != 1.0:
        distance = _frozen(distance / factor)
    # Duplicates are not in the Delaunay graph: a twin's nearest point is the one kept in its
    # place (the group's lowest index), and the kept one's nearest is its lowest twin, unless
    # a Delaunay neighbour with a lower index is at distance 0 too (a subnormal difference
    # whose square underflows).
    twins = np.flatnonzero(tri.vertex_of_point != np.arange(tri.npoints)).astype(np.int32)
    if len(twins) == 0:
        return index, distance
    index, distance = index.copy(), distance.copy()  # the core's results are read-only
    kept = tri.vertex_of_point[twins]
    groups, first_twin = np.unique(kept, return_index=True)
    for points_at, twin in ((twins, kept), (groups, twins[first_twin])):
        v = tri.vertex_of_point[points_at]
        better = (distance[v] > 0) | (index[v] > twin)
        index[points_at] = np.where(better, twin, index[v])
        distance[points_at] = np.where(better, 0.0, distance[v])
    return _frozen(index), _frozen(distance)


def knn(
    points: Any, k: int, queries: Any = None, *, progress: ProgressArg = False
) -> tuple[IndexArray, NDArray[np.float64]]:
    """The k nearest points of each point, or of each query point.

    Parameters
    ----------
    points : array_like, shape (n, 2), or Delaunay
        The points, or a triangulation of them (reused, not rebuilt).
    k : int
        How many neighbours: at least 1 and at most the number of points n (duplicates
        count, as in :class:`scipy.spatial.cKDTree`).
    queries : array_like, shape (q, 2), optional
        Query points. Without them each input point is a query and is not its own neighbour.
    progress : bool or callable, optional
        Report progress: True shows a tqdm bar (a line on stderr without tqdm), a callable is
        called as ``progress(done, total)``, and an exception it raises stops the call. ``done``
        counts the points inserted when ``points`` are points (not a Delaunay), then the
        queries answered: ``total`` is n + q, or q for a Delaunay (q = n without queries).
        Ctrl-C stops the call within milliseconds from the main thread, with or without it,
        and leaves a given Delaunay as it was.

    Returns
    -------
    indices : ndarray of int32, shape (n, k) or (q, k)
        Nearest first; equal distances in ascending index order. Duplicates count as separate
        points (as in :class:`scipy.spatial.cKDTree`). Where fewer than k points are there
        to find (k = n without queries: a point is not its own neighbour), the row ends in -1
        (where cKDTree gives n).
    distances : ndarray of float64, same shape
        The Euclidean distances (``inf`` where ``indices`` is -1).

    Examples
    --------
    >>> import pydelaunay as pdl
    >>> pts = [[0, 0], [1, 0], [0, 2], [3, 0]]
    >>> indices, distances = pdl.knn(pts, 2)
    >>> indices.tolist()
    [[1, 2], [0, 3], [0, 1], [1, 0]]
    >>> pdl.knn(pts, 1, queries=[[2.9, 0.1]])[0].tolist()
    [[3]]
    """
    xi = None if queries is None else as_points(queries, "queries")
    watch = Watch.over(progress, points, "knn", lambda n: n if xi is None else len(xi))
    with watch, reading(watch.points, watch) as tri:  # the start vertices come from its core
        return _knn(tri, k, xi, watch)


def _knn(
    tri: Delaunay, k: Any, xi: NDArray[np.float64] | None, watch: Watch
) -> tuple[IndexArray, NDArray[np.float64]]:
    k = _checked_k(k, tri)
    if xi is None:
        return _self_search(tri, k, watch)
    factor, pts = scaled(tri, xi)
    start = chunked(lambda part: tri._with_core(lambda core: core.nearest_vertex(part)), xi)
    order = _core.spatial_order(xi, check_interrupts=watch.check_interrupts)
    return _search(
        tri, pts, factor, np.ascontiguousarray(xi * factor), start, None, k, order, watch
    )


def _checked_k(k: Any, tri: Delaunay) -> int:
    n = tri.npoints
    try:
        value = as_count(k, "k", minimum=1, maximum=max(n, 1))
    except ValueError as exc:
        if isinstance(exc, TypeError):
            raise ArgumentTypeError(f"k must be an integer, got {k!r}") from None
        raise ValueError(
            f"k must be at least 1 and at most the number of points ({n}), got {k!r}"
        ) from None
    if n == 0:
        raise ValueError("k must be at least 1 and at most the number of points (0): no points")
    return value


def _self_search(tri: Delaunay, k: int, watch: Watch) -> tuple[IndexArray, NDArray[np.float64]]:
    factor, pts = scaled(tri)
    order = tri._cached(
        "spatial_order",
        lambda t: _frozen(_core.spatial_order(t.points, check_interrupts=watch.check_interrupts)),
    )
    if tri.dimension == 2 and tri.npoints == len(tri.vertices):
        return _spatial_self_search(tri, pts, factor, order, k, watch)
    self_index = np.arange(tri.npoints, dtype=np.int32)
    return _search(tri, pts, factor, pts, tri.vertex_of_point, self_index, k, order, watch)


def _spatial_self_search(
    tri: Delaunay,
    pts: NDArray[np.float64],
    factor: float,
    order: IndexArray,
    k: int,
    watch: Watch | None = None,
) -> tuple[IndexArray, NDArray[np.float64]]:
    """k-NN of every point (no duplicates) over the graph renumbered in ``order`` (space order):
    the search then reads the graph and the coordinates where it read them last, about twice
    as fast at 1M points. The core reports, and breaks ties by, the input indices (``labels``),
    and answers each query in its own row, so the results are those of the plain search."""
    watch = watch or Watch()
    new_index = np.empty(tri.npoints, dtype=np.int32)
    new_index[order] = np.arange(tri.npoints, dtype=np.int32)
    graph = _core.triangle_adjacency(
        gathered(new_index, tri.simplices),
        tri.neighbors,
        tri.npoints,
        check_interrupts=watch.check_interrupts,
    )
    found = _core.knn(
        gathered(pts, order),
        graph.indptr,
        graph.indices,
        None,
        None,
        pts,
        new_index,
        new_index,
        order,
        k,
        order,
        watch.core(),
        watch.check_interrupts,
    )
    return _unscaled(found, k, factor)


def _search(
    tri: Delaunay,
    pts: NDArray[np.float64],
    factor: float,
    queries: NDArray[np.float64],
    start: IndexArray,
    exclude: IndexArray | None,
    k: int,
    order: IndexArray | None = None,
    watch: Watch | None = None,
) -> tuple[IndexArray, NDArray[np.float64]]:
    """The k nearest points of the (scaled) queries, answered in ``order``; distances unscaled
    (``watch``: silent by default)."""
    watch = watch or Watch()
    indptr, indices = adjacency(tri)
    group_indptr: IndexArray | None = None
    group_indices: IndexArray | None = None
    if tri.npoints > len(tri.vertices):  # duplicates: each kept vertex stands for its group
        group_indptr, group_indices = duplicate_groups(tri)
    found = _core.knn(
        pts,
        indptr,
        indices,
        group_indptr,
        group_indices,
        queries,
        start,
        exclude,
        order,
        k,
        None,
        watch.core(),
        watch.check_interrupts,
    )
    return _unscaled(found, k, factor)


def _unscaled(
    found: _core.KnnResult, k: int, factor: float
) -> tuple[IndexArray, NDArray[np.float64]]:
    """The core's (q * k,) rows as (q, k) indices and distances, in the points' own units."""
    index, distance = found.indices.reshape(-1, k), found.distances.reshape(-1, k)
    return index, distance if factor == 1.0 else _frozen(distance / factor)
