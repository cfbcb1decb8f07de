"""Polygons given as rings lose no area silently: rings that cross, share an edge (or a piece of
one), repeat, a hole outside its exterior or inside another hole are errors naming the polygon,
the rings and where; rings touching at a point are polygons. shapely's ``is_valid`` is the
reference, everywhere polygons enter (triangulate_polygon, the polygon batch, Voronoi cells'
``clip``, the largest empty circle's ``within``, shapely geometries). And a hole seed exactly on
a constraint is an error naming the seed."""

from __future__ import annotations

import re
import warnings
from fractions import Fraction
from typing import Any

import numpy as np
import pytest
import shapely
import shapely.validation
from hypothesis import given, settings
from hypothesis import strategies as st

import pydelaunay as pdl
from cdt_helpers import pslg, square

SQUARE2 = [[0, 0], [2, 0], [2, 2], [0, 2]]
BIG = [[0, 0], [6, 0], [6, 6], [0, 6]]

_POINT = r"\((-?[0-9.e+-]+), (-?[0-9.e+-]+)\)"


def points_in(message: str) -> list[tuple[float, float]]:
    return [(float(x), float(y)) for x, y in re.findall(_POINT, message)]


def boundary(ring: object) -> shapely.LinearRing:
    return shapely.LinearRing(np.asarray(ring, dtype=float))


def assert_names_a_shared_edge(message: str, ring_a: object, ring_b: object) -> None:
    """The message's edge (from, to) is a piece of both rings, of positive length."""
    start, end = points_in(message)[-2:]
    piece = shapely.LineString([start, end])
    assert piece.length > 0
    for ring in (ring_a, ring_b):
        assert boundary(ring).buffer(1e-12).covers(piece), (message, ring)


def assert_names_a_crossing(message: str, ring_a: object, ring_b: object) -> None:
    """The message's point lies on both rings (to rounding)."""
    point = shapely.Point(points_in(message)[-1])
    for ring in (ring_a, ring_b):
        assert boundary(ring).distance(point) < 1e-9, (message, ring)


# -- the cases of the issue, one by one ------------------------------------------------------------


SHARED = {
    # A 1x1 hole in the corner of a 2x2 square (two edges shared): area 4, not 3, before.
    "corner hole": [[0, 0], [1, 0], [1, 1], [0, 1]],
    "one edge shared": [[0.5, 0], [1.5, 0], [1.5, 1], [0.5, 1]],
    "a piece of an edge shared": [[0.5, 0], [1, 1], [1.5, 0]],
    "along an edge, longer than it": [[-1, 0], [1, 0.5], [3, 0]],
    "hole equal to the exterior": SQUARE2,
    "hole equal to the exterior, reversed": SQUARE2[::-1],
}


@pytest.mark.parametrize("on_intersection", ["split", "raise"])
@pytest.mark.parametrize("hole", list(SHARED.values()), ids=list(SHARED))
def test_a_hole_sharing_an_edge_with_the_exterior_is_an_error(hole, on_intersection) -> None:
    assert not shapely.Polygon(SQUARE2, [hole]).is_valid
    with pytest.raises(pdl.IntersectingConstraintsError) as info:
        pdl.triangulate_polygon(SQUARE2, [hole], on_intersection=on_intersection)
    message = str(info.value)
    assert re.match(rf"^exterior and holes\[0\] share the edge from {_POINT} to {_POINT}$", message)
    assert_names_a_shared_edge(message, SQUARE2, hole)


def test_a_ring_given_twice_is_an_error() -> None:
    hole = [[0.5, 0.5], [1, 0.5], [1, 1]]
    with pytest.raises(pdl.IntersectingConstraintsError) as info:
        pdl.triangulate_polygon(SQUARE2, [hole, [[1, 0.5], [1, 1], [0.5, 0.5]]])
    assert str(info.value).startswith("holes[0] and holes[1] share the edge from")
    assert_names_a_shared_edge(str(info.value), hole, hole)


def test_holes_sharing_an_edge_are_an_error() -> None:
    a, b = [[1, 1], [3, 1], [3, 3], [1, 3]], [[3, 2], [5, 2], [5, 4], [3, 4]]
    with pytest.raises(pdl.IntersectingConstraintsError) as info:
        pdl.triangulate_polygon(BIG, [a, b])
    assert str(info.value) == "holes[0] and holes[1] share the edge from (3.0, 2.0) to (3.0, 3.0)"


