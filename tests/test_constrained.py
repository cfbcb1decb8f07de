"""ConstrainedDelaunay and triangulate_polygon, by the theory: every input segment is a chain
of constraint edges, every domain triangle is constrained-Delaunay (local test everywhere, brute
force with exact visibility on small inputs), the domain is what the rings and seeds say, and
the result agrees with Triangle on the same planar straight-line graphs."""

from __future__ import annotations

import math
import re
import warnings

import numpy as np
import pytest
import shapely
from hypothesis import Phase, given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

import pydelaunay as pdl
from cdt_helpers import (
    assert_conforming_delaunay,
    assert_conforming_gabriel,
    assert_constrained_delaunay_brute,
    assert_segments_are_chains,
    assert_valid_cdt,
    has_proper_crossing,
    is_unique_cdt,
    on_segment,
    pieces,
    polygon_area,
    pslg,
    region_areas,
    regular_polygon,
    ring_segments,
    run_isolated,
    segment_soups,
    square,
    star_polygons,
    triangle_area,
    triangle_can_take,
    triangle_reference,
)
from conftest import CLONES, edge_set, triangle_set

SQUARE_SEGMENTS = ring_segments(0, 4)

# Input points outside the domain warn ("points: k input points lie outside the domain"); the
# tests below that mean it check the warning with pytest.warns, random inputs just have them.
pytestmark = pytest.mark.filterwarnings("ignore:points:UserWarning")


def square_with_hole() -> tuple[np.ndarray, np.ndarray]:
    """A 4 x 4 square with a 2 x 2 square ring in the middle (points 4..7)."""
    return pslg([square(0, 4), square(1, 3)])


def build(points, segments=None, **kwargs) -> pdl.ConstrainedDelaunay:
    """ConstrainedDelaunay, checked for everything that holds for any input."""
    cdt = pdl.ConstrainedDelaunay(points, segments, **kwargs)
    enclosed = kwargs.get("domain", "enclosed" if "holes" in kwargs else "hull") != "hull"
    assert_valid_cdt(cdt, points, segments, enclosed=enclosed)
    return cdt


# -- basics ----------------------------------------------------------------------------------------


def test_square_with_a_centre_point() -> None:
    points = np.concatenate([square(0, 2), [[1.0, 1.0]]])
    cdt = build(points, SQUARE_SEGMENTS)
    assert cdt.nsimplex == 4 and cdt.npoints == 5
    assert edge_set(cdt.constraint_edges) == {(0, 1), (1, 2), (2, 3), (0, 3)}
    source = pieces(cdt)
    assert source == {(0, 1): 0, (1, 2): 1, (2, 3): 2, (0, 3): 3}
    assert cdt.is_constrained.sum() == 4
    np.testing.assert_array_equal(cdt.region, 0)
    assert repr(cdt) == "ConstrainedDelaunay(npoints=5, nsimplex=4, constraints=4)"
    assert_constrained_delaunay_brute(cdt)


def test_without_segments_it_is_the_delaunay_triangulation() -> None:
    points = np.random.default_rng(1).random((60, 2))
    cdt = build(points)
    assert triangle_set(cdt.simplices) == triangle_set(pdl.Delaunay(points).simplices)
    assert cdt.constraint_edges.shape == (0, 2) and not cdt.is_constrained.any()


def test_a_segment_forces_an_edge_the_delaunay_triangulation_lacks() -> None:
    # A flat rhombus: Delaunay joins the near vertices 1-3, the segment forces 0-2.
    points = np.array([[0.0, 0.0], [2.0, -0.5], [4.0, 0.0], [2.0, 0.5]])
    assert (1, 3) in {
        tuple(sorted(e))
        for t in pdl.Delaunay(points).simplices
        for e in ((t[0], t[1]), (t[1], t[2]), (t[2], t[0]))
    }
    cdt = build(points, [[0, 2]])
    assert triangle_set(cdt.simplices) == {(0, 1, 2), (0, 2, 3)}
    assert_constrained_delaunay_brute(cdt)


def test_areas_angles_and_smallest_angle() -> None:
    cdt = build(*square_with_hole(), holes=[[2, 2]])
    np.testing.assert_allclose(cdt.areas.sum(), 12.0, rtol=1e-15)
    assert np.all(cdt.areas > 0)
    np.testing.assert_allclose(cdt.angles.sum(axis=1), 180.0, rtol=1e-12)
    # The corner triangles (0, 0), (4, 0), (1, 1) have an angle atan(1/3) at (4, 0).
    assert cdt.smallest_angle == cdt.angles.min() == pytest.approx(math.degrees(math.atan(1 / 3)))
    assert np.isnan(pdl.ConstrainedDelaunay([[0, 0], [1, 1]]).smallest_angle)


# -- segments --------------------------------------------------------------------------------------


def test_segment_through_an_input_point_is_split_there() -> None:
    points = np.array([[0.0, 0.0], [2.0, 0.0], [1.0, 0.0], [1.0, 1.0], [1.0, -1.0]])
    cdt = build(points, [[0, 1]])
    assert edge_set(cdt.constraint_edges) == {(0, 2), (1, 2)}
    np.testing.assert_array_equal(cdt.constraint_source, [0, 0])


def test_crossing_segments_meet_at_an_added_point() -> None:
    points = np.array([[0.0, 0.0], [2.0, 2.0], [0.0, 2.0], [2.0, 0.0]])
    cdt = build(points, [[0, 1], [2, 3]])
    assert cdt.npoints == 5
    np.testing.assert_array_equal(cdt.points[4], [1.0, 1.0])
    for a, b in ((0, 1), (2, 3)):  # representable crossing: exactly on both segments
        assert on_segment(points[a], points[b], cdt.points[4])[0]
    source = pieces(cdt)
    assert source == {(0, 4): 0, (1, 4): 0, (2, 4): 1, (3, 4): 1}
    assert cdt.nsimplex == 4 and cdt.is_constrained.sum() == 8
    assert_constrained_delaunay_brute(cdt)


