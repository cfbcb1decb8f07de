"""`Delaunay`: the exact 2D Delaunay triangulation of a point set."""

from __future__ import annotations

import contextlib
import threading
from collections.abc import Iterator
from typing import Any, Callable, TypeVar

import numpy as np
from numpy.typing import NDArray

from . import _core
from ._arrays import IndexArray, _frozen, _query_points
from ._core import DelaunayCore
from ._progress import Progress, ProgressArg, on_main_thread
from ._validation import as_int, as_points, state_field

__all__ = ["Delaunay"]

T = TypeVar("T")


class Delaunay:
    """Delaunay triangulation of points in the plane, computed with CGAL's exact predicates.

    Every triangle's circumcircle is empty of other points, decided exactly: the result is a
    valid Delaunay triangulation for any finite input, including grids (many cocircular
    points), duplicates, near-collinear slivers, and coordinates offset by 1e15 or scaled by
    1e-300 or 1e200.

    Parameters
    ----------
    points : array_like, shape (n, 2)
        Coordinates of the points. Any finite real values.
    progress : bool or callable, optional
        Report progress while inserting (every 65,536 points): True shows a tqdm bar (a line on
        stderr without tqdm), a callable is called as ``progress(done, total)``. Ctrl-C stops
        the work within one report interval from the main thread, with or without it.

    Attributes
    ----------
    points : ndarray of float64, shape (n, 2)
        The input points, in input order: a read-only view of ``points`` itself when that is
        already a C-contiguous float64 array (no copy is made, as in scipy.spatial), so do
        not modify the input afterwards.
    simplices : ndarray of int32, shape (m, 3)
        Triangles as indices into ``points``, each counter-clockwise. Rows are in a spatially
        coherent order (neighbouring triangles mostly get nearby rows), deterministic for
        given input.
    neighbors : ndarray of int32, shape (m, 3)
        ``neighbors[j, i]`` is the triangle opposite ``simplices[j, i]``, -1 on the hull.
    dimension : int
        2 for a proper triangulation, 1 when all points are collinear, 0 for a single distinct
        point, -1 for no points. Below 2 there are no simplices; ``edges`` follow the line.
    vertex_of_point : ndarray of int32, shape (n,)
        For each input point the index of the point kept in its place: itself, or for an exact
        duplicate the lowest index with the same coordinates. Only kept points are vertices.

    Notes
    -----
    Queries (:meth:`find_simplex`, :meth:`nearest_vertex`) release the GIL and may run from
    several threads at once on one object; :meth:`insert` waits for running queries.

    Examples
    --------
    >>> import numpy as np
    >>> import pydelaunay as pdl
    >>> tri = pdl.Delaunay([[0, 0], [1, 0], [0, 1], [1, 1], [0.5, 0.4]])
    >>> tri.simplices.shape
    (4, 3)
    >>> tri.find_simplex([[0.5, 0.1], [2.0, 2.0]]) >= 0
    array([ True, False])
    >>> tri.hull_vertices
    array([0, 1, 3, 2], dtype=int32)
    """

    def __init__(self, points: Any, *, progress: ProgressArg = False) -> None:
        pts = as_points(points)
        self._start()
        self.insert(pts, progress=progress)

    @classmethod
    def _from_arrays(
        cls,
        points: NDArray[np.float64],
        vertex_of_point: IndexArray,
        simplices: IndexArray,
        neighbors: IndexArray,
        hull_loop: IndexArray,
        dimension: int,
        *,
        core: DelaunayCore | None = None,
        batch_ends: list[int] | None = None,
    ) -> Delaunay:
        """The triangulation of ``points`` that these arrays describe, used as they are (made
        read-only, not copied): ``hull_loop`` as ``FaceArrays.hull_loop`` gives it, and the
        points inserted in batches ending at ``batch_ends`` (one batch by default).

        ``core`` is the triangulation they came from; without it, the first query builds it
        again by inserting the same batches (deterministically the very same triangulation).
        """
        state = _State(
            points,
            vertex_of_point,
            simplices,
            neighbors,
            hull_loop,
            dimension,
            (len(points),) if batch_ends is None else tuple(batch_ends),
        )
        tri = object.__new__(cls)
        tri._state, tri._home = state, _Home(core, state)
        return tri

    # -- construction ---------------------------------------------------------------------
    #
    # All that describes the triangulation is one immutable _State, which insert() replaces
    # in one assignment: whoever reads self._state once sees arrays that belong together. The
    # CGAL triangulation is modified in place, so it lives in the _Home that the object shares
    # with its snapshots, with the state it holds, under a read-write lock: insert() writes,
    # queries read, and a query answers for a state only while the core holds that state.

    #: True for the snapshots that readers take: their state never changes.
    _is_snapshot = False

    def _start(self) -> None:
        """No points yet."""
        empty = np.empty(0, dtype=np.int32)
        state = _State(
            np.empty((0, 2)), empty, empty.reshape(0, 3), empty.reshape(0, 3), empty, -1, ()
        )
        self._state, self._home = state, _Home(DelaunayCore(), state)

    def _snapshot(self) -> Delaunay:
        """This triangulation as it is now, unchanged by later insertions (itself for a
        snapshot): what every reader reads, so that its arrays and its core queries agree."""
        if self._is_snapshot:
            return self
        snap = object.__new__(_Snapshot)
        snap._state, snap._home = self._state, self._home
        return snap

    @property
    def _built_core(self) -> DelaunayCore | None:
        """The CGAL triangulation of this state, if there is one (none until the first query of
        a triangulation from arrays)."""
        home = self._home
        return home.core if home.core_state is self._state else None

    def _with_core(self, query: Callable[[DelaunayCore], T]) -> T:
        """``query`` run on a CGAL triangulation that holds exactly this object's state."""
        state, home = self._state, self._home
        with home.lock.read():  # no insert() meanwhile
            if home.core_state is state:
                return query(home.core)  # type: ignore[arg-type]
            core = _replayed(state)
            if home.current is state:  # kept for the next queries (core first: see above)
                home.core, home.core_state = core, state
            elif self._is_snapshot:  # a state the object has moved on from: its own core
                self._home = _Home(core, state)
            return query(core)

    @contextlib.contextmanager
    def _reading(self) -> Iterator[Delaunay]:
        """A snapshot of the current state, with insert() held off until the block ends: for
        readers that query the core as well as read the arrays, so that the core still holds
        the snapshot's state when they query it."""
        with self._home.lock.read():
            yield self._snapshot()

    def insert(self, points: Any, *, progress: ProgressArg = False) -> None:
        """Insert more points into the triangulation.

        Existing point indices stay valid; the new points get indices ``npoints``,
        ``npoints + 1``, ... in their input order. ``simplices`` and ``neighbors`` are
        recomputed (triangle rows are renumbered). ``progress`` is as for the constructor. If
        the insertion is interrupted (Ctrl-C), the object is left as it was before the call.

        Examples
        --------
        >>> import pydelaunay as pdl
        >>> tri = pdl.Delaunay([[0, 0], [1, 0], [0, 1]])
        >>> tri.insert([[1, 1]])
        >>> tri.npoints, len(tri.simplices)
        (4, 2)
        """
        pts = as_points(points)
        if self._is_snapshot:
            raise TypeError("a snapshot of a triangulation cannot be inserted into")
        home = self._home
        with home.lock.write():
            state = self._state
            core = home.core if home.core_state is state else None
            home.core = home.core_state = None  # until the insertion is through
            if core is None:
                core = _replayed(state)
            n = len(state.points)
            with Progress(progress, len(pts), "Delaunay", rising=True) as report:
                faces = core.insert(pts, n, report if report.enabled else None, on_main_thread())
            vertex_of_point = faces.vertex_of_point
            if n:
                pts = np.concatenate([state.points, pts])
                vertex_of_point = np.concatenate([state.vertex_of_point, vertex_of_point])
            new = _State(
                pts.view(),
                vertex_of_point,
                faces.simplices,
                faces.neighbors,
                faces.hull_loop,
                core.dimension,
                (*state.batch_ends, len(pts)),
            )
            home.core, home.core_state, home.current = core, new, new
            self._state = new

    # -- pickling and copying -------------------------------------------------------------

    def __getstate__(self) -> dict[str, Any]:
        state = self._state
        return {"points": state.points, "batch_ends": list(state.batch_ends)}

    def __setstate__(self, state: dict[str, Any]) -> None:
        # The insertion order is deterministic, so inserting the same batches again gives the
        # very same triangulation, simplex numbering included.
        points = as_points(state_field(state, "points"))
        ends = state_field(state, "batch_ends")
        if not isinstance(ends, (list, tuple)):
            raise TypeError(f"batch_ends must be a list, got {type(ends).__name__}")
        previous = 0
        for row, end in enumerate(ends):
            if as_int(end, f"batch_ends[{row}]") < previous:
                raise ValueError(f"batch_ends must not decrease, but does at row {row}")
            previous = end
        if previous != len(points) or (len(points) and not ends):
            raise ValueError(f"batch_ends must end at the number of points ({len(points)})")
        self._start()
        for start, end in zip([0, *ends], ends):
            self.insert(points[start:end])

    def __copy__(self) -> Delaunay:
        state, home = self._state, self._home
        with home.lock.read():
            core = home.core.copy() if home.core is not None and home.core_state is state else None
        clone = object.__new__(Delaunay)
        # The state is immutable, its cache of derived arrays included: the copy shares it.
        clone._state, clone._home = state, _Home(core, state)
        return clone

    def __deepcopy__(self, memo: dict[int, Any]) -> Delaunay:
        # The arrays are read-only and replaced, never modified, so sharing them is safe.
        return self.__copy__()

    def __repr__(self) -> str:
        return (
            f"Delaunay(npoints={self.npoints}, nsimplex={self.nsimplex}, "
            f"dimension={self.dimension})"
        )

    # -- arrays from the core -------------------------------------------------------------

    @property
    def points(self) -> NDArray[np.float64]:
        return self._state.points

    @property
    def npoints(self) -> int:
        """Number of input points, duplicates included."""
        return len(self._state.points)

    @property
    def simplices(self) -> IndexArray:
        return self._state.simplices

    @property
    def nsimplex(self) -> int:
        return len(self._state.simplices)

    @property
    def neighbors(self) -> IndexArray:
        return self._state.neighbors

    @property
    def dimension(self) -> int:
        return self._state.dimension

    @property
    def vertex_of_point(self) -> IndexArray:
        return self._state.vertex_of_point

    # -- arrays derived in numpy ----------------------------------------------------------

    def _cached(self, name: str, compute: Callable[[Delaunay], T]) -> T:
        """``compute(snapshot)``, kept with the state it was computed from."""
        snap = self._snapshot()
        cache = snap._state.cache
        if name not in cache:
            cache[name] = compute(snap)
        return cache[name]  # type: ignore[no-any-return]

    @property
    def vertices(self) -> IndexArray:
        """Indices of the kept points (the vertices), ascending."""
        return self._cached("vertices", Delaunay._compute_vertices)

    def _compute_vertices(self) -> IndexArray:
        kept = self.vertex_of_point == np.arange(self.npoints)
        return _frozen(np.flatnonzero(kept).astype(np.int32))

    def _line_order(self) -> IndexArray:
        """Vertices of a collinear set in their order along the line.

        For collinear points, lexicographic (x, y) order is their order along the line, and it
        is exact.
        """
        v = self.vertices
        return v[np.lexsort((self.points[v, 1], self.points[v, 0]))]

    @property
    def edges(self) -> IndexArray:
        """Every undirected edge once, as an (e, 2) int32 array with ``edges[:, 0] < edges[:, 1]``.

        For collinear input (``dimension == 1``), the edges join consecutive points along the line.
        """
        return self._cached("edges", Delaunay._compute_edges)

    def _compute_edges(self) -> IndexArray:
        if self.dimension == 2:
            # Each edge from the higher-numbered of its two triangles (a hull edge, whose
            # neighbour is -1, from its only one), in one pass in the core: numpy's masks and
            # fancy indexing took several times longer.
            return _frozen(_core.triangle_edges(self.simplices, self.neighbors))
        if self.dimension == 1:
            chain = self._line_order()
            a, b = chain[:-1], chain[1:]
        else:
            a = b = np.empty(0, dtype=np.int32)
        return _frozen(np.stack([np.minimum(a, b), np.maximum(a, b)], axis=1).astype(np.int32))

    @property
    def hull_vertices(self) -> IndexArray:
        """Every vertex on the hull boundary, collinear ones included, as a counter-clockwise loop.

        The loop starts at its lowest index and is not closed (the first vertex is not
        repeated). For collinear input it runs along the line from the lexicographically
        smallest point; for a single distinct point it is that point.
        """
        return self._cached("hull_vertices", Delaunay._compute_hull_vertices)

    def _compute_hull_vertices(self) -> IndexArray:
        if self.dimension == 2:
            loop = self._state.hull_loop
            return _frozen(np.roll(loop, -int(np.argmin(loop))))
        return _frozen(self._line_order() if self.dimension == 1 else self.vertices.copy())

    @property
    def convex_hull(self) -> IndexArray:
        """Hull edges as an (h, 2) int32 array, each directed counter-clockwise along the hull.

        Collinear hull vertices split the hull edges they lie on. For collinear input these
        are the ``edges``.
        """
        return self._cached("convex_hull", Delaunay._compute_convex_hull)

    def _compute_convex_hull(self) -> IndexArray:
        if self.dimension < 2:
            return self.edges
        loop = self.hull_vertices
        return _frozen(np.stack([loop, np.roll(loop, -1)], axis=1))

    @property
    def vertex_neighbor_vertices(self) -> tuple[IndexArray, IndexArray]:
        """Neighbouring vertices of each point, as in :class:`scipy.spatial.Delaunay`.

        The neighbours of point ``k`` are ``indices[indptr[k]:indptr[k + 1]]``, ascending.
        Duplicates that are not kept have none.
        """
        return self._cached("vertex_neighbor_vertices", Delaunay._compute_vertex_neighbor_vertices)

    def _compute_vertex_neighbor_vertices(self) -> tuple[IndexArray, IndexArray]:
        # A counting sort in the core: linear time, where numpy would lexsort all 2e pairs;
        # straight from the triangles when there are some (the edge list would cost as much).
        if self.dimension == 2:
            graph = _core.triangle_adjacency(self.simplices, self.neighbors, self.npoints)
        else:
            graph = _core.adjacency(self.edges, self.npoints)
        return graph.indptr, graph.indices

    @property
    def vertex_to_simplex(self) -> IndexArray:
        """For each point a triangle it is a vertex of, -1 if none (as in scipy.spatial)."""
        return self._cached("vertex_to_simplex", Delaunay._compute_vertex_to_simplex)

    def _compute_vertex_to_simplex(self) -> IndexArray:
        out = np.full(self.npoints, -1, dtype=np.int32)
        out[self.simplices.ravel()] = np.repeat(np.arange(self.nsimplex, dtype=np.int32), 3)
        return _frozen(out)

    @property
    def circumcenters(self) -> NDArray[np.float64]:
        """Centre of each triangle's circumcircle, shape (m, 2): the Voronoi vertices."""
        return self._cached("circumcenters", Delaunay._compute_circumcenters)

    def _compute_circumcenters(self) -> NDArray[np.float64]:
        # The core's one circumcentre routine, which the Voronoi vertices come from too: in half
        # coordinates no difference overflows, and in units of the triangle's size coordinates
        # near 1e-300 or 1e200 neither underflow nor overflow when squared.
        return _core.circumcircles(self.points, self.simplices).centers

    # graph(), voronoi() and plot() hand back a higher topic's object: they import its module
    # when called, and are typed Any, since naming its class here would make this module
    # import one that imports it.

    def graph(self) -> Any:
        """The Delaunay graph: every edge once, sorted, with its length.

        Duplicates that are not kept have no edges.

        Returns
        -------
        Graph
            See :class:`pydelaunay.Graph`.

        Examples
        --------
        >>> import pydelaunay as pdl
        >>> pdl.Delaunay([[0, 0], [1, 0], [0, 1]]).graph().edges.tolist()
        [[0, 1], [0, 2], [1, 2]]
        """
        from .graphs import delaunay_graph

        return delaunay_graph(self)

    # -- queries --------------------------------------------------------------------------

    def _query(
        self, method: Callable[[DelaunayCore, NDArray[np.float64]], IndexArray], xi: Any
    ) -> IndexArray:
        flat, shape = _query_points(xi)
        return self._with_core(lambda core: method(core, flat)).reshape(shape)

    def find_simplex(self, xi: Any) -> IndexArray:
        """Row of a triangle containing each query point, -1 outside the hull.

        Points on an edge or vertex get one of the triangles there. Decided exactly.

        Parameters
        ----------
        xi : array_like, shape (..., 2)

        Returns
        -------
        ndarray of int32, shape (...)
        """
        return self._query(lambda core, flat: core.find_simplex(flat), xi)

    def nearest_vertex(self, xi: Any) -> IndexArray:
        """Index of the vertex nearest to each query point (one of them on ties), exactly.

        Returns -1 for every query when the triangulation has no points.

        Parameters
        ----------
        xi : array_like, shape (..., 2)

        Returns
        -------
        ndarray of int32, shape (...)
        """
        return self._query(lambda core, flat: core.nearest_vertex(flat), xi)

    def voronoi(self) -> Any:
        """The Voronoi diagram of the points, built on this triangulation (no new one).

        Returns
        -------
        Voronoi
            See :class:`pydelaunay.Voronoi`.

        Examples
        --------
        >>> import pydelaunay as pdl
        >>> pdl.Delaunay([[0, 0], [1, 0], [0, 1]]).voronoi().vertices.tolist()
        [[0.5, 0.5]]
        """
        from .voronoi import Voronoi

        return Voronoi(self)

    # -- pictures -------------------------------------------------------------------------

    def plot(self, ax: Any = None, *, voronoi: bool = False, **kwargs: Any) -> Any:
        """Draw the triangulation (and optionally its Voronoi edges) with matplotlib.

        Returns the matplotlib Axes. See :func:`pydelaunay.plotting.plot_delaunay`.
        """
        from .plotting import plot_delaunay

        return plot_delaunay(self, ax=ax, voronoi=voronoi, **kwargs)