def test_rings_that_cross_are_an_error() -> None:
    hole = [[1, 1], [3, 1], [3, 3], [1, 3]]
    with pytest.raises(pdl.IntersectingConstraintsError) as info:
        pdl.triangulate_polygon(SQUARE2, [hole])
    assert re.match(rf"^exterior and holes\[0\] cross at {_POINT}$", str(info.value))
    assert_names_a_crossing(str(info.value), SQUARE2, hole)
    # Two holes crossing each other, inside the exterior.
    a, b = [[1, 1], [3, 1], [3, 3], [1, 3]], [[2, 2], [4, 2], [4, 4], [2, 4]]
    with pytest.raises(pdl.IntersectingConstraintsError, match=r"^holes\[0\] and holes\[1\] cross"):
        pdl.triangulate_polygon(BIG, [a, b])


def test_rings_that_cross_at_a_vertex_are_an_error() -> None:
    # The diamond's left and right corners lie on the square's bottom edge: it passes from
    # inside to outside there, without any proper crossing of two edges.
    diamond = [[1, 0], [1.25, 0.25], [1.5, 0], [1.25, -0.25]]
    assert not shapely.Polygon(SQUARE2, [diamond]).is_valid
    with pytest.raises(pdl.IntersectingConstraintsError) as info:
        pdl.triangulate_polygon(SQUARE2, [diamond])
    assert re.match(r"^exterior and holes\[0\] cross at \((1.0|1.5), 0.0\)$", str(info.value))


@pytest.mark.parametrize(
    "hole",
    [
        [[0, 0], [1, 0.5], [0.5, 1]],  # at a vertex of both
        [[1, 0], [1.5, 0.5], [0.5, 0.5]],  # a vertex of the hole on an edge of the exterior
        [[0.5, 0.5], [1, 0.5], [2, 2]],  # at the exterior's corner, from inside
    ],
    ids=["vertex on vertex", "vertex on edge", "into a corner"],
)
def test_a_hole_touching_the_exterior_at_a_point_is_a_polygon(hole) -> None:
    polygon = shapely.Polygon(SQUARE2, [hole])
    assert polygon.is_valid
    cdt = pdl.triangulate_polygon(SQUARE2, [hole], on_intersection="raise")
    assert cdt.areas.sum() == pytest.approx(polygon.area, rel=1e-12)


def test_holes_touching_each_other_at_a_point_are_a_polygon() -> None:
    a, b = [[1, 1], [3, 1], [3, 3], [1, 3]], [[3, 3], [5, 3], [5, 5], [3, 5]]
    polygon = shapely.Polygon(BIG, [a, b])
    assert polygon.is_valid
    assert pdl.triangulate_polygon(BIG, [a, b]).areas.sum() == pytest.approx(polygon.area)


def test_a_hole_outside_its_exterior_is_an_error() -> None:
    with pytest.raises(ValueError, match=r"^holes\[0\] is not inside the exterior$"):
        pdl.triangulate_polygon(SQUARE2, [[[3, 3], [4, 3], [4, 4], [3, 4]]])
    # Touching the exterior at a point, from outside.
    with pytest.raises(ValueError, match=r"^holes\[0\] is not inside the exterior$"):
        pdl.triangulate_polygon(SQUARE2, [[[2, 2], [3, 2], [3, 3]]])
    # Around the exterior.
    with pytest.raises(ValueError, match=r"^holes\[0\] is not inside the exterior$"):
        pdl.triangulate_polygon(SQUARE2, [[[-1, -1], [3, -1], [3, 3], [-1, 3]]])


def test_a_hole_inside_another_hole_is_an_error() -> None:
    outer, inner = square(1, 5), square(2, 4)
    with pytest.raises(ValueError, match=r"^holes\[1\] lies inside holes\[0\]$"):
        pdl.triangulate_polygon(BIG, [outer, inner])
    with pytest.raises(ValueError, match=r"^holes\[0\] lies inside holes\[1\]$"):
        pdl.triangulate_polygon(BIG, [inner, outer])


# -- shapely inputs --------------------------------------------------------------------------------


def test_a_shapely_polygon_whose_hole_lies_outside_its_shell_is_an_error() -> None:
    polygon = shapely.Polygon(SQUARE2, [[[3, 3], [4, 3], [4, 4], [3, 4]]])
    assert not polygon.is_valid
    with pytest.raises(ValueError, match=r"^polygon 0 hole 0 is not inside polygon 0 exterior$"):
        pdl.triangulate_polygon(polygon)
    with pytest.raises(ValueError, match=r"^holes\[0\] is not inside polygon 0 exterior$"):
        pdl.triangulate_polygon(shapely.Polygon(SQUARE2), holes=[[[3, 3], [4, 3], [4, 4]]])


