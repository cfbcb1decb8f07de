"""Batches of many small triangulations in one call: every core, no per-set Python overhead.

A batch is triangulated by a C++ thread pool without the GIL; each set goes through the very
core :class:`~pydelaunay.Delaunay` (or :func:`~pydelaunay.triangulate_polygon`) uses, so
``batch[i]`` equals the single triangulation of set ``i`` exactly, row order included, whatever
the number of workers. The results are flat ragged arrays (``simplices`` with
``simplex_offsets``, ...), and ``batch[i]`` is a light view into them.
"""

from __future__ import annotations

import math
import operator
import threading
import warnings
from collections.abc import Iterable, Iterator, Sequence
from itertools import islice
from typing import Any, ClassVar, Literal, TypeVar, overload

import numpy as np
from numpy.typing import NDArray

from . import _core
from ._progress import Progress, ProgressArg, on_main_thread
from ._validation import as_points
from .constrained import (
    IntersectingConstraintsError,
    _check_refine_args,
    _polygon_input,
    _raise_on_crossings,
    _rings_of,
    _warn_above_guarantee,
)
from .delaunay import Delaunay

__all__ = [
    "DelaunayBatch",
    "PolygonBatch",
    "PolygonMesh",
    "iter_triangulate_many",
    "triangulate_many",
    "triangulate_many_polygons",
]

IndexArray = NDArray[np.int32]
OffsetArray = NDArray[np.int64]
Errors = Literal["raise", "collect"]
B = TypeVar("B", bound="_Batch")

#: Sets per chunk when triangulating an iterable that has no length.
DEFAULT_CHUNK_SIZE = 10_000

_ERROR_TYPES: dict[str, type[Exception]] = {
    "value": ValueError,
    "cgal": _core.CGALError,
    "memory": MemoryError,
    "intersection": IntersectingConstraintsError,
}


def _frozen(a: NDArray[Any]) -> NDArray[Any]:
    a.flags.writeable = False
    return a


def _workers(workers: int | None) -> int:
    if workers is None:
        return 0  # the core's "every core"
    if isinstance(workers, bool) or not isinstance(workers, (int, np.integer)) or workers < 1:
        raise ValueError(f"workers must be a positive integer or None, got {workers!r}")
    return int(workers)


def _check_errors_arg(errors: str) -> None:
    if errors not in ("raise", "collect"):
        raise ValueError(f"errors must be 'raise' or 'collect', not {errors!r}")


# -- input: ragged points, checked once for the whole batch ------------------------------------


class _Packed:
    """A batch's points as one (N, 2) float64 array with offsets, and the sets found bad."""

    def __init__(
        self, points: NDArray[np.float64], offsets: OffsetArray, start: int, errors: Errors
    ) -> None:
        self.points, self.offsets, self.start = points, offsets, start
        self.collect = errors == "collect"
        self.errors: dict[int, str] = {}
        self.skip = np.zeros(len(offsets) - 1, dtype=np.uint8)

    def fail(self, k: int, exc: ValueError) -> None:
        """Set k (local) is bad: raise, or remember it and leave it out."""
        if not self.collect:
            raise exc
        self.errors[self.start + k] = str(exc)
        self.skip[k] = 1

    def check_finite(self) -> None:
        # A sum is non-finite if any term is (or if it overflows): a fast test for the common
        # case, at a fraction of the cost of a per-row check.
        if math.isfinite(float(self.points.sum())):
            return
        finite = np.isfinite(self.points).all(axis=1)
        if finite.all():
            return
        rows = np.flatnonzero(~finite)
        for k in np.unique(np.searchsorted(self.offsets, rows, side="right") - 1).tolist():
            if self.skip[k]:
                continue
            try:  # as_points words the message, row within the set included
                as_points(
                    self.points[self.offsets[k] : self.offsets[k + 1]], f"sets[{self.start + k}]"
                )
            except ValueError as exc:
                self.fail(k, exc)

    @property
    def skip_mask(self) -> NDArray[np.uint8] | None:
        return self.skip if self.skip.any() else None


def _pack_list(sets: Sequence[Any], start: int, errors: Errors) -> _Packed:
    """Sets given one array each: checked for shape and type one by one (cheaply), for
    finiteness all at once."""
    arrays: list[Any] = []
    bad: dict[int, ValueError] = {}
    for k, x in enumerate(sets):
        try:
            a = np.asarray(x)
            ok = a.ndim == 2 and a.shape[1] == 2 and a.dtype.kind in "biuf"
        except (TypeError, ValueError):
            ok = False
        if not ok:
            try:
                a = as_points(x, f"sets[{start + k}]")
            except ValueError as exc:
                bad[k] = exc
                a = np.empty((0, 2))
        arrays.append(a)
    lengths = np.fromiter((len(a) for a in arrays), dtype=np.int64, count=len(arrays))
    offsets = np.zeros(len(arrays) + 1, dtype=np.int64)
    np.cumsum(lengths, out=offsets[1:])
    points = np.concatenate(arrays, dtype=np.float64) if arrays else np.empty((0, 2))
    packed = _Packed(np.ascontiguousarray(points), offsets, start, errors)
    for k, error in bad.items():
        packed.fail(k, error)
    packed.check_finite()
    return packed