def test_representable_crossing_is_exact() -> None:
    """(1, 0)-(4, 3) and (3, 3)-(3, 0) cross at (3, 2) exactly, a double: the crossing point
    must be that point, so that the vertical segment stays straight and passes through the
    input point (3, 1) that lies on it."""
    points = np.array([[3.0, 0.0], [3.0, 1.0], [3.0, 3.0], [1.0, 0.0], [4.0, 3.0]])
    cdt = pdl.ConstrainedDelaunay(points, [[3, 4], [2, 0]])
    assert cdt.npoints == 6
    np.testing.assert_array_equal(cdt.points[5], [3.0, 2.0])
    assert_valid_cdt(cdt, points, [[3, 4], [2, 0]])
    assert {(0, 1), (1, 5), (2, 5)} <= edge_set(cdt.constraint_edges)


def test_crossing_is_the_nearest_double() -> None:
    """(0, 0)-(1, 1) and (0, 1)-(3, 0) cross at (3/4, 3/4); (0, 0)-(1, 3) and (0, 1)-(1, 0)
    at (1/4, 3/4); (0, 0)-(3, 1) and (0, 1)-(1, 0) at (3/4, 1/4): all doubles. And
    (0, 0)-(1, 1) with (0, 1)-(10, 0) cross at (10/11, 10/11), which is not: the crossing is
    the double nearest to it."""
    from fractions import Fraction

    for a, b, c, d, want in [
        ((0, 0), (1, 1), (0, 1), (3, 0), (Fraction(3, 4), Fraction(3, 4))),
        ((0, 0), (1, 3), (0, 1), (1, 0), (Fraction(1, 4), Fraction(3, 4))),
        ((0, 0), (3, 1), (0, 1), (1, 0), (Fraction(3, 4), Fraction(1, 4))),
        ((0, 0), (1, 1), (0, 1), (10, 0), (Fraction(10, 11), Fraction(10, 11))),
        ((0.1, 0.2), (0.7, 0.9), (0.0, 0.8), (0.9, 0.3), None),
    ]:
        points = np.array([a, b, c, d], dtype=float)
        cdt = pdl.ConstrainedDelaunay(points, [[0, 1], [2, 3]])
        assert cdt.npoints == 5
        got = cdt.points[4]
        if want is None:  # the exact crossing of the four doubles, with Fractions
            pa, pb, pc, pd = (tuple(map(Fraction, p)) for p in points)
            den = (pb[0] - pa[0]) * (pd[1] - pc[1]) - (pb[1] - pa[1]) * (pd[0] - pc[0])
            t = ((pc[0] - pa[0]) * (pd[1] - pc[1]) - (pc[1] - pa[1]) * (pd[0] - pc[0])) / den
            want = (pa[0] + t * (pb[0] - pa[0]), pa[1] + t * (pb[1] - pa[1]))
        for coordinate, exact in zip(got, want):
            error = abs(Fraction(float(coordinate)) - exact)
            below, above = np.nextafter(coordinate, -np.inf), np.nextafter(coordinate, np.inf)
            assert error <= abs(Fraction(float(below)) - exact), (coordinate, exact)
            assert error <= abs(Fraction(float(above)) - exact), (coordinate, exact)


@pytest.mark.parametrize("conforming", ["delaunay", "gabriel"])
def test_conforming_after_a_rounded_crossing(conforming: str) -> None:
    """The same input, conforming: splitting the crossing's slightly bent piece must not put
    a second vertex on the input point (3, 1) or leave a clockwise triangle."""
    points = np.array([[3.0, 0.0], [3.0, 1.0], [3.0, 3.0], [1.0, 0.0], [4.0, 3.0]])
    cdt = pdl.ConstrainedDelaunay(points, [[3, 4], [2, 0]], conforming=conforming)
    added = cdt.points[len(points) :]
    assert not (added[:, None, :] == points[None, :, :]).all(axis=2).any(), "a repeated vertex"
    assert_valid_cdt(cdt, points, [[3, 4], [2, 0]])


def test_three_segments_through_one_crossing() -> None:
    points = np.array([[0.0, 0.0], [2.0, 2.0], [0.0, 2.0], [2.0, 0.0], [1.0, -1.0], [1.0, 3.0]])
    cdt = build(points, [[0, 1], [2, 3], [4, 5]])
    assert cdt.npoints == 7  # one crossing point, shared
    assert len(cdt.constraint_edges) == 6


def test_random_crossings() -> None:
    rng = np.random.default_rng(7)
    points = rng.random((16, 2))
    segments = np.arange(16).reshape(8, 2)
    cdt = build(points, segments)
    assert cdt.npoints > 16  # with probability 1 some of 8 random segments cross


@pytest.mark.parametrize(
    "segments, sources",
    [
        ([[0, 2], [1, 3]], {(0, 1): 0, (1, 2): 0, (2, 3): 1}),  # overlap in the middle
        ([[1, 2], [0, 3]], {(0, 1): 1, (1, 2): 0, (2, 3): 1}),  # one inside the other
        ([[0, 3], [0, 1], [2, 3]], {(0, 1): 0, (1, 2): 0, (2, 3): 0}),  # covered by one
        ([[3, 1], [2, 0]], {(0, 1): 1, (1, 2): 0, (2, 3): 0}),  # reversed ends
    ],
)
def test_overlapping_collinear_segments(segments, sources) -> None:
    points = np.array([[0.0, 0.0], [1.0, 0.0], [2.0, 0.0], [3.0, 0.0], [1.5, 1.0], [1.5, -1.0]])
    cdt = build(points, segments)
    assert cdt.npoints == 6
    got = pieces(cdt)
    assert got == sources