def test_a_shapely_corner_hole_is_an_error() -> None:
    polygon = shapely.Polygon(SQUARE2, [SHARED["corner hole"]])
    with pytest.raises(
        pdl.IntersectingConstraintsError, match=r"^polygon 0 exterior and polygon 0 hole 0 share"
    ):
        pdl.triangulate_polygon(polygon)


def test_multipolygons() -> None:
    a, b = shapely.Polygon(square(0, 2)), shapely.Polygon(square(2, 4))
    touching = shapely.MultiPolygon([a, b])  # at the point (2, 2)
    assert touching.is_valid
    assert pdl.triangulate_polygon(touching).areas.sum() == pytest.approx(touching.area)
    side_by_side = shapely.MultiPolygon([a, shapely.Polygon([[2, 0], [4, 0], [4, 2], [2, 2]])])
    assert not side_by_side.is_valid
    with pytest.raises(
        pdl.IntersectingConstraintsError,
        match=r"^polygon 0 exterior and polygon 1 exterior share the edge from \(2.0, 0.0\) to "
        r"\(2.0, 2.0\)$",
    ):
        pdl.triangulate_polygon(side_by_side)
    one_in_the_other = shapely.MultiPolygon([shapely.Polygon(BIG), shapely.Polygon(square(2, 4))])
    assert not one_in_the_other.is_valid
    with pytest.raises(ValueError, match=r"^polygon 1 exterior lies inside polygon 0 exterior$"):
        pdl.triangulate_polygon(one_in_the_other)
    # An island in the other's hole is a polygon; the same island given as a hole is not.
    island = shapely.MultiPolygon(
        [shapely.Polygon(BIG, [square(1, 5)]), shapely.Polygon(square(2, 4))]
    )
    assert island.is_valid
    assert pdl.triangulate_polygon(island).areas.sum() == pytest.approx(island.area)
    with pytest.raises(ValueError, match=r"^holes\[0\] lies inside polygon 0 hole 0$"):
        pdl.triangulate_polygon(
            shapely.MultiPolygon([shapely.Polygon(BIG, [square(1, 5)])]), [square(2, 4)]
        )


# -- everywhere polygons enter ---------------------------------------------------------------------


def test_the_polygon_batch_names_each_bad_polygon() -> None:
    corner = (SQUARE2, [SHARED["corner hole"]])
    outside = (SQUARE2, [[[3, 3], [4, 3], [4, 4]]])
    good = (SQUARE2, [[[0.5, 0.5], [1.5, 0.5], [1, 1.5]]])
    polygons = [good, corner, good, outside, shapely.Polygon(*outside)]
    with pytest.raises(
        pdl.IntersectingConstraintsError,
        match=r"^polygons\[1\]: exterior and holes\[0\] share the edge from",
    ):
        pdl.triangulate_many_polygons(polygons)
    res = pdl.triangulate_many_polygons(polygons, errors="collect", on_intersection="raise")
    assert sorted(res.errors) == [1, 3, 4]
    assert res.errors[1].startswith("polygons[1]: exterior and holes[0] share the edge from")
    assert res.errors[3] == "polygons[3]: holes[0] is not inside the exterior"
    assert res.errors[4] == "polygons[4]: polygon 0 hole 0 is not inside polygon 0 exterior"
    assert res.ok.tolist() == [True, False, True, False, False]
    for k in (0, 2):
        alone = pdl.triangulate_polygon(*good)
        np.testing.assert_array_equal(res[k].simplices, alone.simplices)
        assert res[k].areas.sum() == pytest.approx(shapely.Polygon(*good).area)


def test_voronoi_clip_and_largest_empty_circle_within() -> None:
    vor = pdl.Voronoi([[0.5, 0.5], [1.5, 1.5]])
    corner = [SQUARE2, SHARED["corner hole"]]
    with pytest.raises(
        pdl.IntersectingConstraintsError,
        match=r"^clip must not intersect itself: exterior and holes\[0\] share the edge from",
    ):
        vor.cells(clip=corner)
    with pytest.raises(
        ValueError, match=r"^within is not a valid polygon: holes\[0\] is not inside the exterior$"
    ):
        pdl.largest_empty_circle([[1, 1]], within=[SQUARE2, [[3, 3], [4, 3], [4, 4]]])
    with pytest.raises(ValueError, match=r"^within must not intersect itself: exterior and holes"):
        pdl.largest_empty_circle([[1, 1]], within=[SQUARE2, SQUARE2])
    touching = [SQUARE2, [[0, 0], [1, 0.5], [0.5, 1]]]
    assert vor.cells(clip=touching).areas.sum() == pytest.approx(
        shapely.Polygon(SQUARE2, touching[1:]).area
    )