def _as_offsets(offsets: Any, npoints: int) -> OffsetArray:
    off = np.asarray(offsets)
    if off.ndim != 1 or len(off) < 1 or off.dtype.kind not in "iu":
        raise ValueError(
            f"offsets must be a 1-D integer array of shape (s + 1,), got {off.dtype} of shape "
            f"{off.shape}"
        )
    off = off.astype(np.int64)
    down = np.flatnonzero(np.diff(off) < 0)
    if len(down):
        raise ValueError(
            f"offsets must not decrease, but offsets[{down[0] + 1}] < offsets[{down[0]}]"
        )
    if off[0] < 0 or off[-1] > npoints:
        raise ValueError(
            f"offsets must lie in [0, {npoints}] (len(points)), got {off[0]} .. {off[-1]}"
        )
    return off


def _pack_ragged(points: Any, offsets: Any, start: int, errors: Errors) -> _Packed:
    """Sets given as rows of one (N, 2) array: set k is points[offsets[k]:offsets[k + 1]]."""
    raw = np.asarray(points)
    if raw.dtype.kind not in "biuf":
        raise ValueError(f"points must be a real-valued array of shape (N, 2), got {raw.dtype}")
    if raw.shape == (0,):
        raw = raw.reshape(0, 2)
    if raw.ndim != 2 or raw.shape[1] != 2:
        raise ValueError(f"points must have shape (N, 2), got shape {raw.shape}")
    off = _as_offsets(offsets, len(raw))
    pts = np.ascontiguousarray(raw[off[0] : off[-1]], dtype=np.float64)
    packed = _Packed(pts, off - off[0], start, errors)
    packed.check_finite()
    return packed


def _pack(sets: Any, offsets: Any, errors: Errors) -> _Packed | None:
    """The batch packed, or None when ``sets`` is an iterable to stream."""
    if offsets is not None:
        return _pack_ragged(sets, offsets, 0, errors)
    if isinstance(sets, tuple) and len(sets) == 2 and _is_offsets(sets[1]):
        return _pack_ragged(sets[0], sets[1], 0, errors)
    if isinstance(sets, np.ndarray) and sets.ndim == 3:
        if sets.shape[2] != 2:
            raise ValueError(f"sets must have shape (s, n, 2), got shape {sets.shape}")
        s, n = sets.shape[:2]
        return _pack_ragged(sets.reshape(s * n, 2), np.arange(0, s * n + 1, max(n, 1)), 0, errors)
    if isinstance(sets, (Sequence, np.ndarray)):
        return _pack_list(list(sets) if isinstance(sets, np.ndarray) else sets, 0, errors)
    if isinstance(sets, Iterable):
        return None
    raise ValueError(
        "sets must be a sequence of (n, 2) arrays, a (points, offsets) pair, an (s, n, 2) "
        f"array or an iterable of (n, 2) arrays, not {type(sets).__name__}"
    )


def _is_offsets(x: Any) -> bool:
    return isinstance(x, np.ndarray) and x.ndim == 1 and x.dtype.kind in "iu"


# -- results --------------------------------------------------------------------------------------


