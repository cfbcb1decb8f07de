"""Batches of Delaunay triangulations: `triangulate_many`, `iter_triangulate_many`."""

from __future__ import annotations

import operator
from collections.abc import Iterable, Iterator
from itertools import islice
from typing import Any, ClassVar, overload

import numpy as np
from numpy.typing import NDArray

from .. import _core
from .._arrays import IndexArray, OffsetArray
from .._progress import Progress, ProgressArg, on_main_thread
from .._validation import as_count, as_index_array, as_offsets
from ..delaunay import Delaunay
from ._base import _Batch, _checked_vertex_of_point, _core_errors
from ._packing import Errors, _check_errors_arg, _pack, _pack_list, _Packed, _workers

__all__ = ["DelaunayBatch", "iter_triangulate_many", "triangulate_many"]

#: Sets per chunk when triangulating an iterable that has no length.
DEFAULT_CHUNK_SIZE = 10_000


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
        # Its core is built on its first query: most uses of a batch never query its sets.
        return Delaunay._from_arrays(
            self._rows("points", self.point_offsets, k),
            self._rows("vertex_of_point", self.point_offsets, k),
            self._rows("simplices", self.simplex_offsets, k),
            self._rows("neighbors", self.simplex_offsets, k),
            self._rows("hull_loops", self.hull_offsets, k),
            int(self.dimensions[k]),
        )

    def _checked(self, arrays: dict[str, Any], ok: NDArray[np.bool_]) -> dict[str, NDArray[Any]]:
        out = super()._checked(arrays, ok)
        point_offsets, simplex_offsets = out["point_offsets"], out["simplex_offsets"]
        out["vertex_of_point"] = _checked_vertex_of_point(
            arrays["vertex_of_point"], point_offsets, ok
        )
        dimensions = as_index_array(arrays["dimensions"], "dimensions", None, -1, 3, np.int8)
        if len(dimensions) != len(ok):
            raise ValueError(f"dimensions must have {len(ok)} entries, got {len(dimensions)}")
        loops = np.asarray(arrays["hull_loops"])
        hull_offsets = as_offsets(arrays["hull_offsets"], "hull_offsets", len(ok), len(loops))
        nloop = np.diff(hull_offsets)
        planar = (dimensions == 2) & ok
        flat = ((np.diff(simplex_offsets) > 0) != planar) | ((nloop > 0) != planar)
        if flat.any():
            raise ValueError(
                f"dimensions does not match simplices and hull_loops at row {int(np.argmax(flat))}"
            )
        out["hull_loops"] = as_index_array(
            loops, "hull_loops", None, 0, np.repeat(np.diff(point_offsets), nloop)
        )
        return {**out, "dimensions": dimensions, "hull_offsets": hull_offsets}

    def __repr__(self) -> str:
        return (
            f"DelaunayBatch(sets={len(self)}, npoints={len(self.points)}, "
            f"nsimplex={len(self.simplices)}, errors={len(self.errors)})"
        )


#: The arrays of a batch that the core computes (the others are its input).
_FROM_CORE = (
    "vertex_of_point",
    "dimensions",
    "simplices",
    "simplex_offsets",
    "neighbors",
    "hull_loops",
    "hull_offsets",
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
    batch.errors = _core_errors(out.errors, packed, "sets")
    batch.start = packed.start
    arrays = {name: getattr(out, name) for name in _FROM_CORE}
    batch._set_arrays({**arrays, "points": packed.points, "point_offsets": packed.offsets})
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
    _chunk_size(chunk_size)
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

    def __call__(self, done: int, total: int | None = None) -> None:
        super().__call__(self.chunk_start + done, total)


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
    size = _chunk_size(chunk_size)
    # Arguments are checked now, the chunks are read as the caller asks for them.
    return _chunks(iter(sets), operator.length_hint(sets), size, nworkers, errors, progress)


def _chunk_size(chunk_size: Any) -> int:
    if chunk_size is None:
        return DEFAULT_CHUNK_SIZE
    return as_count(
        chunk_size, "chunk_size", minimum=1, what=f"chunk_size must be at least 1, got {chunk_size}"
    )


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
