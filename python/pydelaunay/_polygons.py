"""Polygons as rings: reading them (arrays or shapely geometries) into points and closing
segments, for one polygon or a batch at once, and a polygon as a domain (``polygon_domain``).

Low-level: imports only ``_core``, ``_arrays`` and ``_validation``.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from . import _core
from ._arrays import IndexArray, OffsetArray, _query_points, all_finite
from ._validation import ArgumentTypeError, as_points

__all__ = ["PackedRings", "PolygonDomain", "pack_rings", "polygon_domain", "polygon_parts"]


def box_ring(polygon: Any) -> NDArray[np.float64] | None:
    """The ring of a box ``(xmin, ymin, xmax, ymax)`` (four real numbers, xmin < xmax and
    ymin < ymax), counter-clockwise; None for anything else."""
    if isinstance(polygon, (str, bytes)) or hasattr(polygon, "geom_type"):
        return None
    try:
        raw = np.asarray(polygon)
    except (TypeError, ValueError):
        return None
    if raw.shape != (4,) or raw.dtype.kind not in "iuf":
        return None
    xmin, ymin, xmax, ymax = raw.astype(np.float64).tolist()
    if not (xmin < xmax and ymin < ymax and np.isfinite(raw.astype(np.float64)).all()):
        raise ValueError(
            f"a box must have xmin < xmax and ymin < ymax (finite), got {raw.tolist()}"
        )
    return np.array([[xmin, ymin], [xmax, ymin], [xmax, ymax], [xmin, ymax]], dtype=np.float64)


def _unboxed(ring: Any) -> Any:
    """A box as its ring; any other ring as it is."""
    box = box_ring(ring)
    return ring if box is None else box


def _geometry(polygon: Any) -> bool:
    """Whether ``polygon`` is a shapely Polygon or MultiPolygon; TypeError for other shapely
    geometries (and GeoSeries), naming the type."""
    kind = getattr(polygon, "geom_type", None)
    if kind is None:
        return False
    if isinstance(kind, str) and kind in ("Polygon", "MultiPolygon"):
        return True
    shown = f"shapely {kind}" if isinstance(kind, str) else type(polygon).__name__
    raise ArgumentTypeError(
        "a polygon must be a box (xmin, ymin, xmax, ymax), a ring (k, 2), rings, or a shapely "
        f"Polygon or MultiPolygon, not a {shown}"
    )


def polygon_parts(polygon: Any) -> tuple[Any, Sequence[Any]]:
    """(exterior, holes) of a shapely geometry, an (exterior, holes) pair, a box, or a bare
    ring."""
    if _geometry(polygon):
        return polygon, ()
    box = box_ring(polygon)
    if box is not None:
        return box, ()
    if isinstance(polygon, (tuple, list)) and len(polygon) == 2:
        try:
            is_pair = np.ndim(polygon[0]) == 2 or np.size(polygon[0]) == 0
            is_pair = is_pair or _geometry(polygon[0]) or box_ring(polygon[0]) is not None
        except ValueError:  # a ragged exterior: a pair whose holes differ in length, or bad
            is_pair = True
        if is_pair:
            return polygon[0], polygon[1]
    return polygon, ()


def _rings_of(exterior: Any, holes: Sequence[Any]) -> list[tuple[str, Any, int]]:
    """(name, ring, shell) for every ring, from arrays or a shapely Polygon / MultiPolygon:
    ``shell`` is the index (in this list) of the ring's exterior, the ring's own for an
    exterior, -1 for a hole of whichever exterior holds it (``holes`` given with a shapely
    MultiPolygon)."""
    exterior = exterior if _geometry(exterior) else _unboxed(exterior)
    holes = [_unboxed(r) for r in holes]
    geoms = getattr(exterior, "geoms", None)
    if hasattr(exterior, "exterior") or geoms is not None:
        polygons = list(geoms) if geoms is not None else [exterior]
        rings: list[tuple[str, Any, int]] = []
        for k, poly in enumerate(polygons):
            shell = len(rings)
            rings.append((f"polygon {k} exterior", np.asarray(poly.exterior.coords), shell))
            rings += [
                (f"polygon {k} hole {h}", np.asarray(r.coords), shell)
                for h, r in enumerate(poly.interiors)
            ]
        shell = 0 if len(polygons) == 1 else -1
        return rings + [(f"holes[{h}]", r, shell) for h, r in enumerate(holes)]
    return [("exterior", exterior, 0)] + [(f"holes[{h}]", r, 0) for h, r in enumerate(holes)]


def _quick_ring(ring: Any) -> NDArray[Any] | None:
    """The ring as an array if it plainly is a numeric (k >= 3, 2) array, else None."""
    try:
        a = np.asarray(ring)
    except (TypeError, ValueError):
        return None
    if not (a.ndim == 2 and a.shape[1] == 2 and len(a) >= 3 and a.dtype.kind in "biuf"):
        return None
    # Integers that float64 may round: through the validator, which checks the conversion.
    wide = a.dtype.kind in "iu" and a.dtype.itemsize >= 8
    return None if wide and (a.min() < -(2**53) or a.max() > 2**53) else a


def _ring_array(ring: Any, name: str) -> NDArray[Any]:
    """The ring as an array of at least 3 points: at once if it plainly is a numeric one, else
    through the validator (which converts, or says what is wrong); ValueError if neither."""
    quick = _quick_ring(ring)
    if quick is not None:
        return quick
    a = as_points(ring, name)
    if len(a) < 3:
        raise ValueError(f"{name} has fewer than 3 points")  # worded by _polygon_error
    return a


def _polygon_error(exterior: Any, holes: Sequence[Any], prefix: str) -> ValueError:
    """Why a polygon that the vectorized checks found bad is bad, ring by ring: its first
    bad ring by name (after ``prefix``)."""
    for name, ring, _ in _rings_of(exterior, list(holes)):
        try:
            pts = as_points(ring, prefix + name)
        except ValueError as exc:  # shape, type or finiteness
            return exc
        # Repeated consecutive points (a closed ring's last point among them) are one vertex.
        pts = pts[np.any(pts != np.roll(pts, 1, axis=0), axis=1)] if len(pts) > 1 else pts
        if len(np.unique(pts, axis=0)) < 3:
            return ValueError(
                f"{prefix}{name} must have at least 3 distinct points, got {len(pts)}"
            )
    raise AssertionError(f"{prefix}the polygon was found bad, but each of its rings is good")


@dataclass
class PackedRings:
    """Polygons as ragged points and segments: polygon k is ``points[offsets[k]:offsets[k +
    1]]`` with the segments ``segments[offsets[k]:offsets[k + 1]]`` (one per point, local
    indices), ``segment_ring`` the ring of each segment (numbered over all polygons, exterior
    first, as listed); ``bad`` maps the polygons left out (no points) to their error."""

    points: NDArray[np.float64]
    offsets: OffsetArray
    segments: NDArray[np.int32]
    bad: dict[int, ValueError]
    segment_ring: NDArray[np.int64]


@dataclass
class _RingList:
    """Every polygon's (exterior, holes), its rings as arrays (polygon by polygon) with each
    ring's polygon and shell (as in ``_rings_of``), and the polygons already known to be bad."""

    items: list[tuple[Any, Sequence[Any]]]
    rings: list[NDArray[Any]]
    owner: list[int]
    shell: list[int]
    bad: dict[int, ValueError]