def test_repeated_segments_and_duplicate_points() -> None:
    # Point 4 repeats point 1; segments name either copy, and the same segment twice.
    points = np.concatenate([square(0, 1), [[1.0, 0.0]]])
    cdt = build(points, [[0, 4], [1, 0], [4, 2], [2, 3], [3, 0]], domain="enclosed")
    np.testing.assert_array_equal(cdt.vertex_of_point, [0, 1, 2, 3, 1])
    assert len(cdt.constraint_edges) == 4 and cdt.nsimplex == 2
    source = pieces(cdt)
    assert source[(0, 1)] == 0 and source[(1, 2)] == 2
    assert 4 not in cdt.simplices and 4 not in cdt.points_outside_domain


def test_integral_float_segments_are_accepted() -> None:
    a = pdl.ConstrainedDelaunay(square(0, 1), SQUARE_SEGMENTS.astype(np.float64))
    b = pdl.ConstrainedDelaunay(square(0, 1), SQUARE_SEGMENTS)
    np.testing.assert_array_equal(a.constraint_edges, b.constraint_edges)


def test_collinear_points_keep_their_segments() -> None:
    """All points on a line: no triangles, but the segment is still a chain of constraints."""
    points = np.array([[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]])
    cdt = pdl.ConstrainedDelaunay(points, [[0, 2]])
    assert cdt.simplices.shape == (0, 3)
    np.testing.assert_array_equal(cdt.find_simplex([[1.0, 0.0]]), [-1])
    assert edge_set(cdt.constraint_edges) == {(0, 1), (1, 2)}


@pytest.mark.parametrize("points", [np.empty((0, 2)), [[0.5, 0.5]], [[0, 0], [0, 0], [0, 0]]])
def test_fewer_than_three_distinct_points(points) -> None:
    cdt = build(points)
    assert cdt.nsimplex == 0 and len(cdt.constraint_edges) == 0
    np.testing.assert_array_equal(cdt.find_simplex([[0.0, 0.0], [0.5, 0.5]]), [-1, -1])


# -- on_intersection="raise" -----------------------------------------------------------------------


def test_raise_on_crossing_names_both_segments() -> None:
    points = np.array([[0.0, 0.0], [2.0, 2.0], [0.0, 2.0], [2.0, 0.0], [5.0, 5.0], [6.0, 5.0]])
    assert issubclass(pdl.IntersectingConstraintsError, ValueError)
    message = r"^segments 1 and 2 cross or overlap at \(1\.0, 1\.0\)$"
    with pytest.raises(pdl.IntersectingConstraintsError, match=message):
        pdl.ConstrainedDelaunay(points, [[4, 5], [0, 1], [2, 3]], on_intersection="raise")


def test_self_crossing_ring_with_a_crossing_halfway_between_doubles() -> None:
    """One of this ring's crossings lies exactly halfway between two doubles (rounded to the
    even one); an earlier build crashed there."""
    ring = [[2, 0], [1, 3], [3, 1], [0, 1], [2, 2], [2, 1], [1, 2]]
    cdt = pdl.triangulate_polygon(ring)
    assert cdt.npoints > len(ring)
    points, segments = pslg([np.array(ring, dtype=float)])
    assert_valid_cdt(cdt, points, segments, enclosed=True)


def test_a_crossing_an_ulp_from_an_input_point_is_exact() -> None:
    """(0, 0)-(2, 0) and (1, 5e-324)-(1, -1) cross at (1, 0), one ulp from the input point
    (1, 5e-324): the crossing is a double, so it is a point of its own, exactly there, and both
    segments are straight chains through it (the horizontal one does not bend through the
    input point, whose rounding cell it misses). It is still a crossing."""
    points = [[0.0, 0.0], [2.0, 0.0], [1.0, 5e-324], [1.0, -1.0]]
    cdt = pdl.ConstrainedDelaunay(points, [[0, 1], [2, 3]])
    assert cdt.npoints == 5
    assert cdt.points[4].tolist() == [1.0, 0.0]
    assert pieces(cdt) == {(0, 4): 0, (1, 4): 0, (2, 4): 1, (3, 4): 1}
    with pytest.raises(pdl.IntersectingConstraintsError, match=r"^segments 0 and 1 cross"):
        pdl.ConstrainedDelaunay(points, [[0, 1], [2, 3]], on_intersection="raise")


def test_raise_counts_the_other_crossings() -> None:
    points = np.array([[0.0, 0.0], [2.0, 2.0], [0.0, 2.0], [2.0, 0.0], [1.5, -1.0], [1.5, 3.0]])
    with pytest.raises(pdl.IntersectingConstraintsError, match=r"^segments 0 and 1 .*\(and 2 more"):
        pdl.ConstrainedDelaunay(points, [[0, 1], [2, 3], [4, 5]], on_intersection="raise")


@pytest.mark.parametrize(
    "segments", [[[0, 2], [1, 3]], [[1, 2], [0, 3]]], ids=["overlap", "inside"]
)
def test_raise_on_overlap(segments) -> None:
    points = np.array([[0.0, 0.0], [1.0, 0.0], [2.0, 0.0], [3.0, 0.0], [1.0, 1.0]])
    with pytest.raises(
        pdl.IntersectingConstraintsError, match=r"^segments 0 and 1 cross or overlap"
    ):
        pdl.ConstrainedDelaunay(points, segments, on_intersection="raise")


def test_raise_accepts_segments_that_only_share_ends_or_points() -> None:
    points = np.concatenate([square(0, 2), [[1.0, 0.0], [1.0, 1.0]]])
    # A ring, a spoke from a corner to the centre, and a segment through the input point 4.
    segments = np.concatenate([SQUARE_SEGMENTS, [[0, 5], [5, 4]]])
    cdt = pdl.ConstrainedDelaunay(points, segments, on_intersection="raise")
    assert cdt.npoints == len(points)
    through = pdl.ConstrainedDelaunay(points, [[0, 1]], on_intersection="raise")
    assert len(through.constraint_edges) == 2