# -- against shapely, by hypothesis ----------------------------------------------------------------


@st.composite
def rings(draw: st.DrawFn, size: int = 6) -> list[list[int]]:
    """A simple ring on a small integer grid (so that rings often meet): a rectangle or the
    convex hull of a few points, in either direction."""
    coordinate = st.integers(0, size)
    if draw(st.booleans()):
        x0, x1 = sorted(draw(st.lists(coordinate, min_size=2, max_size=2, unique=True)))
        y0, y1 = sorted(draw(st.lists(coordinate, min_size=2, max_size=2, unique=True)))
        ring = [[x0, y0], [x1, y0], [x1, y1], [x0, y1]]
    else:
        points = draw(st.lists(st.tuples(coordinate, coordinate), min_size=3, max_size=6))
        hull = shapely.MultiPoint(points).convex_hull
        if hull.geom_type != "Polygon":
            hull = shapely.Polygon([(0, 0), (size, 0), (0, size)])
        ring = [list(map(int, p)) for p in hull.exterior.coords[:-1]]
    start = draw(st.integers(0, len(ring) - 1))
    ring = ring[start:] + ring[:start]
    return ring[::-1] if draw(st.booleans()) else ring


@st.composite
def polygons_with_holes(draw: st.DrawFn) -> tuple[list[list[int]], list[list[list[int]]]]:
    """An exterior (often the whole grid, so that holes fall inside it) and up to three holes,
    often degenerate: a hole may repeat the exterior or an earlier hole, touch or share the
    exterior's sides, or hold another hole."""
    exterior = draw(st.one_of(st.just(BIG), st.just([[0, 0], [6, 0], [0, 6]]), rings()))
    holes: list[list[list[int]]] = []
    for _ in range(draw(st.integers(0, 3))):
        kind = draw(st.sampled_from(["ring", "ring", "box", "box", "repeat", "nested"]))
        if kind == "nested":  # a box in a box
            x0, y0 = draw(st.integers(2, 3)), draw(st.integers(2, 3))
            holes.append([[x0, y0], [x0 + 1, y0], [x0 + 1, y0 + 1], [x0, y0 + 1]])
            holes.insert(
                draw(st.integers(0, len(holes) - 1)),
                [[x0 - 1, y0 - 1], [x0 + 2, y0 - 1], [x0 + 2, y0 + 2], [x0 - 1, y0 + 2]],
            )
        elif kind == "repeat":
            holes.append(list(draw(st.sampled_from([exterior, *holes]))))
        elif kind == "box":
            x0, y0 = draw(st.integers(0, 5)), draw(st.integers(0, 5))
            w, h = draw(st.integers(1, min(3, 6 - x0))), draw(st.integers(1, min(3, 6 - y0)))
            holes.append([[x0, y0], [x0 + w, y0], [x0 + w, y0 + h], [x0, y0 + h]])
        else:  # a small ring somewhere on the grid
            dx, dy = draw(st.integers(0, 4)), draw(st.integers(0, 4))
            holes.append([[x + dx, y + dy] for x, y in draw(rings(2))])
    return exterior, holes


def all_rings(geometry: shapely.Geometry) -> list[shapely.LinearRing]:
    parts = getattr(geometry, "geoms", [geometry])
    return [ring for part in parts for ring in (part.exterior, *part.interiors)]


def shapely_accepts(geometry: shapely.Geometry) -> bool:
    """Valid; or invalid only because the interior is disconnected (a hole touching the
    exterior at two points cuts it in two: no area changes, pydelaunay takes it), when no two
    rings share a piece of edge (GEOS says "disconnected" for some of those too)."""
    reason = shapely.validation.explain_validity(geometry)
    if reason == "Valid Geometry":
        return True
    if not reason.startswith("Interior is disconnected"):
        return False
    rings = all_rings(geometry)
    return not any(
        shapely.intersection(a, b).length > 0 for i, a in enumerate(rings) for b in rings[i + 1 :]
    )


