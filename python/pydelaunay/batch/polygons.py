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
from .._validation import (
    as_attributes,
    as_flags,
    as_index_array,
    as_markers,
    as_offsets,
    as_regions,
    state_field,
)
from ..constrained import (
    ConstrainedDelaunay,
    _GivenArrays,
    _options,
    _options_from_state,
    _options_state,
    _refinement,
    _warn_above_guarantee,
)
from ._base import _Batch, _checked_vertex_of_point, _core_errors
from ._packing import Errors, _check_errors_arg, _Packed, _workers
from ._polygon_marks import (
    checked_marks,
    polygon_input,
    polygon_mesh,
    spliced,
    triangulate_seeded,
)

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
        "vertex_markers",
        "point_attributes",
        "regions",
        "region_offsets",
    )
    _offsets_of: ClassVar[dict[str, str]] = {
        **_Batch._offsets_of,
        "is_constrained": "simplex_offsets",
        "vertex_of_point": "input_offsets",
        "input_segments": "segment_offsets",
        "segment_markers": "segment_offsets",
        "vertex_markers": "input_offsets",
        "point_attributes": "input_offsets",
        "regions": "region_offsets",
    }
    #: Optional in a pickled state (batches pickled before they carried them): none given.
    _optional = ("vertex_markers", "point_attributes", "regions", "region_offsets")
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
    #: Each polygon's ``vertex_markers`` (zeros where none were given), with ``input_offsets``.
    vertex_markers: NDArray[np.int32]
    #: Each polygon's ``point_attributes``, (N, a), with ``input_offsets`` (zeros where none).
    point_attributes: NDArray[np.float64]
    #: Each polygon's region seeds ``(x, y, attribute, max_area)``, with ``region_offsets``.
    regions: NDArray[np.float64]
    region_offsets: OffsetArray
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
        given = (
            self._rows("segment_markers", self.segment_offsets, k),
            self._rows("vertex_markers", self.input_offsets, k),
            self._rows("point_attributes", self.input_offsets, k),
            self._rows("regions", self.region_offsets, k),
        )
        options = self._options
        return PolygonMesh._from_arrays(
            self._rows("points", self.point_offsets, k),
            simplices,
            neighbors,
            is_constrained,
            vertex_of_point=self._rows("vertex_of_point", self.input_offsets, k),
            refinement_complete=bool(self.refinement_complete[k]),
            rebuild=lambda: _rebuilt(ring_points, segments, given, options),
        )

    def _slice(self, s: slice) -> PolygonBatch:
        out = super()._slice(s)
        out._options = self._options
        return out

    @classmethod
    def concatenate(cls, batches: Sequence[PolygonBatch]) -> PolygonBatch:
        widths = sorted({b.point_attributes.shape[1] for b in batches})
        if len(widths) > 1:
            raise ValueError(
                f"batches must have as many point_attributes per point, got widths {widths}"
            )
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
            **_checked_marks_state(arrays, input_offsets),
        }

    def __setstate__(self, state: dict[str, Any]) -> None:
        options = _options_from_state(state_field(state, "options"))
        if isinstance(state, dict):
            state = {**dict.fromkeys(self._optional), **state}
        super().__setstate__(state)
        self._options = options

    def __repr__(self) -> str:
        return (
            f"PolygonBatch(polygons={len(self)}, npoints={len(self.points)}, "
            f"nsimplex={len(self.simplices)}, errors={len(self.errors)})"
        )


def _checked_marks_state(arrays: dict[str, Any], input_offsets: OffsetArray) -> dict[str, Any]:
    """A pickled batch's markers, attributes and regions (none, where the state has none)."""
    sets, n = len(input_offsets) - 1, int(input_offsets[-1])
    vertex_markers = arrays["vertex_markers"]
    if vertex_markers is None:
        vertex_markers = np.zeros(n, dtype=np.int32)
    vertex_markers = as_index_array(vertex_markers, "vertex_markers", None, low=None)
    if len(vertex_markers) != n:
        raise ValueError(f"vertex_markers has {len(vertex_markers)} entries, for {n} points")
    attributes = arrays["point_attributes"]
    attributes = as_attributes(
        np.zeros((n, 0)) if attributes is None else attributes, "point_attributes", n
    )
    regions, offsets = arrays["regions"], arrays["region_offsets"]
    if (regions is None) != (offsets is None):
        raise ValueError("regions and region_offsets go together: the state has only one")
    if regions is None:
        regions, offsets = np.zeros((0, 4)), np.zeros(sets + 1, dtype=np.int64)
    regions = np.asarray(regions)
    if regions.dtype != np.float64 or regions.ndim != 2 or regions.shape[1] != 4:
        raise ValueError(
            f"regions must be a float64 array of shape (R, 4), got {regions.dtype} of shape "
            f"{regions.shape}"
        )
    regions = as_regions(regions.tolist())
    offsets = as_offsets(offsets, "region_offsets", sets, len(regions))
    return {
        "vertex_markers": vertex_markers,
        "point_attributes": attributes,
        "regions": regions,
        "region_offsets": offsets,
    }


