"""Proximity graphs from the Delaunay graph: Gabriel, relative neighbourhood, and the Euclidean
minimum spanning tree.

Each is a subgraph of the Delaunay graph, so each is found from its O(n) edges rather than from
all pairs: EMST ⊆ RNG ⊆ Gabriel ⊆ Delaunay.
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction
from typing import Any

import numpy as np
from numpy.typing import NDArray

from . import _core
from ._arrays import IndexArray, _frozen
from ._progress import ProgressArg
from ._proximity import Watch, scaled, triangulation
from .delaunay import Delaunay

__all__ = [
    "Graph",
    "SpanningTree",
    "delaunay_graph",
    "euclidean_mst",
    "gabriel_graph",
    "relative_neighborhood_graph",
]


@dataclass(frozen=True, eq=False)
class Graph:
    """An undirected graph on the input points, with edge lengths.

    Attributes
    ----------
    edges : ndarray of int32, shape (m, 2)
        Every edge once, lower index first, sorted lexicographically.
    lengths : ndarray of float64, shape (m,)
        The Euclidean length of each edge.
    npoints : int
        The number of points the graph is on (duplicates included, even without edges).
    """

    edges: IndexArray
    lengths: NDArray[np.float64]
    npoints: int

    def to_scipy_sparse(self) -> Any:
        """The symmetric (npoints, npoints) ``scipy.sparse.csr_array`` of edge lengths.

        Both ``[i, j]`` and ``[j, i]`` hold an edge's length, ready for
        :mod:`scipy.sparse.csgraph`; zero-length edges are stored as explicit zeros. Imports
        scipy only when called.

        Examples
        --------
        >>> import pydelaunay as pdl
        >>> pdl.gabriel_graph([[0, 0], [1, 0], [1, 1]]).to_scipy_sparse().toarray().tolist()
        [[0.0, 1.0, 0.0], [1.0, 0.0, 1.0], [0.0, 1.0, 0.0]]
        """
        import scipy.sparse  # type: ignore[import-untyped]

        i, j = self.edges[:, 0], self.edges[:, 1]
        rows, cols = np.concatenate([i, j]), np.concatenate([j, i])
        data = np.concatenate([self.lengths, self.lengths])
        shape = (self.npoints, self.npoints)
        return scipy.sparse.csr_array((data, (rows, cols)), shape=shape)


@dataclass(frozen=True, eq=False)
class SpanningTree(Graph):
    """A Euclidean minimum spanning tree: a :class:`Graph` whose edges are ordered shortest
    first (equal lengths by indices), the order Kruskal's algorithm adds them in, so the
    single-linkage clusters are what remains after dropping the last edges.

    Attributes
    ----------
    total_length : float
        The sum of the edge lengths.
    """

    @property
    def total_length(self) -> float:
        return float(self.lengths.sum())


def _lengths(tri: Delaunay, edges: IndexArray) -> NDArray[np.float64]:
    factor, pts = scaled(tri)
    d = pts[edges[:, 1]] - pts[edges[:, 0]]
    lengths: NDArray[np.float64] = np.hypot(d[:, 0], d[:, 1]) / factor
    return lengths


def _graph(tri: Delaunay, a: IndexArray, b: IndexArray) -> Graph:
    """The graph of the edges ``a[e]``-``b[e]``, ordered."""
    lo, hi = np.minimum(a, b), np.maximum(a, b)
    order = np.argsort(lo.astype(np.int64) * max(tri.npoints, 1) + hi)
    edges = _frozen(np.stack([lo[order], hi[order]], axis=1).astype(np.int32))
    return Graph(edges, _frozen(_lengths(tri, edges)), tri.npoints)


def delaunay_graph(points: Any) -> Graph:
    """The Delaunay graph of ``points`` (array_like (n, 2) or Delaunay); see
    :meth:`Delaunay.graph`."""
    tri = triangulation(points)
    return tri._cached("graph", lambda t: _graph(t, t.edges[:, 0], t.edges[:, 1]))


def gabriel_graph(points: Any) -> Graph:
    """The Gabriel graph: the edges pq whose closed diametral disk holds no other point.

    Decided exactly. A Delaunay edge is Gabriel when the vertices opposite it in its one or two
    triangles lie strictly outside its diametral circle: a point in that disk would put one of
    them there too (or break the empty-circle property). Points on the circle exclude the edge,
    so on a grid the diagonals of the squares are not Gabriel edges. For collinear points it is
    the chain along the line. Duplicates that are not kept have no edges.

    Parameters
    ----------
    points : array_like, shape (n, 2), or Delaunay
        The points, or a triangulation of them (reused, not rebuilt).

    Returns
    -------
    Graph

    Examples
    --------
    >>> import pydelaunay as pdl
    >>> square = [[0, 0], [1, 0], [1, 1], [0, 1]]
    >>> pdl.gabriel_graph(square).edges.tolist()
    [[0, 1], [0, 3], [1, 2], [2, 3]]
    """
    tri = triangulation(points)
    return tri._cached("gabriel_graph", _compute_gabriel)


def _compute_gabriel(tri: Delaunay) -> Graph:
    if tri.dimension < 2:
        return delaunay_graph(tri)
    s, nb = tri.simplices, tri.neighbors
    rows = np.arange(len(s), dtype=np.int32)
    # Each edge once, from the triangle that _compute_edges keeps it in.
    j, i = np.nonzero(nb < rows[:, None])
    a, b, opposite = s[j, (i + 1) % 3], s[j, (i + 2) % 3], s[j, i]
    other = nb[j, i]
    inner = np.flatnonzero(other >= 0)
    back = np.argmax(nb[other[inner]] == j[inner, None], axis=1)
    p = tri.points
    keep = _core.in_diametral_circle(p[a], p[b], p[opposite]) < 0
    far = s[other[inner], back]
    keep[inner] &= _core.in_diametral_circle(p[a[inner]], p[b[inner]], p[far]) < 0
    return _graph(tri, a[keep], b[keep])


def relative_neighborhood_graph(points: Any) -> Graph:
    """The relative neighbourhood graph: pq is an edge when no point r has
    ``max(|pr|, |qr|) < |pq|``.

    Found among the Gabriel edges (RNG ⊆ Gabriel): the points within |pq| of p form a
    connected subgraph of the Delaunay graph around p, so a search from p bounded by |pq|
    meets every r that could exclude pq. Decided exactly: distances are compared in double
    precision where rounding cannot change the answer, and the few near ties in rational
    arithmetic. For collinear points it is the chain along the line.

    Parameters
    ----------
    points : array_like, shape (n, 2), or Delaunay
        The points, or a triangulation of them (reused, not rebuilt).

    Returns
    -------
    Graph

    Examples
    --------
    >>> import pydelaunay as pdl
    >>> pdl.relative_neighborhood_graph([[0, 0], [2, 0], [1, 1.5]]).edges.tolist()
    [[0, 2], [1, 2]]
    """
    tri = triangulation(points)
    gabriel = gabriel_graph(tri)
    _, pts = scaled(tri)
    indptr, indices = tri.vertex_neighbor_vertices
    rng = _core.relative_neighborhood_graph(pts, indptr, indices, gabriel.edges)
    keep = rng.keep.view(bool)
    if len(rng.doubtful):  # near ties that rounding could decide either way: rare
        keep = keep.copy()
    for e, r in rng.doubtful.tolist():
        p, q = gabriel.edges[e]
        pq = _exact_squared_distance(tri.points[p], tri.points[q])
        if all(_exact_squared_distance(tri.points[r], tri.points[s]) < pq for s in (p, q)):
            keep[e] = False
    return Graph(_frozen(gabriel.edges[keep]), _frozen(gabriel.lengths[keep]), tri.npoints)


def _exact_squared_distance(a: NDArray[np.float64], b: NDArray[np.float64]) -> Fraction:
    dx = Fraction(float(a[0])) - Fraction(float(b[0]))
    dy = Fraction(float(a[1])) - Fraction(float(b[1]))
    return dx * dx + dy * dy


def euclidean_mst(points: Any, *, progress: ProgressArg = False) -> SpanningTree:
    """The Euclidean minimum spanning tree, from the Delaunay edges (EMST ⊆ Delaunay graph).

    Duplicates join the point kept in their place by zero-length edges, so the tree spans all
    n input points with n - 1 edges (none for fewer than two points). Where lengths tie, the
    tree is one of the minimum ones, the same for the same input. Borůvka's algorithm in the
    compiled core.

    Parameters
    ----------
    points : array_like, shape (n, 2), or Delaunay
        The points, or a triangulation of them (reused, not rebuilt).
    progress : bool or callable, optional
        Report progress: True shows a tqdm bar (a line on stderr without tqdm), a callable is
        called as ``progress(done, total)``, and an exception it raises stops the call. ``done``
        counts the points inserted when ``points`` are points (not a Delaunay), then the
        tree's edges found: ``total`` is 2n, or n for a Delaunay. Ctrl-C stops the call
        within milliseconds from the main thread, with or without it, and leaves a given
        Delaunay as it was.

    Returns
    -------
    SpanningTree
        ``edges`` shortest first, ``lengths``, ``total_length``.

    Examples
    --------
    >>> import pydelaunay as pdl
    >>> tree = pdl.euclidean_mst([[0, 0], [1, 0], [1, 2], [1, 0]])
    >>> tree.edges.tolist(), tree.total_length
    ([[1, 3], [0, 1], [1, 2]], 3.0)
    """
    watch = Watch.over(progress, points, "euclidean_mst", lambda n: n)
    with watch:
        tri = triangulation(watch.points, watch)
        factor, pts = scaled(tri)
        twins = np.flatnonzero(tri.vertex_of_point != np.arange(tri.npoints)).astype(np.int32)
        joins = np.stack([tri.vertex_of_point[twins], twins], axis=1)
        if tri.dimension == 2:  # without the edges that are longest in a triangle: half as many
            edges = _core.tree_candidates(
                pts, tri.simplices, tri.neighbors, check_interrupts=watch.check_interrupts
            )
        else:
            edges = tri.edges
        candidates = np.ascontiguousarray(np.concatenate([joins, edges]), dtype=np.int32)
        tree = _core.euclidean_mst(pts, candidates, watch.core(), watch.check_interrupts)
        lengths = tree.lengths if factor == 1.0 else _frozen(tree.lengths / factor)
        return SpanningTree(tree.edges, lengths, tri.npoints)
