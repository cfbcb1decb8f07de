"""Batches of polygons: `triangulate_many_polygons`."""

from __future__ import annotations

import warnings
from collections.abc import Iterable, Sequence
from typing import Any, ClassVar, Literal, overload

import numpy as np
from numpy.typing import NDArray

from .. import _core
from .._arrays import OffsetArray
from .._polygons import PackedRings, pack_rings, polygon_parts
from .._progress import Progress, ProgressArg, on_main_thread
from .._validation import as_flags, as_index_array, as_markers, as_offsets, state_field
from ..constrained import (
    ConstrainedDelaunay,
    _GivenArrays,
    _options,
    _options_from_state,
    _options_state,
    _refinement,
    _warn_above_guarantee,
)
from ..mesh_data import MeshInput
from ._base import _Batch, _checked_vertex_of_point, _core_errors
from ._packing import Errors, _check_errors_arg, _Packed, _workers

__all__ = ["PolygonBatch", "PolygonMesh", "triangulate_many_polygons"]


class PolygonMesh(_GivenArrays):
    """One polygon of a :class:`PolygonBatch`: a :class:`~pydelaunay.ConstrainedDelaunay`
    whose arrays are views of the batch's; what they do not hold comes from triangulating the
    polygon once more, on first use."""

    def __repr__(self) -> str:
        return f"PolygonMesh(npoints={self.npoints}, nsimplex={self.nsimplex})"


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

    ``batch[k]`` is polygon ``k`` as a :class:`~pydelaunay.ConstrainedDelaunay` whose arrays
    are views of the batch's (what they do not hold, as ``region`` or ``find_simplex``, comes
    from triangulating the polygon once more, on first use); ``batch[a:b]`` polygons ``a`` to
    ``b - 1`` as a batch of their own, as for :class:`DelaunayBatch`.
    """

    _arrays = (
        *_Batch._arrays,
        "is_constrained",
        "vertex_of_point",
        "input_offsets",
        "refinement_complete",
        "input_segments",
        "segment_offsets",
        "segment_markers",
    )
    _offsets_of: ClassVar[dict[str, str]] = {
        **_Batch._offsets_of,
        "is_constrained": "simplex_offsets",
        "vertex_of_point": "input_offsets",
        "input_segments": "segment_offsets",
        "segment_markers": "segment_offsets",
    }
    is_constrained: NDArray[np.bool_]
    input_offsets: OffsetArray
    refinement_complete: NDArray[np.bool_]
    #: Each polygon's ring segments (local indices), with ``segment_offsets``: with its ring
    #: points, what ``batch[k]`` triangulates again when it needs more than the arrays.
    input_segments: NDArray[np.int32]
    segment_offsets: OffsetArray
    #: The marker of each ring segment (its ring's, see ``ring_markers``), with
    #: ``segment_offsets``: each polygon's ``segment_markers``.
    segment_markers: NDArray[np.int32]
    _options: _core.ConstrainedOptions

    @overload
    def __getitem__(self, i: int) -> ConstrainedDelaunay: ...
    @overload
    def __getitem__(self, i: slice) -> PolygonBatch: ...
    def __getitem__(self, i: int | slice) -> ConstrainedDelaunay | PolygonBatch:
        return super().__getitem__(i)  # type: ignore[no-any-return]

    def _item(self, k: int) -> ConstrainedDelaunay:
        simplices, neighbors, is_constrained = (
            self._rows(name, self.simplex_offsets, k)
            for name in ("simplices", "neighbors", "is_constrained")
        )
        ring_points = self._rows("points", self.point_offsets, k)[
            : self.input_offsets[k + 1] - self.input_offsets[k]
        ]
        segments = self._rows("input_segments", self.segment_offsets, k)
        markers = self._rows("segment_markers", self.segment_offsets, k)
        options = self._options
        return PolygonMesh._from_arrays(
            self._rows("points", self.point_offsets, k),
            simplices,
            neighbors,
            is_constrained,
            vertex_of_point=self._rows("vertex_of_point", self.input_offsets, k),
            refinement_complete=bool(self.refinement_complete[k]),
            rebuild=lambda: _rebuilt(ring_points, segments, markers, options),
        )

    def _slice(self, s: slice) -> PolygonBatch:
        out = super()._slice(s)
        out._options = self._options
        return out

    @classmethod
    def concatenate(cls, batches: Sequence[PolygonBatch]) -> PolygonBatch:
        out = super().concatenate(batches)
        out._options = batches[0]._options
        return out

    def __getstate__(self) -> dict[str, Any]:
        return {**super().__getstate__(), "options": _options_state(self._options)}

    def _checked(self, arrays: dict[str, Any], ok: NDArray[np.bool_]) -> dict[str, NDArray[Any]]:
        out = super()._checked(arrays, ok)
        points, point_offsets = out["points"], out["point_offsets"]
        m = len(out["simplices"])
        out["is_constrained"] = as_flags(arrays["is_constrained"], "is_constrained", (m, 3))
        out["refinement_complete"] = as_flags(
            arrays["refinement_complete"], "refinement_complete", (len(ok),)
        )
        vertices = np.asarray(arrays["vertex_of_point"])
        input_offsets = as_offsets(arrays["input_offsets"], "input_offsets", len(ok), len(vertices))
        ninput = np.diff(input_offsets)
        longer = ninput > np.diff(point_offsets)
        if longer.any():
            raise ValueError(
                f"input_offsets gives more input points than points at row {int(np.argmax(longer))}"
            )
        out["vertex_of_point"] = _checked_vertex_of_point(vertices, input_offsets, ok)
        segments = np.asarray(arrays["input_segments"])
        segment_offsets = as_offsets(
            arrays["segment_offsets"], "segment_offsets", len(ok), len(segments)
        )
        nseg = np.diff(segment_offsets)
        segments = as_index_array(segments, "input_segments", 2, 0, np.repeat(ninput, nseg))
        ends = points[segments + np.repeat(point_offsets[:-1], nseg)[:, None]]
        same = (ends[:, 0] == ends[:, 1]).all(axis=1) & np.repeat(ok, nseg)
        if same.any():
            raise ValueError(
                f"input_segments has a zero-length segment at row {int(np.argmax(same))}"
            )
        markers = as_index_array(arrays["segment_markers"], "segment_markers", None, low=None)
        if len(markers) != len(segments):
            raise ValueError(
                f"segment_markers has {len(markers)} entries, for {len(segments)} segments"
            )
        return {
            **out,
            "input_offsets": input_offsets,
            "input_segments": segments,
            "segment_offsets": segment_offsets,
            "segment_markers": markers,
        }

    def __setstate__(self, state: dict[str, Any]) -> None:
        options = _options_from_state(state_field(state, "options"))
        super().__setstate__(state)
        self._options = options

    def __repr__(self) -> str:
        return (
            f"PolygonBatch(polygons={len(self)}, npoints={len(self.points)}, "
            f"nsimplex={len(self.simplices)}, errors={len(self.errors)})"
        )


def _rebuilt(
    points: NDArray[np.float64],
    segments: NDArray[np.int32],
    markers: NDArray[np.int32],
    options: _core.ConstrainedOptions,
) -> ConstrainedDelaunay:
    """Polygon k of a batch, triangulated again, with its segments' markers."""
    points, segments = np.ascontiguousarray(points), np.ascontiguousarray(segments)
    marks = MeshInput.checked(points, segments, segment_markers=markers)
    return ConstrainedDelaunay._built(points, segments, options, marks)