class _Batch:
    """What Delaunay and polygon batches share: ragged arrays, errors, indexing, pickling."""

    #: The ragged arrays of the batch, by name (pickled as they are: no per-set objects).
    _arrays: tuple[str, ...] = (
        "points",
        "point_offsets",
        "simplices",
        "simplex_offsets",
        "neighbors",
    )

    #: The offsets that each ragged array goes with; the other arrays have one row per set.
    _offsets_of: ClassVar[dict[str, str]] = {
        "points": "point_offsets",
        "simplices": "simplex_offsets",
        "neighbors": "simplex_offsets",
    }

    points: NDArray[np.float64]
    point_offsets: OffsetArray
    simplices: IndexArray
    simplex_offsets: OffsetArray
    neighbors: IndexArray
    vertex_of_point: IndexArray
    errors: dict[int, str]
    start: int

    def _set_arrays(self, arrays: dict[str, NDArray[Any]]) -> None:
        for name in self._arrays:
            setattr(self, name, _frozen(arrays[name]))

    def __len__(self) -> int:
        return len(self.simplex_offsets) - 1

    @property
    def ok(self) -> NDArray[np.bool_]:
        """Whether each set has a result (False where ``errors`` has its index)."""
        out = np.ones(len(self), dtype=bool)
        out[[k - self.start for k in self.errors]] = False
        return out

    def _index(self, i: int) -> int:
        k = operator.index(i)
        if not -len(self) <= k < len(self):
            raise IndexError(f"set index {i} out of range for a batch of {len(self)}")
        k %= len(self)
        if self.start + k in self.errors:
            raise ValueError(f"set {self.start + k} has no result: {self.errors[self.start + k]}")
        return k

    def _rows(self, name: str, offsets: OffsetArray, k: int) -> NDArray[Any]:
        a: NDArray[Any] = getattr(self, name)
        return a[offsets[k] : offsets[k + 1]]

    def __iter__(self) -> Iterator[Any]:
        for k in range(len(self)):
            yield None if self.start + k in self.errors else self[k]

    def __getitem__(self, i: int | slice) -> Any:
        if isinstance(i, slice):
            return self._slice(i)
        return self._item(self._index(i))

    def _item(self, k: int) -> Any:
        raise NotImplementedError

    def _slice(self: B, s: slice) -> B:
        """Sets ``s`` (a contiguous range) as a batch of their own: views of this one's arrays,
        with the offsets rebased, ``start`` and ``errors`` keeping their set indices."""
        a, b, step = s.indices(len(self))
        if step != 1:
            raise ValueError(
                f"a batch slice must be contiguous (step 1, not {step}); for other selections "
                "use concatenate() of one-set slices"
            )
        b = max(a, b)
        out = object.__new__(type(self))
        arrays = {}
        for name in self._arrays:
            values = getattr(self, name)
            if name.endswith("_offsets"):
                arrays[name] = values[a : b + 1] - values[a]
            elif name in self._offsets_of:
                offsets = getattr(self, self._offsets_of[name])
                arrays[name] = values[offsets[a] : offsets[b]]
            else:
                arrays[name] = values[a:b]
        out._set_arrays(arrays)
        out.start = self.start + a
        out.errors = {k: m for k, m in self.errors.items() if out.start <= k < self.start + b}
        return out

    def __getstate__(self) -> dict[str, Any]:
        state = {name: getattr(self, name) for name in self._arrays}
        state.update(errors=self.errors, start=self.start)
        return state

    def __setstate__(self, state: dict[str, Any]) -> None:
        self._set_arrays(state)
        self.errors, self.start = state["errors"], state["start"]

    @classmethod
    def concatenate(cls: type[B], batches: Sequence[B]) -> B:
        """One batch of the sets of several, in order (set indices run on across them).

        Examples
        --------
        >>> import pydelaunay as pdl
        >>> a = pdl.triangulate_many([[[0, 0], [1, 0], [0, 1]]])
        >>> b = pdl.triangulate_many([[[0, 0], [1, 0], [0, 1], [1, 1]]])
        >>> len(pdl.DelaunayBatch.concatenate([a, b]).simplices)
        3
        """
        if not batches:
            raise ValueError("batches must hold at least one batch")
        out = object.__new__(cls)
        arrays = {}
        for name in cls._arrays:
            parts = [getattr(b, name) for b in batches]
            if name.endswith("_offsets"):
                ends = np.cumsum([0] + [p[-1] for p in parts[:-1]])
                parts = [parts[0]] + [p[1:] + e for p, e in zip(parts[1:], ends[1:])]
            arrays[name] = np.concatenate(parts)
        out._set_arrays(arrays)
        out.start = batches[0].start
        out.errors = {}
        offset = 0
        for b in batches:
            out.errors.update({offset + k - b.start: m for k, m in b.errors.items()})
            offset += len(b)
        out.errors = {out.start + k: m for k, m in out.errors.items()}
        return out


def _raise_first(errors: list[tuple[Any, ...]], start: int, name: str) -> None:
    """Raise the batch's first error from the core, as its own type, naming the set."""
    k, kind, message, first, second, x, y, count = errors[0]
    if kind == "intersection":
        message = _crossing_message(first, second, x, y, count)
    raise _ERROR_TYPES.get(kind, RuntimeError)(f"{name}[{start + k}]: {message}")


def _crossing_message(first: int, second: int, x: float, y: float, count: int) -> str:
    """The message triangulate_polygon gives for crossing rings."""
    try:
        _raise_on_crossings([(first, second, x, y)] * count)
    except IntersectingConstraintsError as exc:
        return str(exc)
    raise AssertionError("unreachable")  # pragma: no cover


def _core_errors(found: list[tuple[Any, ...]], packed: _Packed, name: str) -> dict[int, str]:
    if found and not packed.collect:
        _raise_first(found, packed.start, name)
    errors = dict(packed.errors)
    for k, kind, message, first, second, x, y, count in found:
        if kind == "intersection":
            message = _crossing_message(first, second, x, y, count)
        errors[packed.start + k] = f"{name}[{packed.start + k}]: {message}"
    return dict(sorted(errors.items()))


class _BatchMember(Delaunay):
    """One set of a :class:`DelaunayBatch`: a full :class:`~pydelaunay.Delaunay` whose arrays
    are views into the batch's. Queries build the triangulation once more (deterministically
    the same one), on first use."""

    @property
    def _core(self) -> _core.DelaunayCore:
        core = self.__dict__.get("_core")
        if core is None:
            core = Delaunay(self._points)._core
            self.__dict__["_core"] = core
        return core

    @_core.setter
    def _core(self, value: _core.DelaunayCore) -> None:
        self.__dict__["_core"] = value