def attempt(exterior, holes) -> pdl.ConstrainedDelaunay | ValueError:
    try:
        return pdl.triangulate_polygon(exterior, holes, on_intersection="raise")
    except ValueError as exc:
        return exc


def assert_explains(error: ValueError, exterior, holes) -> None:
    """The error is true of the rings it names: they share the edge or meet at the point it
    gives, or the hole is not in the exterior, or lies in the other ring."""
    rings = {"exterior": exterior} | {f"holes[{k}]": h for k, h in enumerate(holes)}
    message = str(error)
    if isinstance(error, pdl.IntersectingConstraintsError):
        a, b = re.match(r"^(\S+) and (\S+) ", message).groups()  # type: ignore[union-attr]
        if " share the edge " in message:
            assert_names_a_shared_edge(message, rings[a], rings[b])
        else:
            assert_names_a_crossing(message, rings[a], rings[b])
        return
    found = re.match(r"^(\S+) (is not inside the|lies inside) (\S+)$", message)
    assert found, message
    ring, how, other = found.groups()
    inner, outer = shapely.Polygon(rings[ring]), shapely.Polygon(rings[other])
    assert inner.covered_by(outer) == (how == "lies inside"), message


@settings(max_examples=400, deadline=None)
@given(polygons_with_holes())
def test_accepts_exactly_what_shapely_calls_valid(polygon) -> None:
    exterior, holes = polygon
    reference = shapely.Polygon(exterior, holes)
    result = attempt(exterior, holes)
    reason = shapely.validation.explain_validity(reference)
    if shapely_accepts(reference):
        assert not isinstance(result, ValueError), (result, reason)
        assert result.areas.sum() == pytest.approx(reference.area, rel=1e-12)
    else:
        assert isinstance(result, ValueError), reason
        assert_explains(result, exterior, holes)


@settings(max_examples=100, deadline=None)
@given(st.lists(polygons_with_holes(), min_size=1, max_size=6))
def test_the_batch_rejects_the_polygons_the_single_call_rejects(polygons) -> None:
    res = pdl.triangulate_many_polygons(polygons, errors="collect", on_intersection="raise")
    for k, (exterior, holes) in enumerate(polygons):
        alone = attempt(exterior, holes)
        if isinstance(alone, ValueError):
            assert res.errors[k] == f"polygons[{k}]: {alone}"
        else:
            assert k not in res.errors
            np.testing.assert_array_equal(res[k].simplices, alone.simplices)


@settings(max_examples=150, deadline=None)
@given(st.lists(polygons_with_holes(), min_size=2, max_size=3))
def test_multipolygons_agree_with_shapely(parts) -> None:
    multi = shapely.MultiPolygon([shapely.Polygon(e, h) for e, h in parts])
    try:
        result: pdl.ConstrainedDelaunay | ValueError = pdl.triangulate_polygon(
            multi, on_intersection="raise"
        )
    except ValueError as exc:
        result = exc
    if shapely_accepts(multi):
        assert not isinstance(result, ValueError), (
            result,
            shapely.validation.explain_validity(multi),
        )
        assert result.areas.sum() == pytest.approx(multi.area, rel=1e-12)
    else:
        assert isinstance(result, ValueError), shapely.validation.explain_validity(multi)


# -- ConstrainedDelaunay with segments -------------------------------------------------------------


@pytest.mark.filterwarnings("ignore:points:UserWarning")  # the corner hole takes a corner
@pytest.mark.parametrize(
    "hole",
    [SHARED["corner hole"], SHARED["one edge shared"]],
    ids=["corner hole", "one edge shared"],
)
def test_nesting_domain_counts_shared_segments(hole) -> None:
    # The rings as segments: a shared edge is given twice, so crossing it crosses two rings
    # (CGAL's nesting levels count the constraints crossed), and the hole is out.
    points, segments = pslg([np.asarray(r, dtype=float) for r in (SQUARE2, hole)])
    cdt = pdl.ConstrainedDelaunay(points, segments, domain="nesting")
    assert cdt.areas.sum() == pytest.approx(4.0 - shapely.Polygon(hole).area)


