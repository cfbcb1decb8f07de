"""Per-polygon markers, attributes and regions of a polygon batch: checked polygon by polygon
(a bad entry fails its polygon only), packed as ragged arrays beside the ring points, and the
polygons with region seeds triangulated as ``triangulate_polygon(...).refine(...)`` does it
(their seeds need the unrefined mesh: which region each marks, the area bounds it gives)."""

from __future__ import annotations

import os
import threading
from collections.abc import Callable, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ThreadPoolExecutor, as_completed, wait
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .. import _core
from .._arrays import IndexArray, OffsetArray
from .._polygons import PackedRings
from .._validation import as_attributes, as_markers, as_regions
from ..constrained import ConstrainedDelaunay, _check_seeds, _options_from_state, _options_state
from ..mesh_data import MeshInput
from ._packing import _Packed

#: What the core or the pipeline may raise for one polygon (as the C++ batch collects them).
_POLYGON_ERRORS = (ValueError, _core.CGALError, MemoryError)


@dataclass
class PolygonMarks:
    """The batch's ``vertex_markers`` and ``point_attributes`` (with ``input_offsets``) and
    ``regions`` (with ``region_offsets``)."""

    vertex_markers: IndexArray
    point_attributes: NDArray[np.float64]
    regions: NDArray[np.float64]
    region_offsets: OffsetArray


def _entries(given: Sequence[Any] | None, name: str, count: int) -> list[Any] | None:
    if given is None:
        return None
    entries = list(given)
    if len(entries) != count:
        raise ValueError(f"{name} must have one entry per polygon ({count}), got {len(entries)}")
    return entries


def _fail(packed: _Packed, k: int, exc: Exception) -> None:
    """Polygon k's entry is bad: the error, named after the polygon, raised or collected."""
    error = type(exc)(f"polygons[{packed.start + k}]: {exc}")
    if not packed.collect:
        raise error from exc
    packed.fail(k, error)  # type: ignore[arg-type]


def checked_marks(
    rings: PackedRings,
    packed: _Packed,
    vertex_markers: Sequence[Any] | None,
    point_attributes: Sequence[Any] | None,
    regions: Sequence[Any] | None,
) -> PolygonMarks:
    """Each polygon's entries checked as triangulate_polygon checks them (its seeds against
    its own rings), packed; a polygon with a bad entry fails (``packed.fail``)."""
    count = len(packed.offsets) - 1
    offsets = packed.offsets
    sizes = np.diff(offsets)
    markers = _entries(vertex_markers, "vertex_markers", count)
    attributes = _entries(point_attributes, "point_attributes", count)
    seeds = _entries(regions, "regions", count)
    out_markers = np.zeros(offsets[-1], dtype=np.int32)
    for k, entry in enumerate(markers or ()):
        if entry is None or packed.skip[k]:
            continue
        try:
            out_markers[offsets[k] : offsets[k + 1]] = as_markers(
                entry, f"vertex_markers[{k}]", int(sizes[k])
            )
        except ValueError as exc:
            _fail(packed, k, exc)
    given: dict[int, NDArray[np.float64]] = {}
    first = -1
    for k, entry in enumerate(attributes or ()):
        if entry is None or packed.skip[k]:
            continue
        try:
            values = as_attributes(entry, f"point_attributes[{k}]", int(sizes[k]))
            if first >= 0 and values.shape[1] != given[first].shape[1]:
                raise ValueError(
                    f"point_attributes[{k}] has {values.shape[1]} attributes per point, but "
                    f"point_attributes[{first}] has {given[first].shape[1]}: every polygon's "
                    "must have as many"
                )
        except ValueError as exc:
            _fail(packed, k, exc)
            continue
        given[k] = values
        first = k if first < 0 else first
    out_attributes = np.zeros((offsets[-1], given[first].shape[1] if given else 0))
    for k, values in given.items():
        if not packed.skip[k]:
            out_attributes[offsets[k] : offsets[k + 1]] = values
    found: dict[int, NDArray[np.float64]] = {}
    for k, entry in enumerate(seeds or ()):
        if entry is None or packed.skip[k]:
            continue
        try:
            found[k] = as_regions(entry, f"regions[{k}]")
            segments = rings.segments[rings.offsets[k] : rings.offsets[k + 1]]
            points = packed.points[offsets[k] : offsets[k + 1]]
            _check_seeds(points, segments, found[k][:, :2], f"regions[{k}]")
        except ValueError as exc:
            found.pop(k, None)
            _fail(packed, k, exc)
    counts = np.zeros(count, dtype=np.int64)
    for k, rows in found.items():
        counts[k] = len(rows)
    region_offsets = np.zeros(count + 1, dtype=np.int64)
    np.cumsum(counts, out=region_offsets[1:])
    out_regions = np.concatenate([np.zeros((0, 4)), *(found[k] for k in sorted(found))])
    return PolygonMarks(out_markers, out_attributes, out_regions, region_offsets)


def polygon_input(
    points: NDArray[np.float64],
    segments: IndexArray,
    segment_markers: IndexArray,
    vertex_markers: IndexArray,
    point_attributes: NDArray[np.float64],
    regions: NDArray[np.float64],
) -> MeshInput:
    """One polygon's rows of the batch's arrays, as the mesh's input."""
    return MeshInput.checked(
        points, segments, vertex_markers, segment_markers, point_attributes, regions.tolist()
    )


