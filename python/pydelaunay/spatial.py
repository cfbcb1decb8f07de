"""scipy.spatial's 2-D names on pydelaunay's exact triangulation: change the import.

>>> from pydelaunay.spatial import ConvexHull
>>> hull = ConvexHull([[0, 0], [2, 0], [2, 2], [0, 2], [1, 0], [1, 1]])
>>> hull.vertices, hull.area, hull.volume
(array([0, 1, 2, 3], dtype=int32), 8.0, 4.0)

ConvexHull
    scipy.spatial.ConvexHull in 2-D: ``vertices`` counter-clockwise, ``simplices`` (the hull
    edges), ``neighbors``, ``equations``, ``area`` (the perimeter) and ``volume`` (the area),
    decided exactly; ``add_points`` and ``close`` with ``incremental=True``. scipy's
    ``convex_hull_plot_2d`` draws it.

What differs from scipy: a point is a hull vertex when it is a corner, decided exactly (Qhull
decides in floating point, and may drop a corner within rounding of its neighbours' edge, or
keep one); of duplicated corners, the lowest index is the vertex; collinear input (or fewer than
three distinct points) has a defined hull instead of raising QhullError: its two extreme points
(or its one point), with edges to and fro, a zero ``volume`` and ``area`` twice its length.
``qhull_options`` have no meaning for an exact hull: accepted and ignored, with a warning once.

scipy.spatial's ``Delaunay``, ``Voronoi`` and ``cKDTree`` are not here yet: pydelaunay's own
:class:`~pydelaunay.Delaunay` and :class:`~pydelaunay.Voronoi` have their own conventions.
"""

from __future__ import annotations

import warnings
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ._arrays import IndexArray, _frozen
from ._validation import as_points
from .delaunay import Delaunay
from .predicates import orient2d

__all__ = ["ConvexHull"]

_warned_options = False


def _warn_options(qhull_options: str | None) -> None:
    """One warning per process that qhull_options mean nothing here."""
    global _warned_options
    if qhull_options and not _warned_options:
        _warned_options = True
        warnings.warn(
            f"qhull_options={qhull_options!r} ignored: pydelaunay's hull is exact, and has no "
            "Qhull options",
            UserWarning,
            stacklevel=3,
        )