def even_odd(rings: list[np.ndarray]) -> shapely.Geometry:
    """What the nesting rule means for closed rings: the points inside an odd number of them
    (each ring as often as it is given), the symmetric difference of their polygons. Built from
    the faces of the rings' arrangement (shapely's noding, then polygonize), each kept when a
    point inside it is in an odd number of rings: GEOS's overlay of a symmetric difference can
    come out invalid, with a negative area, for rings crossing at many points."""
    polygons = [shapely.Polygon(r) for r in rings]
    noded = shapely.union_all([shapely.LinearRing(r) for r in rings])
    faces = shapely.get_parts(shapely.polygonize(shapely.get_parts(noded)))
    odd = [
        face
        for face in faces
        if sum(p.contains(face.point_on_surface()) for p in polygons) % 2 == 1
    ]
    return shapely.MultiPolygon(odd)


def nesting(rings: list[np.ndarray], **kwargs: Any) -> pdl.ConstrainedDelaunay:
    points, segments = pslg(rings)
    with warnings.catch_warnings():
        # Ring points outside the domain (a ring given twice is no boundary), crossings split.
        warnings.simplefilter("ignore", UserWarning)
        return pdl.ConstrainedDelaunay(points, segments, domain="nesting", **kwargs)


def assert_nesting_is_even_odd(rings: list[np.ndarray], rel: float = 1e-12) -> None:
    reference = even_odd(rings)
    cdt = nesting(rings)
    assert cdt.areas.sum() == pytest.approx(reference.area, rel=rel, abs=1e-12)
    # Triangle by triangle: each lies in the even-odd region (its centroid does).
    if cdt.nsimplex:
        centroids = cdt.points[cdt.simplices].mean(axis=1)
        inside = shapely.contains_xy(reference.buffer(1e-9), centroids[:, 0], centroids[:, 1])
        assert inside.all(), centroids[~inside][:3]


_CELL = st.integers(0, 6)
_RECTANGLE = st.tuples(_CELL, _CELL, st.integers(1, 4), st.integers(1, 4), st.booleans())


def rectangle(x: int, y: int, w: int, h: int, clockwise: bool) -> np.ndarray:
    ring = np.array([[x, y], [x + w, y], [x + w, y + h], [x, y + h]], dtype=float)
    return ring[::-1] if clockwise else ring


@settings(max_examples=150, deadline=None)
@given(st.lists(_RECTANGLE, min_size=1, max_size=6), st.data())
def test_nesting_domain_of_grid_rectangles_is_even_odd(rectangles, data) -> None:
    """Integer rectangles share edges, pieces of edges and corners, cross at integer points,
    and some are given twice: the domain is their even-odd region, exactly."""
    rings = [rectangle(*r) for r in rectangles]
    repeats = data.draw(st.lists(st.sampled_from(range(len(rings))), max_size=3))
    rings += [rings[k][::-1] if k % 2 else rings[k] for k in repeats]
    assert_nesting_is_even_odd(rings)


@settings(max_examples=100, deadline=None)
@given(
    st.tuples(st.integers(2, 8), st.integers(2, 8)),
    st.lists(
        st.tuples(st.integers(0, 7), st.integers(0, 7), st.integers(1, 3), st.integers(1, 3)),
        min_size=1,
        max_size=4,
    ),
)
def test_nesting_domain_holes_sharing_edges_with_the_exterior(size, holes) -> None:
    """Holes inside an exterior rectangle, pushed against its sides: shared edges and pieces."""
    w, h = size
    rings = [rectangle(0, 0, w, h, False)]
    for x, y, hw, hh in holes:
        hw, hh = min(hw, w), min(hh, h)
        # Snapped to the nearest side, so that every hole touches the exterior along an edge.
        x = 0 if x < w / 2 else w - hw
        y = min(y, h - hh)
        rings.append(rectangle(x, y, hw, hh, True))
    assert_nesting_is_even_odd(rings)


_VERTEX = st.tuples(st.integers(-5, 5), st.integers(-5, 5))


@settings(max_examples=150, deadline=None)
@given(st.lists(st.lists(_VERTEX, min_size=3, max_size=3, unique=True), min_size=1, max_size=5))
def test_nesting_domain_of_triangles_is_even_odd(triangles) -> None:
    """Random triangles (simple rings) that cross anywhere, share edges or repeat: the domain is
    their even-odd region, to the rounding of the crossings."""
    rings = [np.array(t, dtype=float) for t in triangles]
    rings = [r for r in rings if shapely.Polygon(r).area > 0]
    if not rings:
        return
    rings += rings[:1]  # the first one twice: it is no boundary
    assert_nesting_is_even_odd(rings, rel=1e-9)


