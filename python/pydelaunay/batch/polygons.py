"""Batches of polygons: `triangulate_many_polygons`."""

from __future__ import annotations

import math
import warnings
from collections.abc import Iterable, Sequence
from typing import Any, ClassVar, Literal, overload

import numpy as np
from numpy.typing import NDArray

from .. import _core
from .._arrays import IndexArray, OffsetArray
from .._progress import Progress, ProgressArg, on_main_thread
from ..constrained import (
    _check_refine_args,
    _polygon_input,
    _rings_of,
    _warn_above_guarantee,
)
from ._base import _Batch, _core_errors
from ._packing import Errors, _check_errors_arg, _Packed, _workers

__all__ = ["PolygonBatch", "PolygonMesh", "triangulate_many_polygons"]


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
