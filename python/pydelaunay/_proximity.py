"""What the proximity modules share: a triangulation from points or a Delaunay object, its graph
and duplicate groups in compressed rows, and coordinates scaled for squared distances."""

from __future__ import annotations

import contextlib
import math
from collections.abc import Callable, Iterator
from typing import Any, TypeVar

import numpy as np
from numpy.typing import NDArray

from ._arrays import IndexArray, _frozen
from ._core import Adjacency
from ._core import triangle_adjacency as _triangle_adjacency
from ._progress import Progress, ProgressArg, on_main_thread
from ._validation import as_points
from .delaunay import Delaunay

__all__ = [
    "Watch",
    "adjacency",
    "bounds",
    "chunked",
    "duplicate_groups",
    "point_bounds",
    "reading",
    "scale_factor",
    "scaled",
    "triangulation",
]

T = TypeVar("T")

#: Queries handed to an uninterruptible core call at a time, from the main thread: a few tens
#: of milliseconds of point location, so that Ctrl-C is seen between them.
CHUNK = 1 << 13


class Watch:
    """What a call's core work is told: a progress callback that reports to ``report`` from
    ``offset`` on, and whether Ctrl-C can reach this thread (``check_interrupts``). Use as a
    context manager, as :class:`Progress`.
    """

    def __init__(self, report: Progress | None = None, offset: int = 0, points: Any = None) -> None:
        self.report = Progress(False, 0, "") if report is None else report  # default: silent
        self.offset, self.points = offset, points
        self.check_interrupts = on_main_thread()

    @classmethod
    def over(
        cls, progress: ProgressArg, points: Any, desc: str, work: Callable[[int], int]
    ) -> Watch:
        """For a call on points or on a :class:`Delaunay`: ``done`` counts the points inserted
        (only when given points, which are triangulated first: ``watch.points``, validated),
        then the call's own ``work(n)`` items, for n points."""
        if isinstance(points, Delaunay):
            return cls(Progress(progress, work(points.npoints), desc, unit="items"), 0, points)
        pts = as_points(points)
        return cls(Progress(progress, len(pts) + work(len(pts)), desc, unit="items"), len(pts), pts)

    def __enter__(self) -> Watch:
        self.report.__enter__()
        return self

    def __exit__(self, *exc: object) -> None:
        self.report.__exit__(*exc)

    def built(self) -> Delaunay:
        """The triangulation of the points given, its insertions reported as the first n."""
        report = self.report
        return Delaunay(self.points, progress=(lambda d, t: report(d)) if report.enabled else False)

    def core(self, start: int = 0, per_item: float = 1.0) -> Callable[[int], None] | None:
        """The core's progress callback for items counted from ``start`` into the work, each
        core item worth ``per_item`` of them; None when nobody watches."""
        report = self.report
        if not report.enabled:
            return None
        base = self.offset + start
        if per_item == 1.0:
            return lambda done: report(base + done)
        return lambda done: report(base + int(done * per_item))


def triangulation(points: Any, watch: Watch | None = None) -> Delaunay:
    """A snapshot of ``points`` when it is a :class:`Delaunay` (its arrays as they are now,
    unchanged by another thread's insert() while the caller reads them), else the
    triangulation of ``points`` (built as ``watch`` reports, when given one: pass it
    ``watch.points``)."""
    if isinstance(points, Delaunay):
        return points._snapshot()
    return Delaunay(points) if watch is None else watch.built()


@contextlib.contextmanager
def reading(points: Any, watch: Watch | None = None) -> Iterator[Delaunay]:
    """As :func:`triangulation`, with insert() on a given :class:`Delaunay` held off until the
    block ends, for readers that query its core too (a query must see the snapshot's state)."""
    if isinstance(points, Delaunay):
        with points._reading() as snapshot:
            yield snapshot
    else:
        yield triangulation(points, watch)


def chunked(
    query: Callable[[NDArray[np.float64]], IndexArray], xi: NDArray[np.float64]
) -> IndexArray:
    """``query(xi)`` for (q, 2) points, in chunks of :data:`CHUNK` rows from the main thread (so
    that a Ctrl-C stops it between them), in one call from any other."""
    if len(xi) <= CHUNK or not on_main_thread():
        return query(xi)
    return np.concatenate([query(xi[i : i + CHUNK]) for i in range(0, len(xi), CHUNK)])