def _rebuilt(
    points: NDArray[np.float64],
    segments: NDArray[np.int32],
    given: tuple[NDArray[Any], ...],
    options: _core.ConstrainedOptions,
) -> ConstrainedDelaunay:
    """Polygon k of a batch, triangulated again, with its markers, attributes and regions."""
    points, segments = np.ascontiguousarray(points), np.ascontiguousarray(segments)
    return polygon_mesh(points, segments, polygon_input(points, segments, *given), options)[0]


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
    vertex_markers: Sequence[Any] | None = None,
    point_attributes: Sequence[Any] | None = None,
    regions: Sequence[Any] | None = None,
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
    vertex_markers, point_attributes, regions : sequence, optional
        Per polygon, its entry as :func:`~pydelaunay.triangulate_polygon` takes it (None: the
        polygon has none): ``vertex_markers`` (n_k,) and ``point_attributes`` (n_k,) or
        (n_k, a) over the polygon's points in triangulate_polygon's order (each ring's points
        in turn, exterior first, without repeated consecutive points or a closing repeat:
        ``batch[k].points[:n_k]``), and ``regions`` rows ``(x, y, attribute[, max_area])``.
        Every polygon's ``point_attributes`` must have the same ``a``; a polygon given None
        gets zeros. Each ``batch[k]`` carries them as triangulate_polygon's mesh does
        (``point_markers``, ``point_attributes``, ``triangle_attributes``), and a region's
        ``max_area`` bounds its refinement as ``refine()`` does. The polygons with region seeds
        are triangulated apart from the others (a seed needs its polygon's unrefined mesh), a
        few at a time on ``workers`` threads; a seed outside its polygon's domain warns, naming
        the polygons. A bad entry fails its polygon (``errors="collect"``: that polygon only).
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
    marks = checked_marks(rings, packed, vertex_markers, point_attributes, regions)
    seeded = triangulate_seeded(packed, rings, segment_markers, marks, options, nworkers)
    skip = packed.skip_mask
    if seeded.meshes:
        skip = packed.skip.copy()
        skip[list(seeded.meshes)] = 1
    with Progress(progress, len(packed.offsets) - 1, "triangulate_many_polygons", "sets") as report:
        out = _core.triangulate_polygons(
            packed.points,
            packed.offsets,
            rings.segments,
            rings.offsets,  # one segment per point
            skip,
            options,
            nworkers,
            report if report.enabled else None,
            on_main_thread(),
        )
    arrays = _arrays_of(out, packed.offsets, seeded.meshes)
    lost = sorted(k for k, seeds in seeded.lost.items() if len(seeds))
    if lost:
        warnings.warn(
            f"regions: seeds lie outside the domain or in a hole and mark nothing, in polygons "
            f"{lost}",
            stacklevel=2,
        )
    short = np.flatnonzero(~arrays.pop("conforming_complete")).tolist()
    if short:
        warnings.warn(
            f"conforming={conforming!r}: some constrained edges could not be split further "
            f"(doubles ran out, or the bound on added points was reached), in polygons {short}",
            stacklevel=2,
        )
    failed = np.flatnonzero(arrays.pop("refine_failed")).tolist()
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
        packed.points, packed.offsets, arrays.pop("added_points"), arrays.pop("added_offsets")
    )
    batch._set_arrays(
        {
            **arrays,
            "points": points,
            "point_offsets": point_offsets,
            "input_offsets": packed.offsets,
            "input_segments": rings.segments,
            "segment_offsets": rings.offsets,
            "segment_markers": segment_markers,
            "vertex_markers": marks.vertex_markers,
            "point_attributes": marks.point_attributes,
            "regions": marks.regions,
            "region_offsets": marks.region_offsets,
        }
    )
    return batch


def _arrays_of(
    out: _core.PolygonBatch, input_offsets: OffsetArray, meshes: dict[int, ConstrainedDelaunay]
) -> dict[str, NDArray[Any]]:
    """The core's arrays, with the polygons triangulated one by one (``meshes``) put in."""
    arrays: dict[str, NDArray[Any]] = {
        "added_points": out.added_points,
        "added_offsets": out.added_offsets,
        "simplices": out.simplices,
        "simplex_offsets": out.simplex_offsets,
        "neighbors": out.neighbors,
        "is_constrained": out.is_constrained.view(bool),
        "vertex_of_point": out.vertex_of_point,
        "refinement_complete": out.refinement_complete.view(bool),
        "refine_failed": out.refine_failed.view(bool),
        "conforming_complete": out.conforming_complete.view(bool),
    }
    if not meshes:
        return arrays
    for name in ("vertex_of_point", "refinement_complete", "refine_failed", "conforming_complete"):
        arrays[name] = arrays[name].copy()
    for k, mesh in meshes.items():
        result = mesh._result
        lo, hi = input_offsets[k], input_offsets[k + 1]
        arrays["vertex_of_point"][lo:hi] = result.vertex_of_point
        arrays["refinement_complete"][k] = result.refinement_complete
        arrays["refine_failed"][k] = bool(result.refine_failure)
        arrays["conforming_complete"][k] = result.conforming_complete
    arrays["added_points"], arrays["added_offsets"] = spliced(
        out.added_points,
        out.added_offsets,
        {k: m._result.arrays.added_points for k, m in meshes.items()},
    )
    simplex_offsets = out.simplex_offsets
    for name, rows in (
        ("simplices", {k: m.simplices for k, m in meshes.items()}),
        ("neighbors", {k: m.neighbors for k, m in meshes.items()}),
        ("is_constrained", {k: m.is_constrained for k, m in meshes.items()}),
    ):
        arrays[name], arrays["simplex_offsets"] = spliced(arrays[name], simplex_offsets, rows)
    return arrays