def _ring_arrays(
    polygons: Iterable[Any],
    parts: Callable[[Any], tuple[Any, Sequence[Any]]],
    prefix: Callable[[int], str],
) -> _RingList:
    out = _RingList([], [], [], [], {})
    for k, polygon in enumerate(polygons):
        try:
            exterior, holes = parts(polygon)
        except ValueError as exc:  # a bad box, a shapely geometry that is no polygon
            out.items.append(((), ()))
            out.bad[k] = type(exc)(prefix(k) + str(exc))
            continue
        out.items.append((exterior, holes))
        try:
            named = _rings_of(exterior, list(holes))
            arrays = [_ring_array(r, prefix(k) + name) for name, r, _ in named]
        except (TypeError, ValueError):
            out.bad[k] = _polygon_error(exterior, holes, prefix(k))
            continue
        out.rings += arrays
        out.owner += [k] * len(arrays)
        out.shell += [shell for _, _, shell in named]
    return out


def _ring_issue_error(
    issue: _core.RingIssue, exterior: Any, holes: Sequence[Any], prefix: str
) -> ValueError:
    """The error for a polygon whose rings the core found at fault (``issue``), naming them."""
    names = [name for name, _, _ in _rings_of(exterior, list(holes))]
    ring = names[issue.ring]
    other = names[issue.other] if issue.other >= 0 else "any exterior"
    other = (
        "the exterior" if other == "exterior" and issue.fault == _core.RingFault.outside else other
    )
    start = f"({float(issue.start_x)!r}, {float(issue.start_y)!r})"
    end = f"({float(issue.end_x)!r}, {float(issue.end_y)!r})"
    fault = issue.fault
    if fault == _core.RingFault.crossing:
        return _core.IntersectingConstraintsError(f"{prefix}{ring} and {other} cross at {start}")
    if fault == _core.RingFault.overlap:
        return _core.IntersectingConstraintsError(
            f"{prefix}{ring} and {other} share the edge from {start} to {end}"
        )
    if fault == _core.RingFault.outside:
        return ValueError(f"{prefix}{ring} is not inside {other}")
    return ValueError(f"{prefix}{ring} lies inside {other}")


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