def test_raise_on_a_self_intersecting_ring() -> None:
    bowtie = [[0, 0], [2, 2], [2, 0], [0, 2]]
    with pytest.raises(pdl.IntersectingConstraintsError, match="segments 0 and 2"):
        pdl.triangulate_polygon(bowtie, on_intersection="raise")
    cdt = pdl.triangulate_polygon(bowtie)  # split: two triangles meeting at the crossing
    assert cdt.areas.sum() == pytest.approx(2.0) and cdt.npoints == 5


# -- domains, holes, regions -----------------------------------------------------------------------


def test_hull_enclosed_and_nesting_domains() -> None:
    points, segments = square_with_hole()
    hull = build(points, segments)
    assert hull.areas.sum() == pytest.approx(16.0)
    assert len(np.unique(hull.region)) == 2
    enclosed = build(points, segments, domain="enclosed")
    assert triangle_set(enclosed.simplices) == triangle_set(hull.simplices)
    nesting = build(points, segments, domain="nesting")
    assert nesting.areas.sum() == pytest.approx(12.0)
    seeded = build(points, segments, holes=[[2, 2]])
    assert seeded.areas.sum() == pytest.approx(12.0)


def test_hole_seed_removes_the_hole() -> None:
    points, segments = square_with_hole()
    points = np.concatenate([points, [[2.0, 2.0], [0.5, 2.0]]])  # one point in the hole
    with pytest.warns(UserWarning, match=r"^points: 1 input points lie outside the domain"):
        cdt = build(points, segments, holes=[[2.5, 1.5]])
    assert cdt.areas.sum() == pytest.approx(12.0)
    np.testing.assert_array_equal(
        cdt.find_simplex([[2, 2], [2.9, 2.9], [0.5, 0.5]]) >= 0, [False, False, True]
    )
    np.testing.assert_array_equal(cdt.points_outside_domain, [8])
    assert len(np.unique(cdt.region)) == 1


def test_hole_seed_outside_every_ring_warns() -> None:
    points, segments = square_with_hole()
    with pytest.warns(UserWarning, match=r"holes: seed\(s\) \[1\] lie outside the domain"):
        cdt = pdl.ConstrainedDelaunay(points, segments, holes=[[2, 2], [9, 9]])
    assert cdt.areas.sum() == pytest.approx(12.0)


def test_two_seeds_in_one_hole_do_not_warn() -> None:
    """Triangle accepts any number of seeds per hole; the second seed is inside a ring."""
    points, segments = square_with_hole()
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        cdt = pdl.ConstrainedDelaunay(points, segments, holes=[[2, 2], [2.5, 2.5]])
    assert cdt.areas.sum() == pytest.approx(12.0)


@pytest.mark.parametrize("holes", [None, [], np.empty((0, 2))], ids=["None", "list", "array"])
def test_no_holes_is_no_holes(holes) -> None:
    """An empty holes argument is no holes: the default domain stays the hull."""
    points = np.random.default_rng(3).random((20, 2))
    cdt = pdl.ConstrainedDelaunay(points, holes=holes)
    assert cdt.nsimplex == pdl.ConstrainedDelaunay(points).nsimplex > 0


def test_hole_seed_with_the_hull_domain() -> None:
    points, segments = square_with_hole()
    cdt = build(points, segments, holes=[[2, 2]], domain="hull")
    assert cdt.areas.sum() == pytest.approx(12.0)


def test_enclosed_domain_drops_open_segments_and_outside_points() -> None:
    # A closed triangle ring, an open polyline leaving it, and points outside.
    points = np.array(
        [[0, 0], [4, 0], [2, 3], [2, 1], [6, 1], [6, 3], [-1, 3], [5, -1]], dtype=np.float64
    )
    segments = [[0, 1], [1, 2], [2, 0], [3, 4], [4, 5]]
    with pytest.warns(UserWarning, match=r"^points: 4 input points lie outside the domain"):
        cdt = build(points, segments, domain="enclosed")
    assert cdt.areas.sum() == pytest.approx(6.0)
    np.testing.assert_array_equal(cdt.points_outside_domain, [4, 5, 6, 7])
    assert len(np.unique(cdt.region)) == 1
    assert_segments_are_chains(cdt, points, segments)  # the open ones too, outside the domain


def test_nesting_island_in_a_hole() -> None:
    rings = [square(0, 6), square(1, 5), square(2, 4)]
    points, segments = pslg(rings)
    cdt = build(points, segments, domain="nesting")
    assert cdt.areas.sum() == pytest.approx(36 - 16 + 4)
    assert len(np.unique(cdt.region)) == 2
    np.testing.assert_array_equal(region_areas(cdt), [4.0, 20.0])
    np.testing.assert_array_equal(
        cdt.find_simplex([[0.5, 0.5], [1.5, 3], [3, 3]]) >= 0, [True, False, True]
    )
    # As Triangle would need it: the middle ring is a hole, found from a seed.
    seeded = build(points, segments, holes=[[1.5, 3.0]])
    assert triangle_set(seeded.simplices) == triangle_set(cdt.simplices)


@pytest.mark.parametrize(
    "extra, regions",
    [([], 1), ([[0, 2]], 2), ([[0, 2], [1, 3]], 4)],
    ids=["square", "diagonal", "both diagonals"],
)
def test_regions_of_a_square(extra, regions) -> None:
    segments = np.concatenate([SQUARE_SEGMENTS, np.reshape(extra, (-1, 2))]).astype(int)
    cdt = build(square(0, 2), segments)
    assert len(np.unique(cdt.region)) == regions
    np.testing.assert_allclose(region_areas(cdt), 4.0 / regions)


def test_unknown_domain() -> None:
    with pytest.raises(ValueError, match=r"^domain must be 'hull', 'enclosed' or 'nesting'"):
        pdl.ConstrainedDelaunay(square(0, 1), SQUARE_SEGMENTS, domain="inside")


# -- queries ---------------------------------------------------------------------------------------