class DelaunayBatch(_Batch):
    """The Delaunay triangulations of a batch of point sets, as flat ragged arrays.

    Set ``k``'s rows of an array are ``array[offsets[k]:offsets[k + 1]]`` with its offsets
    array; indices are local to the set, as in ``pdl.Delaunay(sets[k])``.

    Attributes
    ----------
    points : ndarray of float64, shape (N, 2)
        Every set's points, in order, with ``point_offsets`` (s + 1,). For ``(points,
        offsets)`` input this is the input itself when it is C-contiguous float64 (no copy).
    simplices, neighbors : ndarray of int32, shape (M, 3)
        Triangles (local point indices) and their neighbours (local rows, -1 on the hull),
        with ``simplex_offsets`` (s + 1,).
    vertex_of_point : ndarray of int32, shape (N,)
        Per point, the local index of the point kept in its place (duplicates map to the
        lowest equal index), with ``point_offsets``; -1 in a set that failed.
    dimensions : ndarray of int8, shape (s,)
        Each set's ``dimension`` (2, 1 collinear, 0 one distinct point, -1 none or failed).
    hull_loops : ndarray of int32
        Each set's hull loop as the core gives it (dimension 2 only), with ``hull_offsets``;
        ``batch[k].hull_vertices`` is that loop, started at its lowest index.
    errors : dict of int to str
        For ``errors="collect"``: the message of each set that failed, by set index.
    start : int
        The index of the batch's first set (non-zero for chunks of a stream).

    ``batch[k]`` is set ``k`` as a :class:`~pydelaunay.Delaunay` (with every property and
    query of one); iterating gives every set in turn (None for failed ones). ``batch[a:b]``
    is sets ``a`` to ``b - 1`` as a batch of their own: views of these arrays with the offsets
    rebased, and ``start`` and the ``errors`` of those sets keeping their set indices.

    Examples
    --------
    >>> import numpy as np
    >>> import pydelaunay as pdl
    >>> sets = [np.random.default_rng(k).random((20, 2)) for k in range(3)]
    >>> res = pdl.triangulate_many(sets)
    >>> len(res), np.array_equal(res[1].simplices, pdl.Delaunay(sets[1]).simplices)
    (3, True)
    >>> res.simplex_offsets.shape
    (4,)
    """

    _arrays = (
        *_Batch._arrays,
        "vertex_of_point",
        "dimensions",
        "hull_loops",
        "hull_offsets",
    )
    _offsets_of: ClassVar[dict[str, str]] = {
        **_Batch._offsets_of,
        "vertex_of_point": "point_offsets",
        "hull_loops": "hull_offsets",
    }
    dimensions: NDArray[np.int8]
    hull_loops: IndexArray
    hull_offsets: OffsetArray

    @overload
    def __getitem__(self, i: int) -> Delaunay: ...
    @overload
    def __getitem__(self, i: slice) -> DelaunayBatch: ...
    def __getitem__(self, i: int | slice) -> Delaunay | DelaunayBatch:
        return super().__getitem__(i)  # type: ignore[no-any-return]

    def _item(self, k: int) -> Delaunay:
        tri = object.__new__(_BatchMember)
        points = self._rows("points", self.point_offsets, k)
        tri.__dict__.update(
            _lock=threading.Lock(),
            _points=points,
            _vertex_of_point=self._rows("vertex_of_point", self.point_offsets, k),
            _simplices=self._rows("simplices", self.simplex_offsets, k),
            _neighbors=self._rows("neighbors", self.simplex_offsets, k),
            _hull_loop=self._rows("hull_loops", self.hull_offsets, k),
            _dimension=int(self.dimensions[k]),
            _batch_ends=[len(points)],
            _cache={},
        )
        return tri

    def __repr__(self) -> str:
        return (
            f"DelaunayBatch(sets={len(self)}, npoints={len(self.points)}, "
            f"nsimplex={len(self.simplices)}, errors={len(self.errors)})"
        )


def _run_delaunay(packed: _Packed, workers: int, report: Progress | None) -> DelaunayBatch:
    out = _core.triangulate_many(
        packed.points,
        packed.offsets,
        packed.skip_mask,
        workers,
        None if report is None or not report.enabled else report,
        on_main_thread(),
    )
    batch = object.__new__(DelaunayBatch)
    batch.errors = _core_errors(out.pop("errors"), packed, "sets")
    batch.start = packed.start
    out.update(
        points=packed.points,
        point_offsets=packed.offsets,
        dimensions=out.pop("dimension"),
        hull_loops=out.pop("hull_vertices"),
    )
    batch._set_arrays(out)
    return batch