def _ring_markers(rings: PackedRings, ring_markers: Any) -> NDArray[np.int32]:
    """Each ring segment's marker: ``ring_markers[k][r]`` for ring r of polygon k, or r + 1."""
    sizes = np.diff(rings.offsets)
    first = rings.segment_ring[rings.offsets[:-1][sizes > 0]]
    local = rings.segment_ring - np.repeat(first, sizes[sizes > 0])
    if ring_markers is None:
        return (local + 1).astype(np.int32)
    given = list(ring_markers)
    if len(given) != len(rings.offsets) - 1:
        raise ValueError(
            f"ring_markers must have one entry per polygon ({len(rings.offsets) - 1}), "
            f"got {len(given)}"
        )
    out = np.empty(len(local), dtype=np.int32)
    for k, markers in enumerate(given):
        lo, hi = rings.offsets[k], rings.offsets[k + 1]
        count = int(local[lo:hi].max(initial=-1)) + 1
        if hi > lo:  # (a polygon left out has no segments)
            out[lo:hi] = as_markers(markers, f"ring_markers[{k}]", count)[local[lo:hi]]
    return out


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
    max_points: int | None = None,
    ring_markers: Sequence[Any] | None = None,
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
        "raise" makes a polygon whose ring crosses itself an
        :class:`~pydelaunay.IntersectingConstraintsError` (collected with ``errors="collect"``).
        Rings that cross each other or share an edge, holes outside their exterior or inside
        another hole, are errors either way, as for :func:`~pydelaunay.triangulate_polygon`.
    conforming : {None, "delaunay", "gabriel"}
        Split the constrained edges until each is a Delaunay (or Gabriel) edge, as
        :class:`~pydelaunay.ConstrainedDelaunay` does; a warning names the polygons where the
        splitting had to stop short. Refinement (below) starts from the unconformed
        triangulation, as ``refine()`` does: its meshes conform anyway.
    min_angle, max_area, max_edge : float, optional
        Refine every mesh (CGAL's Delaunay mesher) when any is given; ``min_angle`` is then
        20 degrees unless given.
    max_points : int, optional
        The point budget of each polygon's refinement, as ``refine(max_points=...)``: without
        it, a polygon whose bounds need more than 10 million added points is a ValueError for
        that polygon (collected with ``errors="collect"``).
    ring_markers : sequence, optional
        Per polygon, a marker per ring (as :func:`~pydelaunay.triangulate_polygon`'s); by
        default ring r of each polygon gets r + 1. Each ``batch[k]`` carries them
        (``edge_markers``, ``boundary_edges``, ``point_markers``).
    workers, errors, progress
        As for :func:`triangulate_many`; error messages name ``polygons[k]``. Ctrl-C stops
        within a fraction of a second, refinements included.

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
    options = _options(domain="nesting", conforming=conforming, on_intersection=on_intersection)
    if (min_angle, max_area, max_edge) != (None, None, None):
        _refinement(
            options, 20.0 if min_angle is None else min_angle, max_area, max_edge, 0, max_points
        )
        _warn_above_guarantee(
            options.min_angle,
            f"{_core.MAX_ADDED_POINTS:,} added points per polygon"
            if max_points is None
            else f"{options.max_points:,} points per polygon",
            stacklevel=3,
        )
    elif max_points is not None:
        raise ValueError("max_points bounds refinement: give min_angle, max_area or max_edge too")
    rings = pack_rings(polygons, polygon_parts, lambda k: f"polygons[{k}]: ")
    segment_markers = _ring_markers(rings, ring_markers)
    packed = _Packed(rings.points, rings.offsets, 0, errors)
    for k, error in rings.bad.items():
        packed.fail(k, error)
    with Progress(progress, len(packed.offsets) - 1, "triangulate_many_polygons", "sets") as report:
        out = _core.triangulate_polygons(
            packed.points,
            packed.offsets,
            rings.segments,
            rings.offsets,  # one segment per point
            packed.skip_mask,
            options,
            nworkers,
            report if report.enabled else None,
            on_main_thread(),
        )
    short = np.flatnonzero(~out.conforming_complete.view(bool)).tolist()
    if short:
        warnings.warn(
            f"conforming={conforming!r}: some constrained edges could not be split further "
            f"(doubles ran out, or the bound on added points was reached), in polygons {short}",
            stacklevel=2,
        )
    failed = np.flatnonzero(out.refine_failed).tolist()
    if failed:
        warnings.warn(
            "refinement stopped where CGAL's mesher failed on a near-degenerate triangle, in "
            f"polygons {failed} (each keeps the valid mesh reached before; lloyd_iterations "
            "skipped; refinement_complete False)",
            stacklevel=2,
        )
    batch = object.__new__(PolygonBatch)
    batch.errors = _core_errors(out.errors, packed, "polygons")
    batch.start = 0
    batch._options = options
    points, point_offsets = _interleave(
        packed.points, packed.offsets, out.added_points, out.added_offsets
    )
    batch._set_arrays(
        {
            "points": points,
            "point_offsets": point_offsets,
            "simplices": out.simplices,
            "simplex_offsets": out.simplex_offsets,
            "neighbors": out.neighbors,
            "is_constrained": out.is_constrained.view(bool),
            "vertex_of_point": out.vertex_of_point,
            "input_offsets": packed.offsets,
            "refinement_complete": out.refinement_complete.view(bool),
            "input_segments": rings.segments,
            "segment_offsets": rings.offsets,
            "segment_markers": segment_markers,
        }
    )
    return batch