def test_find_simplex_in_the_domain_and_not_in_holes() -> None:
    outer, hole = regular_polygon(12, 3.0), regular_polygon(5, 1.0, phase=0.3)
    cdt = pdl.triangulate_polygon(outer, [hole])
    polygon = shapely.Polygon(outer, [hole])
    xi = np.random.default_rng(4).uniform(-3.5, 3.5, (500, 2))
    found = cdt.find_simplex(xi)
    assert found.dtype == np.int32 and found.shape == (500,)
    np.testing.assert_array_equal(found >= 0, shapely.contains_xy(polygon, xi[:, 0], xi[:, 1]))
    p, s, q = cdt.points, cdt.simplices[found[found >= 0]], xi[found >= 0]
    for r in range(3):
        assert np.all(pdl.orient2d(p[s[:, r]], p[s[:, (r + 1) % 3]], q) >= 0)
    assert cdt.find_simplex([0.0, 0.0]) == -1
    assert cdt.find_simplex(xi.reshape(10, 50, 2)).shape == (10, 50)


def test_find_simplex_on_vertices_and_edges() -> None:
    cdt = pdl.ConstrainedDelaunay(*square_with_hole(), holes=[[2, 2]])
    on_boundary = np.concatenate([cdt.points, [[2.0, 0.0], [2.0, 1.0], [1.0, 2.0]]])
    assert np.all(cdt.find_simplex(on_boundary) >= 0)


# -- conforming ------------------------------------------------------------------------------------


def conforming_input() -> tuple[np.ndarray, np.ndarray]:
    """Long thin segments next to points that encroach them."""
    rng = np.random.default_rng(11)
    points, segments = pslg([square(0, 4)], [[0.5, 2.0], [3.5, 2.1], *rng.uniform(0, 4, (12, 2))])
    return points, np.concatenate([segments, [[4, 5]]])


@pytest.mark.parametrize("conforming", ["delaunay", "gabriel"])
def test_conforming(conforming: str) -> None:
    points, segments = conforming_input()
    plain = pdl.ConstrainedDelaunay(points, segments)
    check = assert_conforming_gabriel if conforming == "gabriel" else assert_conforming_delaunay
    with pytest.raises(AssertionError):  # the input is not conforming already
        check(plain)
    cdt = build(points, segments, conforming=conforming)
    assert cdt.npoints > len(points)
    assert_conforming_delaunay(cdt)
    if conforming == "gabriel":
        assert_conforming_gabriel(cdt)
    assert cdt.areas.sum() == pytest.approx(16.0)


def test_conforming_never_inverts_a_triangle() -> None:
    """Two segments at 18 degrees: Gabriel splitting runs down to the apex until rounded
    midpoints would fall beside their edges. An earlier build forced one on anyway and left a
    clockwise triangle, and then a free edge that no flip had reached; now conforming stops
    short there, with a warning, and the triangulation is constrained-Delaunay."""
    points = np.array([[3.0, 0.0], [0.0, 1.0], [0.0, 2.0], [2.0, 2.0]])
    with pytest.warns(UserWarning, match="could not be split further"):
        cdt = pdl.ConstrainedDelaunay(points, [[0, 1], [0, 2]], conforming="gabriel")
    p, s = cdt.points, cdt.simplices
    assert (pdl.orient2d(p[s[:, 0]], p[s[:, 1]], p[s[:, 2]]) > 0).all()
    assert_valid_cdt(cdt, points, [[0, 1], [0, 2]])
    assert cdt.areas.sum() == pytest.approx(3.5, rel=1e-12)  # the hull's


def test_gabriel_conforming_near_a_tiny_gap_does_not_crash() -> None:
    """A vertex 1e-17 above a segment's end: the diametral circles of the pieces cannot shrink
    below the spacing of doubles near 1, and make_conforming_Gabriel_2 crashed (SIGSEGV)
    instead of stopping or raising."""
    result = run_isolated(
        "cdt = pdl.ConstrainedDelaunay([[1.0, 1e-17], [0.0, 1.0], [1.0, 0.0]], [[2, 1]],"
        " conforming='gabriel')\n"
        "print(cdt.npoints)"
    )
    assert result.returncode == 0, result.stderr[-2000:]


def test_unknown_conforming_and_on_intersection() -> None:
    with pytest.raises(ValueError, match=r"^conforming must be None, 'delaunay' or 'gabriel', not"):
        pdl.ConstrainedDelaunay(square(0, 1), SQUARE_SEGMENTS, conforming="yes")
    with pytest.raises(ValueError, match=r"^on_intersection must be 'split' or 'raise', not"):
        pdl.ConstrainedDelaunay(square(0, 1), SQUARE_SEGMENTS, on_intersection="ignore")


# -- triangulate_polygon ---------------------------------------------------------------------------


def test_triangulate_polygon_with_holes() -> None:
    outer = regular_polygon(16, 10.0)
    holes = [square(-5, -2), regular_polygon(6, 1.5, center=(3.0, 3.0))]
    cdt = pdl.triangulate_polygon(outer, holes)
    points, segments = pslg([outer, *holes])
    assert_valid_cdt(cdt, points, segments, enclosed=True)
    assert cdt.areas.sum() == pytest.approx(polygon_area(outer, holes), rel=1e-13)
    assert np.all(cdt.find_simplex([[-3.5, -3.5], [3.0, 3.0]]) == -1)


@pytest.mark.parametrize("close", [False, True], ids=["open", "closed"])
@pytest.mark.parametrize("clockwise", [False, True], ids=["ccw", "cw"])
def test_rings_open_or_closed_either_orientation(close: bool, clockwise: bool) -> None:
    outer, hole = regular_polygon(9, 2.0), regular_polygon(4, 0.5)
    reference = pdl.triangulate_polygon(outer, [hole])

    def ring(r: np.ndarray) -> np.ndarray:
        r = r[::-1] if clockwise else r
        return np.concatenate([r, r[:1]]) if close else r

    cdt = pdl.triangulate_polygon(ring(outer), [ring(hole)])
    assert cdt.nsimplex == reference.nsimplex
    assert cdt.areas.sum() == pytest.approx(reference.areas.sum(), rel=1e-14)
    assert cdt.npoints == 13