def triangulate_many(
    sets: Any,
    offsets: Any = None,
    *,
    workers: int | None = None,
    errors: Errors = "raise",
    chunk_size: int | None = None,
    progress: ProgressArg = False,
) -> DelaunayBatch:
    """Delaunay triangulations of many point sets at once, on every core.

    Parameters
    ----------
    sets : sequence of array_like (n_i, 2), (points, offsets), array (s, n, 2), or iterable
        The point sets: one array each; or ragged, as ``(points, offsets)`` (or ``sets=points``
        with ``offsets=``), set ``k`` being ``points[offsets[k]:offsets[k + 1]]``; or an
        ``(s, n, 2)`` array of equal-sized sets; or any other iterable of arrays (a
        generator), read ``chunk_size`` sets at a time (see :func:`iter_triangulate_many`).
    offsets : array_like of int, shape (s + 1,), optional
        With ``sets`` an (N, 2) array of points: where each set starts and ends.
    workers : int, optional
        Threads to use; every core by default. Results do not depend on it.
    errors : {"raise", "collect"}
        "raise": a bad set (non-finite or non-numeric coordinates, wrong shape) raises a
        ValueError naming the set (``sets[k]``) and its bad row, before any work is done.
        "collect": bad sets are left out and reported in ``errors`` (index -> message),
        with every other set's result.
    chunk_size : int, optional
        Sets per chunk for an iterable input (default 10,000).
    progress : bool or callable
        As for :class:`~pydelaunay.Delaunay`, counting sets. Ctrl-C stops the batch within a
        fraction of a second (from the main thread): the workers stop after their current
        set, all threads are joined, and KeyboardInterrupt is raised.

    Returns
    -------
    DelaunayBatch
        ``result[k]`` equals ``pdl.Delaunay(set k)``; ``result.simplices`` and
        ``result.simplex_offsets`` are the flat arrays.

    Notes
    -----
    Degenerate sets (no, one or two points, collinear points, duplicates) are not errors:
    their results are what :class:`~pydelaunay.Delaunay` gives. An iterable input is read
    in chunks, but its results are all kept: for memory bounded by the chunk size, use
    :func:`iter_triangulate_many`.

    Examples
    --------
    >>> import numpy as np
    >>> import pydelaunay as pdl
    >>> points = np.random.default_rng(0).random((1000, 2))
    >>> res = pdl.triangulate_many((points, np.arange(0, 1001, 10)), workers=2)
    >>> len(res), res[3].simplices.max() < 10
    (100, np.True_)
    >>> res = pdl.triangulate_many([[[0, 0], [1, 0]], [[0, 0], [0, float("nan")]]],
    ...                            errors="collect")
    >>> res.errors
    {1: 'sets[1] has a non-finite coordinate (nan) at row 1'}
    """
    _check_errors_arg(errors)
    nworkers = _workers(workers)
    packed = _pack(sets, offsets, errors)
    if packed is None:
        chunks = list(
            iter_triangulate_many(
                sets, workers=workers, errors=errors, chunk_size=chunk_size, progress=progress
            )
        )
        if not chunks:
            return _run_delaunay(_pack_list([], 0, errors), nworkers, None)
        return DelaunayBatch.concatenate(chunks)
    with Progress(progress, len(packed.offsets) - 1, "triangulate_many", "sets") as report:
        return _run_delaunay(packed, nworkers, report)


class _StreamProgress(Progress):
    """Counts sets across the chunks of a stream: each chunk's counts start at its first set."""

    chunk_start = 0

    def __call__(self, done: int) -> None:
        super().__call__(self.chunk_start + done)


def iter_triangulate_many(
    sets: Iterable[Any],
    *,
    workers: int | None = None,
    errors: Errors = "raise",
    chunk_size: int | None = None,
    progress: ProgressArg = False,
) -> Iterator[DelaunayBatch]:
    """Triangulate a stream of point sets chunk by chunk, yielding one batch per chunk.

    The iterable is read ``chunk_size`` sets at a time (default 10,000), and each chunk is
    triangulated (on every core) before the next is read: memory holds one chunk of input
    and its result at a time, as long as the caller lets go of the batches it has used.
    Each yielded :class:`DelaunayBatch` has ``start``, the index of its first set in the
    stream, and its ``errors`` use stream indices. Other parameters are as for
    :func:`triangulate_many`.

    Examples
    --------
    >>> import numpy as np
    >>> import pydelaunay as pdl
    >>> stream = (np.random.default_rng(k).random((50, 2)) for k in range(25))
    >>> [(b.start, len(b)) for b in pdl.iter_triangulate_many(stream, chunk_size=10)]
    [(0, 10), (10, 10), (20, 5)]
    """
    _check_errors_arg(errors)
    nworkers = _workers(workers)
    size = DEFAULT_CHUNK_SIZE if chunk_size is None else operator.index(chunk_size)
    if size < 1:
        raise ValueError(f"chunk_size must be at least 1, got {chunk_size}")
    # Arguments are checked now, the chunks are read as the caller asks for them.
    return _chunks(iter(sets), operator.length_hint(sets), size, nworkers, errors, progress)


def _chunks(
    iterator: Iterator[Any],
    total: int,
    size: int,
    workers: int,
    errors: Errors,
    progress: ProgressArg,
) -> Iterator[DelaunayBatch]:
    start = 0
    report = _StreamProgress(progress, total, "triangulate_many", "sets")
    with report:
        while chunk := list(islice(iterator, size)):
            report.chunk_start = start
            yield _run_delaunay(_pack_list(chunk, start, errors), workers, report)
            start += len(chunk)
        report.total, report.chunk_start = start, 0  # for the final report


# -- polygons -------------------------------------------------------------------------------------