def gathered(values: NDArray[Any], index: NDArray[Any]) -> NDArray[Any]:
    """``values[index]`` (rows of ``values``), in chunks of 262,144 rows: one fancy-indexing call
    over millions of rows takes up to a second, in which Python sees no Ctrl-C."""
    out = np.empty(index.shape + values.shape[1:], dtype=values.dtype)
    step = 1 << 18
    for i in range(0, len(index), step):
        np.take(values, index[i : i + step], axis=0, out=out[i : i + step])
    return out


def adjacency(tri: Delaunay) -> tuple[IndexArray, IndexArray]:
    """``tri.vertex_neighbor_vertices``, built (once: the same cache) with Ctrl-C checked."""
    if tri.dimension != 2:
        return tri.vertex_neighbor_vertices

    def compute(t: Delaunay) -> tuple[IndexArray, IndexArray]:
        graph: Adjacency = _triangle_adjacency(
            t.simplices, t.neighbors, t.npoints, check_interrupts=on_main_thread()
        )
        return graph.indptr, graph.indices

    return tri._cached("vertex_neighbor_vertices", compute)


def duplicate_groups(tri: Delaunay) -> tuple[IndexArray, IndexArray]:
    """The points at each kept vertex's position, in compressed rows over all point indices.

    Row v lists, ascending, the points whose ``vertex_of_point`` is v (v first); rows of points
    that are not kept are empty.
    """
    return tri._cached("duplicate_groups", lambda t: _compute_groups(t.vertex_of_point))


def _compute_groups(vertex_of_point: IndexArray) -> tuple[IndexArray, IndexArray]:
    n = len(vertex_of_point)
    identity = np.arange(n, dtype=np.int32)
    if np.array_equal(vertex_of_point, identity):
        order = identity
    else:
        order = np.argsort(vertex_of_point, kind="stable").astype(np.int32)
    indptr = np.zeros(n + 1, dtype=np.int32)
    np.cumsum(np.bincount(vertex_of_point, minlength=n), out=indptr[1:])
    return _frozen(indptr), _frozen(order)


Box = tuple[NDArray[np.float64], NDArray[np.float64]]  # (lowest x, y), (highest x, y)


def bounds(points: NDArray[np.float64]) -> Box | None:
    """The bounding box of ``points``, None for no points."""
    return (points.min(axis=0), points.max(axis=0)) if len(points) else None


def point_bounds(tri: Delaunay) -> Box | None:
    """The bounding box of the triangulation's points, cached."""
    return tri._cached("bounds", lambda t: bounds(t.points))


def scale_factor(*boxes: Box | None) -> float:
    """A power of two that brings the common extent of ``boxes`` near 1, or 1 if it is safe.

    Multiplying by a power of two is exact, so distances keep their order; in those units
    squared distances neither overflow (coordinates near 1e300) nor underflow (1e-300). Within
    2**-100 to 2**100 no scaling is needed, and none is done: a factor below 1 would round
    subnormal coordinates.
    """
    filled = [box for box in boxes if box is not None]
    if not filled:
        return 1.0
    lo = np.min([box[0] for box in filled], axis=0)
    hi = np.max([box[1] for box in filled], axis=0)
    # Half the difference: it cannot overflow even between -1.8e308 and 1.8e308.
    extent = float(np.max(0.5 * hi - 0.5 * lo))
    if extent == 0.0 or (2.0**-100 < extent < 2.0**100 and max(-lo.min(), hi.max()) < 2.0**150):
        return 1.0
    # Bounded so that the factor itself stays finite for subnormal extents, and so that the
    # points stay finite: a tiny extent far from the origin (two points 1e-16 apart at y =
    # 1e300) is scaled up only as far as its largest coordinate allows.
    factor = math.ldexp(1.0, -min(max(math.frexp(extent)[1], -1020), 1020))
    magnitude = float(max(-lo.min(), hi.max()))
    if magnitude > 0 and factor > 1:
        factor = min(factor, math.ldexp(1.0, min(max(1000 - math.frexp(magnitude)[1], 0), 1020)))
    return factor


def scaled(tri: Delaunay, *others: NDArray[np.float64]) -> tuple[float, NDArray[np.float64]]:
    """A factor from :func:`scale_factor` for the points and ``others``, and the points times it.

    The points' own scaling is cached on the triangulation (the points themselves for 1).
    """
    own: tuple[float, NDArray[np.float64]] = tri._cached("scaled_points", _scale)
    if not others:
        return own
    factor = scale_factor(point_bounds(tri), *(bounds(o) for o in others))
    return (factor, own[1]) if factor == own[0] else (factor, tri.points * factor)


def _scale(tri: Delaunay) -> tuple[float, NDArray[np.float64]]:
    factor = scale_factor(point_bounds(tri))
    return factor, tri.points if factor == 1.0 else _frozen(tri.points * factor)