def test_nesting_domain_counts_shared_segments_after_refinement() -> None:
    """Refinement splits the shared edges and marks the domain again: the hole stays a hole."""
    rings = [np.array(SQUARE2, dtype=float), np.array(SHARED["corner hole"], dtype=float)]
    for mesh in (nesting(rings).refine(20.0, max_area=0.05), nesting(rings, conforming="gabriel")):
        assert mesh.areas.sum() == pytest.approx(3.0)
        assert mesh.find_simplex([0.5, 0.5]) == -1 and mesh.find_simplex([1.5, 1.5]) >= 0


@pytest.mark.parametrize("times", [1, 2, 3, 4, 5])
def test_a_ring_given_m_times_changes_the_level_by_m(times) -> None:
    """The square given `times` times, a hole in it once: crossing the square's sides goes
    `times` levels in, the hole one more. Odd levels are the domain."""
    hole = np.array([[0.5, 0.5], [1, 0.5], [1, 1]])
    cdt = nesting([np.array(SQUARE2, dtype=float)] * times + [hole])
    square_in, hole_in = times % 2 == 1, times % 2 == 0
    assert cdt.areas.sum() == pytest.approx(square_in * (4.0 - 0.125) + hole_in * 0.125)
    assert (cdt.find_simplex([1.5, 1.5]) >= 0) == square_in
    assert (cdt.find_simplex([0.8, 0.6]) >= 0) == hole_in


# -- hole seeds on a constraint --------------------------------------------------------------------


SQUARE_WITH_DIAGONAL = (np.array(SQUARE2, dtype=float), [[0, 1], [1, 2], [2, 3], [3, 0], [0, 2]])


@pytest.mark.parametrize(
    ("seed", "segment"),
    [([1, 1], 4), ([0.5, 0.5], 4), ([2, 1], 1), ([0, 0], 0)],
    ids=["on the diagonal", "on the diagonal, not halfway", "on a side", "at a vertex"],
)
def test_a_hole_seed_on_a_constraint_is_an_error(seed, segment) -> None:
    points, segments = SQUARE_WITH_DIAGONAL
    x, y = map(float, seed)
    with pytest.raises(
        ValueError,
        match=rf"^holes\[1\] at \({x!r}, {y!r}\) lies on segment {segment}: a seed must lie "
        r"inside the region it removes",
    ):
        pdl.ConstrainedDelaunay(points, segments, holes=[[1.5, 0.5], seed])


@pytest.mark.filterwarnings("ignore:points:UserWarning")  # the corner of the removed half
def test_a_hole_seed_beside_a_constraint_removes_its_region() -> None:
    points, segments = SQUARE_WITH_DIAGONAL
    # One ulp off the diagonal, on either side: the region of that side goes.
    above = pdl.ConstrainedDelaunay(points, segments, holes=[[1.0, np.nextafter(1.0, 2.0)]])
    below = pdl.ConstrainedDelaunay(points, segments, holes=[[1.0, np.nextafter(1.0, 0.0)]])
    assert above.areas.sum() == below.areas.sum() == 2.0
    assert above.find_simplex([0.5, 1.5]) == -1 and below.find_simplex([1.5, 0.5]) == -1