class PolygonMesh:
    """One polygon of a :class:`PolygonBatch`: views into the batch's arrays.

    ``points`` are the polygon's ring points (as :func:`~pydelaunay.triangulate_polygon`
    orders them) and then the points the triangulation added; the other attributes are those
    of a :class:`~pydelaunay.ConstrainedDelaunay`.
    """

    __slots__ = (
        "is_constrained",
        "neighbors",
        "points",
        "refinement_complete",
        "simplices",
        "vertex_of_point",
    )

    def __init__(self, **arrays: Any) -> None:
        for name, value in arrays.items():
            setattr(self, name, value)

    points: NDArray[np.float64]
    simplices: IndexArray
    neighbors: IndexArray
    is_constrained: NDArray[np.bool_]
    vertex_of_point: IndexArray
    refinement_complete: bool

    @property
    def areas(self) -> NDArray[np.float64]:
        """Area of each triangle."""
        p = self.points[self.simplices]
        d1, d2 = p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]
        area: NDArray[np.float64] = 0.5 * (d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0])
        return area

    def __repr__(self) -> str:
        return f"PolygonMesh(npoints={len(self.points)}, nsimplex={len(self.simplices)})"


class PolygonBatch(_Batch):
    """The constrained triangulations of a batch of polygons, as flat ragged arrays.

    Attributes
    ----------
    points : ndarray of float64, shape (N, 2)
        Per polygon, its ring points then the points added (crossings, refinement), with
        ``point_offsets``.
    simplices, neighbors, is_constrained : ndarray, shape (M, 3)
        The domain's triangles (local indices), their neighbours (-1 across the boundary) and
        which of their edges are constrained, with ``simplex_offsets``.
    vertex_of_point : ndarray of int32
        Per ring point (duplicates map to the lowest equal index), with ``input_offsets``.
    refinement_complete : ndarray of bool, shape (s,)
        Whether refinement met every criterion within its budget (True without refinement).
    errors : dict of int to str
        For ``errors="collect"``: each failed polygon's message, by index.

    ``batch[k]`` is polygon ``k`` as a :class:`PolygonMesh`; ``batch[a:b]`` polygons ``a`` to
    ``b - 1`` as a batch of their own, as for :class:`DelaunayBatch`.
    """

    _arrays = (
        *_Batch._arrays,
        "is_constrained",
        "vertex_of_point",
        "input_offsets",
        "refinement_complete",
    )
    _offsets_of: ClassVar[dict[str, str]] = {
        **_Batch._offsets_of,
        "is_constrained": "simplex_offsets",
        "vertex_of_point": "input_offsets",
    }
    is_constrained: NDArray[np.bool_]
    input_offsets: OffsetArray
    refinement_complete: NDArray[np.bool_]

    @overload
    def __getitem__(self, i: int) -> PolygonMesh: ...
    @overload
    def __getitem__(self, i: slice) -> PolygonBatch: ...
    def __getitem__(self, i: int | slice) -> PolygonMesh | PolygonBatch:
        return super().__getitem__(i)  # type: ignore[no-any-return]

    def _item(self, k: int) -> PolygonMesh:
        rows = {
            name: self._rows(name, self.simplex_offsets, k)
            for name in ("simplices", "neighbors", "is_constrained")
        }
        return PolygonMesh(
            points=self._rows("points", self.point_offsets, k),
            vertex_of_point=self._rows("vertex_of_point", self.input_offsets, k),
            refinement_complete=bool(self.refinement_complete[k]),
            **rows,
        )

    def __repr__(self) -> str:
        return (
            f"PolygonBatch(polygons={len(self)}, npoints={len(self.points)}, "
            f"nsimplex={len(self.simplices)}, errors={len(self.errors)})"
        )


def _polygon_parts(polygon: Any) -> tuple[Any, Sequence[Any]]:
    """(exterior, holes) of a shapely geometry, an (exterior, holes) pair, or a bare ring."""
    if hasattr(polygon, "exterior") or hasattr(polygon, "geoms"):
        return polygon, ()
    if isinstance(polygon, (tuple, list)) and len(polygon) == 2:
        try:
            is_pair = np.ndim(polygon[0]) == 2 or np.size(polygon[0]) == 0
        except ValueError:  # a ragged exterior: a pair whose holes differ in length, or bad
            is_pair = True
        if is_pair:
            return polygon[0], polygon[1]
    return polygon, ()


def _quick_ring(ring: Any) -> NDArray[Any] | None:
    """The ring as an array if it plainly is a numeric (k >= 3, 2) array, else None."""
    try:
        a = np.asarray(ring)
    except (TypeError, ValueError):
        return None
    return a if a.ndim == 2 and a.shape[1] == 2 and len(a) >= 3 and a.dtype.kind in "biuf" else None


def _polygon_error(polygon: Any, k: int) -> ValueError:
    """The error triangulate_polygon words for a polygon the batch found bad."""
    exterior, holes = _polygon_parts(polygon)
    try:
        _polygon_input(exterior, holes, prefix=f"polygons[{k}]: ")
    except ValueError as exc:
        return exc
    raise AssertionError(f"polygons[{k}] was found bad, but triangulate_polygon accepts it")