def _unrefined(options: _core.ConstrainedOptions) -> _core.ConstrainedOptions:
    state = _options_state(options)
    state.update(refine=False, area_field=None)
    return _options_from_state(state)


def polygon_mesh(
    points: NDArray[np.float64],
    segments: IndexArray,
    marks: MeshInput,
    options: _core.ConstrainedOptions,
    progress: Callable[[int, int], object] | None = None,
) -> tuple[ConstrainedDelaunay, NDArray[np.int64]]:
    """One polygon triangulated as ``triangulate_polygon(...)``, refined as its ``refine(...)``
    (the regions' area bounds over the unrefined mesh), and the seeds that lie outside its
    domain. Raises where two seeds of one region disagree, as the constructor does, and where
    ``progress`` (called every few milliseconds of the core's work) raises."""
    points, segments = np.ascontiguousarray(points), np.ascontiguousarray(segments)
    if not len(marks.regions):
        built = ConstrainedDelaunay._built(points, segments, options, marks, progress)
        return built, np.zeros(0, np.int64)
    base = options if not options.refine else _unrefined(options)
    unrefined = ConstrainedDelaunay._built(points, segments, base, marks, progress)
    lost = np.flatnonzero(unrefined.find_simplex(marks.regions[:, :2]) < 0)
    field = unrefined._field(None)  # (the region data: raises for disagreeing seeds)
    if not options.refine:
        return unrefined, lost
    refined = _options_from_state(_options_state(options))
    refined.area_field = field
    return ConstrainedDelaunay._built(points, segments, refined, marks, progress), lost


@dataclass
class Replaced:
    """The polygons the batch triangulated one by one (with region seeds), by local index."""

    meshes: dict[int, ConstrainedDelaunay]
    lost: dict[int, NDArray[np.int64]]


class _Stopped(Exception):
    """Raised in a worker's progress callback once the batch is being abandoned."""


def triangulate_seeded(
    packed: _Packed,
    rings: PackedRings,
    segment_markers: IndexArray,
    marks: PolygonMarks,
    options: _core.ConstrainedOptions,
    workers: int = 0,
) -> Replaced:
    """The polygons with region seeds, one by one on `workers` threads (0: one per core; the
    core runs without the GIL); a failure fails its polygon only, reported in polygon order.
    Ctrl-C stops the workers within milliseconds, their cores polling a flag the main thread
    sets."""
    out = Replaced({}, {})
    with_seeds = np.flatnonzero((np.diff(marks.region_offsets) > 0) & (packed.skip == 0))

    def one(k: int, progress: Callable[[int, int], object] | None) -> Any:
        lo, hi = packed.offsets[k], packed.offsets[k + 1]
        s0, s1 = rings.offsets[k], rings.offsets[k + 1]
        points, segments = packed.points[lo:hi], rings.segments[s0:s1]
        regions = marks.regions[marks.region_offsets[k] : marks.region_offsets[k + 1]]
        given = polygon_input(
            points,
            segments,
            segment_markers[s0:s1],
            marks.vertex_markers[lo:hi],
            marks.point_attributes[lo:hi],
            regions,
        )
        try:
            return polygon_mesh(points, segments, given, options, progress)
        except _POLYGON_ERRORS as exc:
            return exc

    results: dict[int, Any] = {}
    threads = min(workers or os.cpu_count() or 1, len(with_seeds))
    if threads <= 1:
        for k in with_seeds.tolist():  # on this thread: the core polls for Ctrl-C itself
            results[k] = one(k, None)
    else:
        stop = threading.Event()

        def check(*_: object) -> None:
            if stop.is_set():
                raise _Stopped

        def run(k: int) -> tuple[int, Any]:
            return k, one(k, check)

        # A few polygons per thread in flight at a time (not a future per polygon of a batch of
        # millions), and Ctrl-C anywhere here stops the workers before the pool is joined.
        pending: set[Future[tuple[int, Any]]] = set()
        with ThreadPoolExecutor(threads) as pool:
            try:
                for k in with_seeds.tolist():
                    pending.add(pool.submit(run, k))
                    if len(pending) >= 4 * threads:
                        done, pending = wait(pending, return_when=FIRST_COMPLETED)
                        results.update(future.result() for future in done)
                results.update(future.result() for future in as_completed(pending))
            except BaseException:  # Ctrl-C (or a worker's unexpected error): stop the rest
                stop.set()
                for future in pending:
                    future.cancel()
                raise
    for k in sorted(results):
        if isinstance(results[k], Exception):
            _fail(packed, k, results[k])
        else:
            out.meshes[k], out.lost[k] = results[k]
    return out


def spliced(
    values: NDArray[Any], offsets: OffsetArray, rows: dict[int, NDArray[Any]]
) -> tuple[NDArray[Any], OffsetArray]:
    """A ragged array (with ``offsets``) with set k's rows replaced by ``rows[k]``."""
    sizes = np.diff(offsets)
    pieces, previous = [], 0
    for k in sorted(rows):
        pieces += [values[offsets[previous] : offsets[k]], rows[k].reshape(-1, *values.shape[1:])]
        sizes[k] = len(rows[k])
        previous = k + 1
    pieces.append(values[offsets[previous] :])
    out_offsets = np.zeros(len(offsets), dtype=np.int64)
    np.cumsum(sizes, out=out_offsets[1:])
    return np.concatenate(pieces).astype(values.dtype, copy=False), out_offsets