class _State:
    """One state of a triangulation: its arrays, and the arrays derived from them (``cache``),
    all computed once and never modified."""

    __slots__ = (
        "batch_ends",
        "cache",
        "dimension",
        "hull_loop",
        "neighbors",
        "points",
        "simplices",
        "vertex_of_point",
    )

    def __init__(
        self,
        points: NDArray[np.float64],
        vertex_of_point: IndexArray,
        simplices: IndexArray,
        neighbors: IndexArray,
        hull_loop: IndexArray,
        dimension: int,
        batch_ends: tuple[int, ...],
    ) -> None:
        self.points = _frozen(points)
        self.vertex_of_point = _frozen(vertex_of_point)
        self.simplices = _frozen(simplices)
        self.neighbors = _frozen(neighbors)
        self.hull_loop = hull_loop
        self.dimension = dimension
        self.batch_ends = batch_ends
        self.cache: dict[str, Any] = {}


class _ReadWriteLock:
    """Many readers at once, or one writer. Phase-fair: a waiting writer goes before new
    readers, and the readers that waited for a writer go before the next one, so a thread
    inserting in a loop starves no reader. A thread may take the read lock again while it holds
    it."""

    def __init__(self) -> None:
        self._changed = threading.Condition(threading.Lock())
        self._held = threading.local()
        self._readers = 0
        self._readers_waiting = 0
        self._read_turn = 0  # readers let in ahead of the waiting writers
        self._writing = False
        self._writers_waiting = 0

    @contextlib.contextmanager
    def read(self) -> Iterator[None]:
        depth = getattr(self._held, "depth", 0)
        if not depth:
            with self._changed:
                self._readers_waiting += 1
                try:
                    while self._writing or (self._writers_waiting and not self._read_turn):
                        self._changed.wait()
                except BaseException:
                    self._read_turn = min(self._read_turn, self._readers_waiting - 1)
                    self._changed.notify_all()
                    raise
                finally:
                    self._readers_waiting -= 1
                self._read_turn = max(self._read_turn - 1, 0)
                self._readers += 1
        self._held.depth = depth + 1
        try:
            yield
        finally:
            self._held.depth = depth
            if not depth:
                with self._changed:
                    self._readers -= 1
                    if not self._readers:
                        self._changed.notify_all()

    @contextlib.contextmanager
    def write(self) -> Iterator[None]:
        with self._changed:
            self._writers_waiting += 1
            try:
                while self._writing or self._readers or self._read_turn:
                    self._changed.wait()
            finally:
                self._writers_waiting -= 1
            self._writing = True
        try:
            yield
        finally:
            with self._changed:
                self._writing = False
                self._read_turn = self._readers_waiting
                self._changed.notify_all()


class _Home:
    """What a triangulation shares with its snapshots: the CGAL triangulation (None until it
    is built again), the state it holds, the object's newest state, and the lock over them."""

    __slots__ = ("core", "core_state", "current", "lock")

    def __init__(self, core: DelaunayCore | None, state: _State) -> None:
        self.core = core
        self.core_state: _State | None = None if core is None else state
        self.current = state
        self.lock = _ReadWriteLock()


class _Snapshot(Delaunay):
    """A :class:`Delaunay` as it was when taken: readers work on one, so that another thread's
    insert() cannot change the arrays between their reads."""

    _is_snapshot = True

    def __reduce__(self) -> tuple[Any, ...]:
        return (object.__new__, (Delaunay,), self.__getstate__())


def _replayed(state: _State) -> DelaunayCore:
    """The CGAL triangulation of ``state``, built again by inserting the same batches (the
    insertion is deterministic: the very same triangulation)."""
    core = DelaunayCore()
    start = 0
    for end in state.batch_ends:
        core.insert(np.ascontiguousarray(state.points[start:end]), start, None, on_main_thread())
        start = end
    return core