def pack_rings(
    polygons: Iterable[Any],
    parts: Callable[[Any], tuple[Any, Sequence[Any]]] = polygon_parts,
    prefix: Callable[[int], str] = lambda k: "",
) -> PackedRings:
    """The rings of every polygon as points and closing segments (repeated consecutive points
    dropped, at least 3 distinct points per ring), checked and built for all rings at once.
    ``parts`` splits a polygon into (exterior, holes); errors name rings after ``prefix(k)``.

    The rings of a polygon must bound it as OGC (shapely's ``is_valid``) wants it, as far as
    its area goes (decided exactly, in the core): rings that cross each other, or share an
    edge or a piece of one (a ring given twice among them), are an
    :class:`IntersectingConstraintsError` naming the rings and where; a hole not inside its
    exterior, or inside another hole (an exterior inside an exterior), a ValueError naming
    both. Rings may touch at points where they do not cross. A ring that crosses itself is
    left to the triangulation (``on_intersection``)."""
    listed = _ring_arrays(polygons, parts, prefix)
    items, rings, owner, bad = listed.items, listed.rings, listed.owner, listed.bad
    lengths = np.array([len(r) for r in rings], dtype=np.int64)
    ring_of = np.repeat(np.arange(len(rings)), lengths)
    points = np.concatenate(rings, dtype=np.float64) if rings else np.empty((0, 2))
    owners = np.array(owner, dtype=np.int64)

    def fail_rings(ring_ids: NDArray[Any]) -> NDArray[np.bool_]:
        """Marks the polygons of these rings bad; returns which points are still good."""
        for k in np.unique(owners[ring_ids]).tolist():
            exterior, holes = items[k]
            bad.setdefault(k, _polygon_error(exterior, holes, prefix(k)))
        return ~np.isin(owners[ring_of], list(bad))

    good = np.ones(len(points), dtype=bool)
    if not all_finite(points):
        good &= fail_rings(ring_of[~np.isfinite(points).all(axis=1)])
    # Each point against its predecessor around its ring: equal ones are one vertex.
    first = np.cumsum(lengths) - lengths
    prev = np.arange(len(points)) - 1
    prev[first] = first + lengths - 1
    good &= (points != points[prev]).any(axis=1)
    # At least 3 distinct points in each ring.
    kept, kept_ring = points[good], ring_of[good]
    short = _rings_with_few_distinct(kept, kept_ring, len(rings))
    if len(short):
        good &= fail_rings(short)
        kept, kept_ring = points[good], ring_of[good]
    ring_sizes = np.bincount(kept_ring, minlength=len(rings))
    # How the rings lie to each other (the polygons found bad so far have no points: skipped).
    ring_offsets = np.zeros(len(rings) + 1, dtype=np.int64)
    np.cumsum(ring_sizes, out=ring_offsets[1:])
    polygon_rings = np.zeros(len(items) + 1, dtype=np.int64)
    np.cumsum(np.bincount(owners, minlength=len(items)), out=polygon_rings[1:])
    issues = _core.check_rings(
        kept, ring_offsets, polygon_rings, np.array(listed.shell, dtype=np.int32)
    )
    if issues:
        for issue in issues:
            exterior, holes = items[issue.polygon]
            bad[issue.polygon] = _ring_issue_error(issue, exterior, holes, prefix(issue.polygon))
        good &= ~np.isin(owners[ring_of], list(bad))
        kept, kept_ring = points[good], ring_of[good]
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
    return PackedRings(kept, offsets, segments, dict(sorted(bad.items())), kept_ring)