@settings(max_examples=100, deadline=None)
@given(
    st.lists(
        st.tuples(st.integers(-4, 4), st.integers(-4, 4)), min_size=3, max_size=8, unique=True
    ),
    st.lists(st.tuples(st.integers(-8, 8), st.integers(-8, 8)), min_size=1, max_size=4),
)
def test_hole_seeds_on_segments_exactly(coords, halves) -> None:
    """Seeds at half-integer points, on a segment or not: an error exactly when one lies on a
    segment (decided with fractions), naming the first such seed."""
    points = np.array(coords, dtype=float)
    n = len(points)
    segments = np.array([[k, (k + 1) % n] for k in range(n)] + [[0, n // 2]])
    seeds = np.array(halves, dtype=float) / 2

    def on(seed, segment) -> bool:
        (ax, ay), (bx, by) = (map(Fraction, points[i]) for i in segment)
        sx, sy = map(Fraction, seed)
        collinear = (bx - ax) * (sy - ay) == (by - ay) * (sx - ax)
        return collinear and min(ax, bx) <= sx <= max(ax, bx) and min(ay, by) <= sy <= max(ay, by)

    hits = [k for k, s in enumerate(seeds) if any(on(s, g) for g in segments)]
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # seeds or points outside the domain
            pdl.ConstrainedDelaunay(points, segments, holes=seeds)
    except ValueError as exc:
        assert hits and str(exc).startswith(f"holes[{hits[0]}] at "), str(exc)
        return
    assert not hits


# -- many rings, many edges: the sweeps ------------------------------------------------------------


@pytest.mark.parametrize(
    "bad", ["none", "shared edge", "touching", "nested", "outside", "in the corner"]
)
def test_many_holes(bad) -> None:
    # An exterior of many (collinear) points and 144 holes: one sweep over all edges.
    n = 12
    side = np.linspace(0, 2 * n + 1, 50, endpoint=False)
    exterior = np.concatenate(
        [
            np.stack([a, b], axis=1)
            for a, b in [
                (side, 0 * side),
                (0 * side + 2 * n + 1, side),
                (2 * n + 1 - side, 0 * side + 2 * n + 1),
                (0 * side, 2 * n + 1 - side),
            ]
        ]
    )
    unit = np.asarray(square(0, 1), dtype=float)
    holes = [unit + np.array([2 * i + 1, 2 * j + 1]) for i in range(n) for j in range(n)]
    if bad == "shared edge":
        holes[37] = holes[37] + [1, 0]  # its right side on hole 49's left side
    elif bad == "touching":  # a corner of one on another's: a polygon
        holes[37] = holes[37] + [1, 1]
    elif bad == "nested":
        holes.append(holes[50] * 0.5 + holes[50].mean(axis=0) * 0.5)
    elif bad == "outside":
        holes.append(holes[5] + [2 * n + 4, 0])
    elif bad == "in the corner":
        holes[0] = holes[0] - [1, 1]
    reference = shapely.Polygon(exterior, holes)
    result = attempt(exterior, holes)
    if shapely_accepts(reference):
        assert not isinstance(result, ValueError), result
        assert result.areas.sum() == pytest.approx(reference.area, rel=1e-12)
    else:
        assert isinstance(result, ValueError), shapely.validation.explain_validity(reference)
        assert_explains(result, exterior, holes)
    assert (bad in ("none", "touching")) == (not isinstance(result, ValueError))
    assert shapely.Polygon(exterior).area == pytest.approx((2 * n + 1) ** 2)


@pytest.mark.parametrize("poke", ["none", "crossing", "touching", "along"])
def test_rings_with_many_edges_close_together(poke) -> None:
    angles = np.linspace(0, 2 * np.pi, 300, endpoint=False)
    circle = np.stack([np.cos(angles), np.sin(angles)], axis=1)
    exterior, hole = circle, 0.999 * circle
    if poke == "crossing":
        hole[100] = 1.001 * circle[100]
    elif poke == "touching":
        hole[100] = circle[100]
    elif poke == "along":
        hole[100:103] = circle[100:103]
    reference = shapely.Polygon(exterior, [hole])
    result = attempt(exterior, [hole])
    if poke in ("none", "touching"):
        assert reference.is_valid
        assert not isinstance(result, ValueError), result
        assert result.areas.sum() == pytest.approx(reference.area, rel=1e-12)
    else:
        assert not reference.is_valid
        assert isinstance(result, pdl.IntersectingConstraintsError)
        assert_explains(result, exterior, [hole])


@pytest.mark.parametrize("scale", [1e-200, 1e-20, 1.0, 1e20, 1e200])
def test_at_every_scale(scale) -> None:
    exterior = np.array(SQUARE2, dtype=float) * scale
    touching = np.array([[0, 0], [1, 0.5], [0.5, 1]]) * scale
    cdt = pdl.triangulate_polygon(exterior, [touching])
    if scale < 1e150:  # the areas are doubles
        area = shapely.Polygon(exterior, [touching]).area
        assert cdt.areas.sum() == pytest.approx(area, rel=1e-12)
    else:
        unit = pdl.triangulate_polygon(exterior / scale, [touching / scale])
        assert cdt.nsimplex == unit.nsimplex
    with pytest.raises(pdl.IntersectingConstraintsError, match=r"share the edge from"):
        pdl.triangulate_polygon(exterior, [np.array(SHARED["corner hole"]) * scale])
    crossing = np.array([[1, 1], [3, 1], [3, 3], [1, 3]]) * scale
    with pytest.raises(pdl.IntersectingConstraintsError) as info:
        pdl.triangulate_polygon(exterior, [crossing])
    x, y = points_in(str(info.value))[-1]
    assert sorted([x / scale, y / scale]) == pytest.approx(
        [1.0, 2.0], rel=1e-12
    )  # (2, 1) or (1, 2)