class ConvexHull:
    """The convex hull of 2-D points: scipy.spatial.ConvexHull's interface.

    Parameters
    ----------
    points : array_like, shape (n, 2)
        Finite coordinates.
    incremental : bool, optional
        Allow :meth:`add_points`.
    qhull_options : str, optional
        Accepted for scipy's signature and ignored (with a warning once).

    Attributes
    ----------
    points : ndarray of float64, shape (n, 2)
    vertices : ndarray of int32, shape (h,)
        The corners, counter-clockwise, from the lowest index.
    simplices : ndarray of int32, shape (h, 2)
        The hull edges, ``(vertices[i], vertices[i + 1])``.
    neighbors : ndarray of int32, shape (h, 2)
        ``neighbors[i, j]``: the edge at the other end of ``simplices[i, 1 - j]``, i.e. the one
        opposite ``simplices[i, j]`` (scipy's convention).
    equations : ndarray of float64, shape (h, 3)
        Per edge, its outward unit normal and offset: ``equations[:, :2] @ x + equations[:, 2]``
        is at most 0 (to rounding) for every point x of the hull.
    area, volume : float
        In 2-D, the perimeter and the enclosed area.
    coplanar : ndarray of int32, shape (0, 3)
        Empty, as scipy's without its ``Qc`` option.
    good : None
        As scipy's without ``QG``.

    Examples
    --------
    >>> import numpy as np
    >>> rng = np.random.default_rng(0)
    >>> hull = ConvexHull(rng.random((1000, 2)), incremental=True)
    >>> hull.add_points([[2.0, 2.0]])
    >>> bool(1000 in hull.vertices), hull.npoints
    (True, 1001)
    """

    def __init__(
        self, points: Any, incremental: bool = False, qhull_options: str | None = None
    ) -> None:
        _warn_options(qhull_options)
        self._incremental = bool(incremental)
        self._closed = False
        self._build(as_points(points, "points"))

    def _build(self, points: NDArray[np.float64]) -> None:
        if len(points) == 0:
            raise ValueError("points must hold at least one point, got none")
        self.points: NDArray[np.float64] = _frozen(points)
        loop = Delaunay(points).hull_vertices
        self.vertices: IndexArray = _frozen(_corners(points, loop))
        h = len(self.vertices)
        nxt = np.roll(self.vertices, -1)
        self.simplices: IndexArray = _frozen(np.stack([self.vertices, nxt], axis=1))
        rows = np.arange(h, dtype=np.int32)
        # Opposite simplices[i, 0] is the edge at simplices[i, 1]: the next one; and back.
        self.neighbors: IndexArray = _frozen(
            np.stack([np.roll(rows, -1), np.roll(rows, 1)], axis=1).astype(np.int32)
        )
        a, b = points[self.vertices], points[nxt]
        d = b - a
        length = np.hypot(d[:, 0], d[:, 1])
        with np.errstate(invalid="ignore", divide="ignore"):
            normal = np.column_stack([d[:, 1], -d[:, 0]]) / length[:, None]
        normal[length == 0] = 0.0  # a single point: no direction
        self.equations: NDArray[np.float64] = _frozen(
            np.column_stack([normal, -(normal * a).sum(axis=1)])
        )
        self.area = float(length.sum())
        self.volume = float(0.5 * (a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]).sum()) if h > 2 else 0.0
        self.coplanar: IndexArray = _frozen(np.empty((0, 3), dtype=np.int32))
        self.good = None

    @property
    def ndim(self) -> int:
        return 2

    @property
    def npoints(self) -> int:
        return len(self.points)

    @property
    def nsimplex(self) -> int:
        return len(self.simplices)

    @property
    def min_bound(self) -> NDArray[np.float64]:
        bound: NDArray[np.float64] = self.points.min(axis=0)
        return bound

    @property
    def max_bound(self) -> NDArray[np.float64]:
        bound: NDArray[np.float64] = self.points.max(axis=0)
        return bound

    def add_points(self, points: Any, restart: bool = False) -> None:
        """Add points (only with ``incremental=True``, before :meth:`close`); the hull is that
        of all the points given so far. ``restart`` is accepted (the hull is rebuilt exactly
        either way)."""
        if not self._incremental:
            raise RuntimeError("add_points: the hull was not built with incremental=True")
        if self._closed:
            raise RuntimeError("add_points: the hull is closed")
        new = as_points(points, "points")
        self._build(np.concatenate([self.points, new]))

    def close(self) -> None:
        """Finish incremental processing: no more :meth:`add_points`."""
        self._closed = True

    def __repr__(self) -> str:
        return f"ConvexHull({self.npoints} points, {len(self.vertices)} vertices)"


def _corners(points: NDArray[np.float64], loop: IndexArray) -> IndexArray:
    """The counter-clockwise hull loop's corners: its vertices that do not lie between their
    neighbours on the loop (exact orientation). The loop has each point once (a duplicate is
    its lowest index: the triangulation's vertex). Collinear input (whose loop runs along the
    line) keeps its two ends."""
    if len(loop) < 3:
        return loop.astype(np.int32)
    p = points[loop]
    turn = orient2d(np.roll(p, 1, axis=0), p, np.roll(p, -1, axis=0))
    corners = loop[turn != 0]
    if len(corners) == 0:  # all on a line: its two extreme points
        order = np.lexsort((p[:, 1], p[:, 0]))
        return loop[[order[0], order[-1]]].astype(np.int32)
    first: IndexArray = np.roll(corners, -int(np.argmin(corners))).astype(np.int32)
    return first