def polygon_input(
    exterior: Any, holes: Sequence[Any] = ()
) -> tuple[NDArray[np.float64], NDArray[np.int32], NDArray[np.int64], int]:
    """The points and closing ring segments of one polygon (ValueError if it is none), the ring
    of each segment, and the number of rings."""
    packed = pack_rings([(exterior, holes)], parts=lambda pair: pair)
    if packed.bad:
        raise packed.bad[0]
    ring = packed.segment_ring
    return packed.points, packed.segments, ring, int(ring.max(initial=-1)) + 1


class PolygonDomain:
    """A polygon triangulated as a region: the domain's points, triangles, neighbours and
    boundary (its constraint edges), and point location in it."""

    def __init__(self, points: NDArray[np.float64], result: _core.CdtResult) -> None:
        self._result = result
        self.points = np.concatenate([points, result.arrays.added_points])
        self.simplices: IndexArray = result.arrays.simplices
        self.neighbors: IndexArray = result.core.face_arrays().neighbors
        self.constraint_edges: IndexArray = result.core.constraint_pieces().constraint_edges

    def find_simplex(self, xi: Any) -> IndexArray:
        """Row of a domain triangle containing each query point; -1 outside the domain."""
        flat, shape = _query_points(xi)
        found: IndexArray = self._result.core.find_simplex(flat)
        return found.reshape(shape)


def _exterior_and_holes(polygon: Any) -> tuple[Any, list[Any]]:
    """(exterior, holes) of a domain: a shapely geometry or a box is an exterior alone, one
    ring too, and a sequence of rings is the exterior and its holes."""
    if _geometry(polygon):
        return polygon, []
    box = box_ring(polygon)
    if box is not None:
        return box, []
    try:
        one_ring = np.ndim(polygon) == 2
    except ValueError:  # rings of different lengths
        one_ring = False
    return (polygon, []) if one_ring else (polygon[0], list(polygon[1:]))


def polygon_domain(polygon: Any, name: str) -> PolygonDomain:
    """``polygon`` triangulated as a region, for the functions that take one (Voronoi cells'
    ``clip``, the largest empty circle's ``within``).

    ``polygon`` is a shapely Polygon or MultiPolygon, a box (xmin, ymin, xmax, ymax), one ring
    (k, 2), or a sequence of rings: the exterior, then holes, a valid polygon as ``pack_rings``
    checks it. Rings that cross or share edges raise :class:`IntersectingConstraintsError`
    (decided exactly), anything else that is no polygon ValueError; both messages name the
    argument ``name``.
    """
    options = _core.ConstrainedOptions()
    options.domain = _core.DomainRule.nesting
    options.on_intersection = _core.IntersectionPolicy.raise_
    try:
        exterior, holes = _exterior_and_holes(polygon)
        points, segments, _, _ = polygon_input(exterior, holes)
        return PolygonDomain(points, _core.triangulate_constrained(points, segments, options))
    except _core.IntersectingConstraintsError as exc:
        raise _core.IntersectingConstraintsError(
            f"{name} must not intersect itself: {exc}"
        ) from None
    except ArgumentTypeError as exc:
        raise ArgumentTypeError(f"{name} is not a polygon: {exc}") from None
    except (ValueError, TypeError, IndexError) as exc:
        raise ValueError(f"{name} is not a valid polygon: {exc}") from None