def _ring_arrays(
    polygons: Iterable[Any],
) -> tuple[list[Any], list[NDArray[Any]], list[int], dict[int, ValueError]]:
    """Every polygon, its rings as arrays (polygon by polygon), each ring's polygon, and the
    polygons that are plainly bad (worded by the single-polygon path)."""
    items: list[Any] = []
    rings: list[NDArray[Any]] = []
    owner: list[int] = []
    bad: dict[int, ValueError] = {}
    for k, polygon in enumerate(polygons):
        items.append(polygon)
        try:
            exterior, holes = _polygon_parts(polygon)
            parts = [_quick_ring(r) for _, r in _rings_of(exterior, list(holes))]
        except (TypeError, ValueError):
            parts = [None]
        arrays = [a for a in parts if a is not None]
        if len(arrays) < len(parts):
            bad[k] = _polygon_error(polygon, k)
            continue
        rings += arrays
        owner += [k] * len(arrays)
    return items, rings, owner, bad


def _rings_with_few_distinct(
    points: NDArray[np.float64], ring_of: NDArray[np.int64], rings: int
) -> NDArray[np.int64]:
    """The rings with fewer than 3 distinct points. Rings whose first three points differ
    pass at once; only the others are counted exactly."""
    sizes = np.bincount(ring_of, minlength=rings)
    start = np.cumsum(sizes) - sizes
    doubt = np.flatnonzero(sizes < 3)
    many = np.flatnonzero(sizes >= 3)
    a, b, c = (points[start[many] + i] for i in range(3))
    differ = (a != b).any(axis=1) & (a != c).any(axis=1) & (b != c).any(axis=1)
    doubt = np.concatenate([doubt, many[~differ]])
    if not len(doubt):
        return doubt
    sel = np.isin(ring_of, doubt)
    pts, rid = points[sel], ring_of[sel]
    order = np.lexsort((pts[:, 1], pts[:, 0], rid))
    ps, rs = pts[order], rid[order]
    new = np.ones(len(ps), dtype=bool)
    new[1:] = (rs[1:] != rs[:-1]) | (ps[1:] != ps[:-1]).any(axis=1)
    distinct = np.bincount(rs[new], minlength=rings)
    return doubt[distinct[doubt] < 3]


def _pack_polygons(
    polygons: Iterable[Any], errors: Errors
) -> tuple[_Packed, NDArray[np.int32], OffsetArray]:
    """The rings of every polygon as points and closing segments, as triangulate_polygon makes
    them (repeated consecutive points dropped, at least 3 distinct points per ring), checked and
    built for all rings at once."""
    items, rings, owner, bad = _ring_arrays(polygons)
    lengths = np.array([len(r) for r in rings], dtype=np.int64)
    ring_of = np.repeat(np.arange(len(rings)), lengths)
    points = np.concatenate(rings, dtype=np.float64) if rings else np.empty((0, 2))
    owners = np.array(owner, dtype=np.int64)

    def fail_rings(ring_ids: NDArray[Any]) -> NDArray[np.bool_]:
        """Marks the polygons of these rings bad; returns which points are still good."""
        for k in np.unique(owners[ring_ids]).tolist():
            bad.setdefault(k, _polygon_error(items[k], k))
        return ~np.isin(owners[ring_of], list(bad))

    good = np.ones(len(points), dtype=bool)
    if not math.isfinite(float(points.sum())):
        good &= fail_rings(ring_of[~np.isfinite(points).all(axis=1)])
    # Each point against its predecessor around its ring: equal ones are one vertex.
    first = np.cumsum(lengths) - lengths
    prev = np.arange(len(points)) - 1
    prev[first] = first + lengths - 1
    good &= (points != points[prev]).any(axis=1)
    # At least 3 distinct points in each ring.
    short = _rings_with_few_distinct(points[good], ring_of[good], len(rings))
    if len(short):
        good &= fail_rings(short)

    kept_ring = ring_of[good]
    ring_sizes = np.bincount(kept_ring, minlength=len(rings))
    poly_sizes = np.bincount(owners, weights=ring_sizes, minlength=len(items)).astype(np.int64)
    offsets = np.zeros(len(items) + 1, dtype=np.int64)
    np.cumsum(poly_sizes, out=offsets[1:])
    # Segments: each kept point to the next around its ring, as indices local to its polygon.
    pos = np.arange(len(kept_ring))
    ring_first = np.cumsum(ring_sizes) - ring_sizes
    nxt = pos + 1
    last = ring_first + ring_sizes - 1
    nxt[last[ring_sizes > 0]] = ring_first[ring_sizes > 0]
    base = offsets[owners[kept_ring]]
    segments = np.stack([pos - base, nxt - base], axis=1).astype(np.int32)
    seg_offsets = offsets.copy()  # one segment per point

    packed = _Packed(np.ascontiguousarray(points[good]), offsets, 0, errors)
    for k in sorted(bad):
        packed.fail(k, bad[k])
    return packed, segments, seg_offsets


def _interleave(
    first: NDArray[np.float64],
    first_offsets: OffsetArray,
    second: NDArray[np.float64],
    second_offsets: OffsetArray,
) -> tuple[NDArray[np.float64], OffsetArray]:
    """Per set, its rows of ``first`` then its rows of ``second``, with the new offsets."""
    sizes1, sizes2 = np.diff(first_offsets), np.diff(second_offsets)
    offsets = np.zeros(len(sizes1) + 1, dtype=np.int64)
    np.cumsum(sizes1 + sizes2, out=offsets[1:])
    out = np.empty((len(first) + len(second), 2))
    out[np.arange(len(first)) + np.repeat(second_offsets[:-1], sizes1)] = first
    out[np.arange(len(second)) + np.repeat(first_offsets[1:], sizes2)] = second
    return out, offsets