def test_triangulate_polygon_from_shapely() -> None:
    outer, hole = regular_polygon(10, 3.0), square(-1, 1)
    polygon = shapely.Polygon(outer, [hole])
    cdt = pdl.triangulate_polygon(polygon)
    assert cdt.areas.sum() == pytest.approx(polygon.area, rel=1e-13)
    assert cdt.npoints == 14  # the closing points are dropped
    assert cdt.find_simplex([0.0, 0.0]) == -1
    assert_valid_cdt(
        cdt, cdt.points, np.concatenate([ring_segments(0, 10), ring_segments(10, 4)]), enclosed=True
    )


def test_triangulate_multipolygon_from_shapely() -> None:
    # Two squares side by side, and a polygon inside the other's hole (an island).
    a = shapely.Polygon(square(0, 6), [square(1, 5)])
    island = shapely.Polygon(square(2, 4))
    b = shapely.Polygon(square(7, 8))
    multi = shapely.MultiPolygon([a, island, b])
    assert multi.is_valid
    cdt = pdl.triangulate_polygon(multi)
    assert cdt.areas.sum() == pytest.approx(multi.area)
    np.testing.assert_allclose(region_areas(cdt), [1.0, 4.0, 20.0])
    xi = np.random.default_rng(5).uniform(-1, 9, (400, 2))
    np.testing.assert_array_equal(cdt.find_simplex(xi) >= 0, shapely.contains_xy(multi, *xi.T))


def test_triangulate_polygon_extra_holes_with_shapely() -> None:
    cdt = pdl.triangulate_polygon(shapely.Polygon(square(0, 4)), holes=[square(1, 2)])
    assert cdt.areas.sum() == pytest.approx(15.0)


def test_triangulate_polygon_with_repeated_consecutive_points() -> None:
    ring = np.array([[0, 0], [0, 0], [2, 0], [2, 2], [2, 2], [0, 2], [0, 0]], dtype=np.float64)
    cdt = pdl.triangulate_polygon(ring)
    assert cdt.npoints == 4 and cdt.nsimplex == 2


# -- agreement with Triangle -----------------------------------------------------------------------


def assert_agrees_with_triangle(points, segments, holes=None) -> pdl.ConstrainedDelaunay:
    """Same number of points and triangles, same area; same triangles when the CDT is unique
    and nothing was added. Segments must be distinct: Triangle mishandles repeated ones."""
    cdt = pdl.ConstrainedDelaunay(points, segments, holes=holes, domain="enclosed")
    ref = triangle_reference(points, segments, holes)
    assert cdt.npoints == len(ref["vertices"])
    assert cdt.nsimplex == len(ref["triangles"])
    assert cdt.areas.sum() == pytest.approx(
        triangle_area(ref["vertices"], ref["triangles"]), rel=1e-12, abs=1e-15
    )
    if cdt.npoints == len(points) and is_unique_cdt(cdt):
        assert triangle_set(cdt.simplices) == triangle_set(ref["triangles"])
    return cdt


def test_agrees_with_triangle_on_a_polygon_with_holes_and_points() -> None:
    rng = np.random.default_rng(6)
    points, segments = pslg(
        [regular_polygon(20, 5.0), square(-3, -1), regular_polygon(7, 1.0, (2.0, 1.0))],
        rng.uniform(-5, 5, (200, 2)),
    )
    cdt = assert_agrees_with_triangle(points, segments, holes=[[-2, -2], [2, 1]])
    assert is_unique_cdt(cdt) and cdt.npoints == len(points)


def test_agrees_with_triangle_on_crossing_segments() -> None:
    rng = np.random.default_rng(8)
    points, segments = pslg([regular_polygon(12, 5.0)], rng.uniform(-4, 4, (40, 2)))
    segments = np.concatenate([segments, np.arange(12, 52).reshape(20, 2)])
    cdt = assert_agrees_with_triangle(points, segments)
    assert cdt.npoints > len(points)


# -- property tests --------------------------------------------------------------------------------


@settings(max_examples=80, deadline=None)
@given(star_polygons(), arrays(np.float64, (8, 2), elements=st.floats(-1, 1)))
def test_random_polygons_with_holes(rings, free: np.ndarray) -> None:
    outer, hole = rings
    cdt = pdl.triangulate_polygon(outer, [hole])
    points, segments = pslg([outer, hole])
    assert_valid_cdt(cdt, points, segments, enclosed=True)
    assert cdt.areas.sum() == pytest.approx(polygon_area(outer, [hole]), rel=1e-12)
    assert cdt.find_simplex([0.0, 0.0]) == -1
    # With free points, the hole seed at the centre: the same domain, and Triangle agrees.
    points, segments = pslg([outer, hole], free)
    seeded = pdl.ConstrainedDelaunay(points, segments, holes=[[0.0, 0.0]])
    assert_valid_cdt(seeded, points, segments, enclosed=True)
    assert seeded.areas.sum() == pytest.approx(cdt.areas.sum(), rel=1e-12)
    # Free points strictly outside the polygon or inside the hole, and not repeating another
    # point, are outside the domain.
    polygon = shapely.Polygon(outer, [hole])
    out = ~shapely.intersects_xy(polygon, free[:, 0], free[:, 1])
    first = len(points) - len(free)
    kept = seeded.vertex_of_point[first:] == np.arange(first, len(points))
    np.testing.assert_array_equal(seeded.points_outside_domain, first + np.flatnonzero(out & kept))
    if len(np.unique(free, axis=0)) == len(free) and triangle_can_take(free):
        assert_agrees_with_triangle(points, segments, holes=[[0.0, 0.0]])