def triangulate_many_polygons(
    polygons: Iterable[Any],
    *,
    on_intersection: Literal["split", "raise"] = "split",
    conforming: Literal["delaunay", "gabriel"] | None = None,
    min_angle: float | None = None,
    max_area: float | None = None,
    max_edge: float | None = None,
    workers: int | None = None,
    errors: Errors = "raise",
    progress: ProgressArg = False,
) -> PolygonBatch:
    """Constrained triangulations of many polygons with holes at once, on every core.

    Each polygon is triangulated as :func:`~pydelaunay.triangulate_polygon` does it (the
    same core, so the same triangles in the same order), with ``conforming`` as
    ``triangulate_polygon(..., conforming=conforming)``, and with refinement parameters as
    ``triangulate_polygon(...).refine(min_angle, max_area, max_edge)`` does it.

    Parameters
    ----------
    polygons : iterable
        Each polygon is a shapely Polygon or MultiPolygon, an exterior ring (k, 2), or a pair
        ``(exterior, holes)`` with ``holes`` a sequence of rings.
    on_intersection : {"split", "raise"}
        "raise" makes a polygon whose rings cross an
        :class:`~pydelaunay.IntersectingConstraintsError` (collected with ``errors="collect"``).
    conforming : {None, "delaunay", "gabriel"}
        Split the constrained edges until each is a Delaunay (or Gabriel) edge, as
        :class:`~pydelaunay.ConstrainedDelaunay` does; a warning names the polygons where the
        splitting had to stop short. Refinement (below) starts from the unconformed
        triangulation, as ``refine()`` does: its meshes conform anyway.
    min_angle, max_area, max_edge : float, optional
        Refine every mesh (CGAL's Delaunay mesher) when any is given; ``min_angle`` is then
        20 degrees unless given.
    workers, errors, progress
        As for :func:`triangulate_many`; error messages name ``polygons[k]``.

    Examples
    --------
    >>> import pydelaunay as pdl
    >>> square = [[0, 0], [3, 0], [3, 3], [0, 3]]
    >>> hole = [[1, 1], [2, 1], [2, 2], [1, 2]]
    >>> res = pdl.triangulate_many_polygons([square, (square, [hole])])
    >>> [round(float(m.areas.sum()), 9) for m in res]
    [9.0, 8.0]
    """
    _check_errors_arg(errors)
    nworkers = _workers(workers)
    if on_intersection not in ("split", "raise"):
        raise ValueError(f"on_intersection must be 'split' or 'raise', not {on_intersection!r}")
    if conforming not in (None, "delaunay", "gabriel"):
        raise ValueError(f"conforming must be None, 'delaunay' or 'gabriel', not {conforming!r}")
    refine = None
    if (min_angle, max_area, max_edge) != (None, None, None):
        angle = 20.0 if min_angle is None else float(min_angle)
        _check_refine_args(angle, max_area, max_edge)
        _warn_above_guarantee(angle, "10,000,000 added points per polygon", stacklevel=3)
        refine = (angle, max_area or 0.0, max_edge or 0.0, 10_000_000, 0)
    packed, segments, segment_offsets = _pack_polygons(polygons, errors)
    with Progress(progress, len(packed.offsets) - 1, "triangulate_many_polygons", "sets") as report:
        out = _core.triangulate_polygons(
            packed.points,
            packed.offsets,
            segments,
            segment_offsets,
            packed.skip_mask,
            on_intersection == "raise",
            {None: 0, "delaunay": 1, "gabriel": 2}[conforming],
            refine,
            nworkers,
            report if report.enabled else None,
            on_main_thread(),
        )
    short = np.flatnonzero(out.pop("conforming_short")).tolist()
    if short:
        warnings.warn(
            f"conforming={conforming!r}: some constrained edges could not be split further "
            f"(doubles ran out, or the bound on added points was reached), in polygons {short}",
            stacklevel=2,
        )
    failed = np.flatnonzero(out.pop("refine_failed")).tolist()
    if failed:
        warnings.warn(
            "refinement stopped where CGAL's mesher failed on a near-degenerate triangle, in "
            f"polygons {failed} (each keeps the valid mesh reached before; lloyd_iterations "
            "skipped; refinement_complete False)",
            stacklevel=2,
        )
    batch = object.__new__(PolygonBatch)
    batch.errors = _core_errors(out.pop("errors"), packed, "polygons")
    batch.start = 0
    points, point_offsets = _interleave(
        packed.points, packed.offsets, out.pop("added_points"), out.pop("added_offsets")
    )
    out.update(
        points=points,
        point_offsets=point_offsets,
        input_offsets=packed.offsets,
        is_constrained=out["is_constrained"].view(bool),
        refinement_complete=out["refinement_complete"].view(bool),
    )
    batch._set_arrays(out)
    return batch