# No shrinking: the known failure would be shrunk at length on every run.
@settings(max_examples=150, deadline=None, phases=[Phase.explicit, Phase.reuse, Phase.generate])
@given(st.one_of(segment_soups(grid=False), segment_soups(grid=True)))
def test_random_segment_soups(soup) -> None:
    points, segments = soup
    cdt = pdl.ConstrainedDelaunay(points, segments)
    assert_valid_cdt(cdt, points, segments)
    assert_constrained_delaunay_brute(cdt)
    # Only crossings add points (a crossing a hair from a vertex may go through the vertex).
    assert cdt.npoints == len(points) or has_proper_crossing(points, segments)
    enclosed = pdl.ConstrainedDelaunay(points, segments, domain="enclosed")
    assert_valid_cdt(enclosed, points, segments, enclosed=True)
    assert set(triangle_set(enclosed.simplices)) <= set(triangle_set(cdt.simplices))
    # Without crossings nothing is computed, and Triangle must agree exactly (with crossings,
    # both round the crossing points, and at 1e-85 from a vertex they round differently).
    distinct = len(np.unique(points, axis=0)) == len(points)
    unique_segments = np.unique(np.sort(segments, axis=1), axis=0).reshape(-1, 2)
    if distinct and len(unique_segments) == len(segments) and triangle_can_take(points):
        if not has_proper_crossing(points, segments):
            assert_agrees_with_triangle(points, segments)


@settings(max_examples=100, deadline=None)
@given(segment_soups(grid=True))
def test_random_crossing_soups_agree_with_triangle(soup) -> None:
    """On small integers a crossing is either exactly at a vertex or well away from all:
    Triangle and CGAL add the same points."""
    points, segments = soup
    segments = np.unique(np.sort(segments, axis=1), axis=0).reshape(-1, 2)
    if len(np.unique(points, axis=0)) == len(points):
        assert_agrees_with_triangle(points, segments)


@settings(max_examples=60, deadline=None)
@given(segment_soups(grid=True), st.sampled_from(["delaunay", "gabriel"]))
def test_random_soups_conforming(soup, conforming: str) -> None:
    """On small integer coordinates: float soups with tiny coordinates crash the Gabriel
    conformer (test_gabriel_conforming_near_a_tiny_gap_does_not_crash). A piece bent by a
    rounded crossing may have no midpoint that splits it into counter-clockwise triangles:
    then conforming stops short there, with a warning, and the triangulation stays valid; so
    does it where small angles run out of point budget."""
    points, segments = soup
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        cdt = pdl.ConstrainedDelaunay(points, segments, conforming=conforming)
    assert_valid_cdt(cdt, points, segments)
    stopped_short = any("could not be split" in str(w.message) for w in caught)
    if not stopped_short:  # (a crossing's bent piece, or small angles that ran out of budget)
        assert_conforming_delaunay(cdt)
        if conforming == "gabriel":
            assert_conforming_gabriel(cdt)
    hull = pdl.ConstrainedDelaunay(points, segments)
    assert cdt.areas.sum() == pytest.approx(hull.areas.sum(), rel=1e-12, abs=1e-15)


# -- bad input -------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "segments, message",
    [
        ([[0, 1], [2, 4]], r"segments has an index out of range \(4, for 4 points\) at row 1"),
        ([[0, 1], [1, 2], [-1, 0]], r"segments has an index out of range \(-1, for 4 points\) at"),
        ([[0, 2**40]], r"segments has an index out of range \(1099511627776, for 4 points\)"),
        ([[0, 1], [2, 2]], r"segments has a zero-length segment at row 1 \(points 2 and 2"),
        ([[0, 0.5]], r"segments must hold integer point indices, got float64"),
        ([[0, np.nan]], r"segments must hold integer point indices, got float64"),
        ([["0", "1"]], r"segments must hold integer point indices"),
        ([0, 1], r"segments must have shape \(s, 2\), got shape \(2,\)"),
        ([[0, 1, 2]], r"segments must have shape \(s, 2\), got shape \(1, 3\)"),
        ([[0, 1], [2]], r"segments must be an integer array of shape \(s, 2\)"),
    ],
    ids=[
        "out of range",
        "negative",
        "huge",
        "zero length",
        "fractional",
        "nan",
        "strings",
        "1-d",
        "3 columns",
        "ragged",
    ],
)
def test_bad_segments(segments, message: str) -> None:
    with pytest.raises(ValueError, match=rf"^{message}"):
        pdl.ConstrainedDelaunay(square(0, 1), segments)


def test_segment_between_duplicate_points_is_zero_length() -> None:
    points = np.concatenate([square(0, 1), [[1.0, 1.0]]])
    message = r"^segments has a zero-length segment at row 0 \(points 2 and 4 coincide\)"
    with pytest.raises(ValueError, match=message):
        pdl.ConstrainedDelaunay(points, [[2, 4]])


@pytest.mark.parametrize("bad, shown", [(np.nan, "nan"), (np.inf, "inf"), (-np.inf, "-inf")])
def test_non_finite_points_holes_and_rings(bad: float, shown: str) -> None:
    points = square(0, 1)
    points[2, 1] = bad
    calls = {
        "points": lambda: pdl.ConstrainedDelaunay(points, SQUARE_SEGMENTS),
        "holes": lambda: pdl.ConstrainedDelaunay(square(0, 1), holes=[[0.5, 0.5], points[2]]),
        "exterior": lambda: pdl.triangulate_polygon(points),
        r"holes\[1\]": lambda: pdl.triangulate_polygon(square(-5, 5), [square(-4, -3), points]),
    }
    for name, call in calls.items():
        row = 1 if name == "holes" else 2
        with pytest.raises(
            ValueError, match=rf"^{name} has a non-finite coordinate \({shown}\) at row {row}$"
        ):
            call()


def test_find_simplex_bad_queries() -> None:
    cdt = pdl.ConstrainedDelaunay(square(0, 1), SQUARE_SEGMENTS)
    with pytest.raises(ValueError, match=r"^xi must have shape \(\.\.\., 2\), got shape \(3,\)"):
        cdt.find_simplex([0.0, 0.5, 1.0])
    with pytest.raises(ValueError, match=r"^xi has a non-finite coordinate \(nan\) at row 1$"):
        cdt.find_simplex([[0.5, 0.5], [np.nan, 0.5]])


@pytest.mark.parametrize(
    "call, message",
    [
        (lambda: pdl.ConstrainedDelaunay([[0, 0, 0]]), r"points must have shape \(n, 2\)"),
        (lambda: pdl.ConstrainedDelaunay([[0, "a"]]), r"points must be a real-valued array"),
        (
            lambda: pdl.ConstrainedDelaunay(square(0, 1), holes=[1, 2, 3]),
            r"holes must have shape \(n, 2\)",
        ),
        (
            lambda: pdl.triangulate_polygon([[0, 0, 1], [1, 0, 1], [0, 1, 1]]),
            r"exterior must have shape \(n, 2\)",
        ),
        (
            lambda: pdl.triangulate_polygon([[0, 0], [1, 0], [0, 0]]),
            r"exterior must have at least 3 distinct points",
        ),
        (
            lambda: pdl.triangulate_polygon([[0, 0], [1, 1]]),
            r"exterior must have at least 3 distinct points",
        ),
        (
            lambda: pdl.triangulate_polygon(square(0, 4), [square(1, 2), [[1, 1], [1, 1], [2, 2]]]),
            r"holes\[1\] must have at least 3 distinct points",
        ),
        (
            lambda: pdl.triangulate_polygon(shapely.Polygon(square(0, 4)), [[[1, 1], [2, 2]]]),
            r"holes\[0\] must have at least 3 distinct points",
        ),
    ],
    ids=[
        "points shape",
        "points strings",
        "holes shape",
        "ring shape",
        "ring 2 distinct",
        "ring 2 points",
        "hole ring",
        "extra hole with shapely",
    ],
)
def test_bad_shapes_and_rings(call, message: str) -> None:
    with pytest.raises(ValueError, match=rf"^{message}"):
        call()


# -- pickling and copies ------------------------------------------------------------------------


def crossing_polygon() -> tuple[np.ndarray, np.ndarray, pdl.ConstrainedDelaunay]:
    """A polygon with a hole (seeded), free points (one in the hole), and two segments crossing
    beside the hole."""
    rng = np.random.default_rng(9)
    points, segments = pslg(
        [regular_polygon(11, 4.0, phase=0.1), regular_polygon(5, 1.0, phase=0.2)],
        [
            [-3.0, -2.0],
            [3.0, -1.5],
            [1.5, -3.0],
            [2.5, 2.0],
            [0.1, 0.1],
            *rng.uniform(-2, 2, (20, 2)),
        ],
    )
    segments = np.concatenate([segments, [[16, 17], [18, 19]]])
    with pytest.warns(UserWarning, match="outside the domain"):  # free points in the hole
        cdt = pdl.ConstrainedDelaunay(points, segments, holes=[[0.0, 0.0]])
    return points, segments, cdt


@pytest.mark.parametrize("clone", CLONES.values(), ids=CLONES.keys())
def test_clones_are_the_same_triangulation(clone) -> None:
    points, segments, cdt = crossing_polygon()
    assert cdt.npoints > len(points) and is_unique_cdt(cdt)
    other = clone(cdt)
    assert other is not cdt
    np.testing.assert_array_equal(other.points, cdt.points)
    np.testing.assert_array_equal(other.vertex_of_point, cdt.vertex_of_point)
    np.testing.assert_array_equal(other.points_outside_domain, cdt.points_outside_domain)
    assert triangle_set(other.simplices) == triangle_set(cdt.simplices)
    assert pieces(other) == pieces(cdt)
    assert_valid_cdt(other, points, segments, enclosed=True)
    xi = np.random.default_rng(1).uniform(-4, 4, (300, 2))
    found, again = cdt.find_simplex(xi), other.find_simplex(xi)
    np.testing.assert_array_equal(found >= 0, again >= 0)
    inside = found >= 0  # random queries lie strictly inside: the same triangle in both
    np.testing.assert_array_equal(
        np.sort(cdt.simplices[found[inside]], axis=1),
        np.sort(other.simplices[again[inside]], axis=1),
    )
    # Refining the clone leaves the original alone.
    before = cdt.simplices.copy()
    assert other.refine(20.0, max_area=0.2).areas.sum() == pytest.approx(cdt.areas.sum())
    np.testing.assert_array_equal(cdt.simplices, before)


@pytest.mark.parametrize("clone", CLONES.values(), ids=CLONES.keys())
def test_clones_taken_before_the_arrays_are_read(clone) -> None:
    # Without crossings the core keeps no constraint hierarchy and computes neighbors, regions
    # and pieces only when asked: a clone taken first must still give the same ones.
    square = [[0, 0], [4, 0], [4, 4], [0, 4]]
    hole = [[1, 1], [1, 2], [2, 2], [2, 1]]
    cdt = pdl.triangulate_polygon(square, holes=[hole])
    other = clone(cdt)
    for name in ("neighbors", "is_constrained", "region", "constraint_edges", "constraint_source"):
        if name in ("neighbors", "is_constrained", "region") and clone is CLONES["pickle"]:
            continue  # a pickled clone is rebuilt: its rows may differ
        np.testing.assert_array_equal(getattr(other, name), getattr(cdt, name), err_msg=name)
    assert pieces(other) == pieces(cdt)
    rings = [[0, 1], [1, 2], [2, 3], [3, 0], [4, 5], [5, 6], [6, 7], [7, 4]]
    assert_valid_cdt(other, square + hole, rings)
    assert other.areas.sum() == pytest.approx(15.0)


def test_results_are_read_only() -> None:
    cdt = pdl.ConstrainedDelaunay(*square_with_hole(), holes=[[2, 2]])
    for name in (
        "points",
        "simplices",
        "neighbors",
        "is_constrained",
        "constraint_edges",
        "constraint_source",
        "region",
        "vertex_of_point",
        "points_outside_domain",
    ):
        with pytest.raises(ValueError, match=re.escape("read-only")):
            getattr(cdt, name)[...] = 0
