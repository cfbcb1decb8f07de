"""The largest empty circle against a brute force over every candidate centre: circumcentres of
all point triples, crossings of all bisectors with the boundary edges, and the boundary's
corners, kept when inside the domain; in the hull and in non-convex polygons with holes."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

import pydelaunay as pdl
from conftest import lowest_equal_index

# A non-convex polygon (a C shape) with a square hole in its lower arm.
C_SHAPE = np.array([[0, 0], [10, 0], [10, 3], [3, 3], [3, 7], [10, 7], [10, 10], [0, 10]], float)
C_HOLE = np.array([[5, 1], [7, 1], [7, 2], [5, 2]], float)


def nearest_distance(points: np.ndarray, xy: np.ndarray) -> np.ndarray:
    d = xy[:, None, :] - points[None, :, :]
    return np.hypot(d[..., 0], d[..., 1]).min(axis=1)


def circumcentres(points: np.ndarray) -> np.ndarray:
    out = []
    for a, b, c in itertools.combinations(points, 3):
        bx, by, cx, cy = *(b - a), *(c - a)
        det = 2 * (bx * cy - by * cx)
        if det != 0:
            nb, nc = bx * bx + by * by, cx * cx + cy * cy
            out.append(a + np.array([(cy * nb - by * nc) / det, (bx * nc - cx * nb) / det]))
    return np.array(out).reshape(-1, 2)


def bisector_crossings(
    points: np.ndarray, segments: list[tuple[np.ndarray, np.ndarray]]
) -> np.ndarray:
    out = []
    for p, q in itertools.combinations(points, 2):
        for a, b in segments:
            d = b - a
            # |a + t d - p|^2 = |a + t d - q|^2 is linear in t.
            den = 2 * d @ (q - p)
            if den != 0:
                t = ((q @ q - p @ p) - 2 * a @ (q - p)) / den
                if 0 <= t <= 1:
                    out.append(a + t * d)
    return np.array(out).reshape(-1, 2)


def brute_radius(points: np.ndarray, domain: shapely.Geometry, corners: np.ndarray) -> float:
    distinct = points[lowest_equal_index(points) == np.arange(len(points))]
    polygons = getattr(domain, "geoms", [domain])
    rings = [r for g in polygons if hasattr(g, "exterior") for r in (g.exterior, *g.interiors)]
    segments = []
    for ring in rings:
        c = np.asarray(ring.coords)
        segments += list(zip(c[:-1], c[1:]))
    candidates = np.concatenate(
        [circumcentres(distinct), bisector_crossings(distinct, segments), corners]
    )
    eps = 1e-9 * max(1.0, float(np.abs(corners).max()))
    inside = shapely.dwithin(domain, shapely.points(candidates), eps)
    return float(nearest_distance(points, candidates[inside]).max())


def assert_circle(
    points: np.ndarray, circle: pdl.LargestEmptyCircle, domain: shapely.Geometry
) -> None:
    """Empty, centred in the domain, with the right sites."""
    d = np.hypot(*(points - circle.center).T)
    assert d.min() == pytest.approx(circle.radius, rel=1e-9, abs=1e-12)
    on = np.flatnonzero(np.abs(d - circle.radius) <= 1e-9 * max(circle.radius, 1e-300))
    assert circle.sites.tolist() == on.tolist()
    eps = 1e-9 * max(1.0, float(np.abs(points).max()))
    assert shapely.dwithin(domain, shapely.Point(circle.center), eps)


def hull_of(points: np.ndarray) -> shapely.Geometry:
    return shapely.MultiPoint(points).convex_hull


# -- in the convex hull -------------------------------------------------------------------------


def test_hull_equals_brute_force(rng: np.random.Generator) -> None:
    for _ in range(5):
        pts = rng.random((20, 2))
        circle = pdl.largest_empty_circle(pts)
        hull = hull_of(pts)
        assert_circle(pts, circle, hull)
        assert circle.radius == pytest.approx(brute_radius(pts, hull, pts), rel=1e-9)


def test_a_grid_gives_a_cell_centre() -> None:
    pts = np.indices((3, 4)).reshape(2, -1).T.astype(np.float64)
    circle = pdl.largest_empty_circle(pts)
    assert circle.radius == pytest.approx(np.sqrt(0.5), rel=1e-15)
    assert len(circle.sites) == 4
    assert circle.radius == pytest.approx(brute_radius(pts, hull_of(pts), pts), rel=1e-12)


def test_collinear_points_give_the_widest_gap() -> None:
    t = np.array([0.0, 1.0, 5.0, 6.0, 6.5])
    pts = np.stack([t, 2 * t + 1], axis=1)
    circle = pdl.largest_empty_circle(pts)
    np.testing.assert_allclose(circle.center, [3.0, 7.0])
    assert circle.radius == pytest.approx(2 * np.sqrt(5))
    assert circle.sites.tolist() == [1, 2]


def test_one_distinct_point_gives_radius_zero() -> None:
    circle = pdl.largest_empty_circle([[2.0, 3.0], [2.0, 3.0]])
    assert circle.radius == 0.0 and circle.center.tolist() == [2.0, 3.0]
    assert circle.sites.tolist() == [0, 1]


def test_duplicates_are_all_sites() -> None:
    pts = np.array([[0, 0], [2, 0], [2, 2], [0, 2], [2, 2]], float)
    circle = pdl.largest_empty_circle(pts)
    assert circle.center.tolist() == [1.0, 1.0]
    assert circle.sites.tolist() == [0, 1, 2, 3, 4]


def test_a_boundary_crossing_can_win() -> None:
    """A wide flat hull: the best centre is where a Voronoi edge meets the long hull edge."""
    pts = np.array([[0, 0], [10, 0], [5, 1], [2, 0.2], [8, 0.2]], float)
    circle = pdl.largest_empty_circle(pts)
    hull = hull_of(pts)
    assert_circle(pts, circle, hull)
    assert circle.radius == pytest.approx(brute_radius(pts, hull, pts), rel=1e-9)


def test_a_triangulation_is_reused(
    rng: np.random.Generator, monkeypatch: pytest.MonkeyPatch
) -> None:
    pts = rng.random((200, 2))
    tri = pdl.Delaunay(pts)
    expected = pdl.largest_empty_circle(pts)

    def rebuild(*args: object, **kwargs: object) -> None:
        raise AssertionError("a new triangulation was built")

    monkeypatch.setattr(pdl.Delaunay, "__init__", rebuild)
    circle = pdl.largest_empty_circle(tri)
    assert circle.radius == expected.radius
    assert circle.center.tolist() == expected.center.tolist()
    assert circle.sites.tolist() == expected.sites.tolist()


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), first=st.integers(3, 200))
def test_the_answer_does_not_depend_on_how_the_triangulation_was_built(
    seed: int, first: int
) -> None:
    # Inserted after the first points, the triangles list other corners first than a fresh
    # triangulation's: circumcircles computed from the first corner differed in the last bits
    # (and the circle's radius with them, in about 4% of these sets).
    points = np.random.default_rng(seed).random((300, 2))
    grown = pdl.Delaunay(points[:first])
    grown.insert(points[first:])
    fresh = pdl.Delaunay(points)
    assert pdl.largest_empty_circle(grown).radius == pdl.largest_empty_circle(fresh).radius
    by_corners = {tuple(sorted(t)): tuple(c) for t, c in zip(fresh.simplices, fresh.circumcenters)}
    assert {
        tuple(sorted(t)): tuple(c) for t, c in zip(grown.simplices, grown.circumcenters)
    } == by_corners


def test_extreme_scales(rng: np.random.Generator) -> None:
    pts = rng.random((100, 2))
    base = pdl.largest_empty_circle(pts)
    for scale in (1e-300, 1e200):
        circle = pdl.largest_empty_circle(pts * scale)
        assert circle.radius == pytest.approx(base.radius * scale, rel=1e-9)
        assert circle.sites.tolist() == base.sites.tolist()


def test_the_degenerate_corpus(degenerate_points: np.ndarray) -> None:
    pts = degenerate_points
    if len(pts) == 0:
        with pytest.raises(ValueError, match="at least one point"):
            pdl.largest_empty_circle(pts)
        return
    found = pdl.largest_empty_circle(pts)
    # GEOS overflows near 1e200: check in units of a power of two, an exact change of scale.
    f = math.ldexp(1.0, -math.frexp(float(np.abs(pts).max()))[1])
    pts = pts * f
    circle = pdl.LargestEmptyCircle(found.center * f, found.radius * f, found.sites)
    hull = hull_of(pts)
    assert_circle(pts, circle, hull)
    if len(pts) <= 60 and hull.geom_type == "Polygon":
        # Centres are rounded to the coordinates' resolution (1/8 near 1e15).
        resolution = 4 * float(np.spacing(np.abs(pts).max()))
        expected = brute_radius(pts, hull, pts)
        assert circle.radius == pytest.approx(expected, rel=1e-9, abs=resolution)


# -- within a polygon ---------------------------------------------------------------------------


def test_within_a_polygon_with_a_hole_equals_brute_force(rng: np.random.Generator) -> None:
    domain = shapely.Polygon(C_SHAPE, [C_HOLE])
    for _ in range(4):
        pts = rng.uniform(-1, 11, (15, 2))
        circle = pdl.largest_empty_circle(pts, within=[C_SHAPE, C_HOLE])
        assert_circle(pts, circle, domain)
        corners = np.concatenate([C_SHAPE, C_HOLE])
        assert circle.radius == pytest.approx(brute_radius(pts, domain, corners), rel=1e-9)
        same = pdl.largest_empty_circle(pts, within=domain)
        assert same.radius == circle.radius


def test_within_a_multipolygon(rng: np.random.Generator) -> None:
    square = shapely.Polygon([[20, 0], [24, 0], [24, 4], [20, 4]])
    domain = shapely.MultiPolygon([shapely.Polygon(C_SHAPE, [C_HOLE]), square])
    pts = rng.uniform(0, 10, (20, 2))
    circle = pdl.largest_empty_circle(pts, within=domain)
    assert_circle(pts, circle, domain)
    corners = np.concatenate([C_SHAPE, C_HOLE, np.asarray(square.exterior.coords)])
    assert circle.radius == pytest.approx(brute_radius(pts, domain, corners), rel=1e-9)
    assert circle.center[0] == 24.0  # a corner of the far square


def test_a_single_ring_and_points_outside() -> None:
    pts = np.array([[0, 0], [1, 0]], float)
    ring = [[5, 5], [6, 5], [6, 6], [5, 6], [5, 5]]  # closed ring
    circle = pdl.largest_empty_circle(pts, within=ring)
    assert circle.center.tolist() == [6.0, 6.0]
    assert circle.sites.tolist() == [1]


# -- hypothesis ---------------------------------------------------------------------------------

grid_points = st.integers(1, 12).flatmap(
    lambda n: arrays(np.int64, (n, 2), elements=st.integers(-3, 3)).map(
        lambda a: a.astype(np.float64)
    )
)
float_points = st.integers(1, 12).flatmap(
    lambda n: arrays(np.float64, (n, 2), elements=st.floats(-10, 10, allow_nan=False)).map(
        lambda a: np.round(a, 3)
    )
)


@settings(max_examples=60, deadline=None)
@given(st.one_of(grid_points, float_points), st.booleans())
def test_equals_brute_force(points: np.ndarray, in_polygon: bool) -> None:
    if in_polygon:
        domain = shapely.Polygon(C_SHAPE - 5, [C_HOLE - 5])
        circle = pdl.largest_empty_circle(points, within=domain)
        corners = np.concatenate([C_SHAPE, C_HOLE]) - 5
    else:
        domain = hull_of(points)
        circle = pdl.largest_empty_circle(points)
        corners = points
    assert_circle(points, circle, domain)
    if in_polygon or domain.geom_type == "Polygon":
        expected = brute_radius(points, domain, corners)
    elif domain.geom_type == "LineString":  # collinear: the hull is a segment
        expected = brute_radius(points, domain, corners)
        ends = np.asarray(domain.coords)
        crossings = bisector_crossings(np.unique(points, axis=0), [(ends[0], ends[1])])
        expected = max(expected, float(nearest_distance(points, crossings).max(initial=0.0)))
    else:  # one distinct point
        expected = 0.0
    assert circle.radius == pytest.approx(expected, rel=1e-9, abs=1e-12)


# -- errors -------------------------------------------------------------------------------------


def test_no_points_is_an_error() -> None:
    with pytest.raises(ValueError, match=r"points must have at least one point"):
        pdl.largest_empty_circle(np.empty((0, 2)))


def test_bad_points_are_an_error() -> None:
    with pytest.raises(ValueError, match=r"points has a non-finite coordinate \(nan\) at row 1"):
        pdl.largest_empty_circle([[0, 0], [np.nan, 0]])


def test_a_self_intersecting_polygon_is_an_error() -> None:
    bowtie = [[0, 0], [2, 2], [2, 0], [0, 2]]
    with pytest.raises(ValueError, match=r"within must not intersect itself: segments \d+ and \d+"):
        pdl.largest_empty_circle([[1, 1]], within=bowtie)


def test_a_hole_crossing_the_exterior_is_an_error() -> None:
    hole = [[8, -1], [12, -1], [12, 1], [8, 1]]
    with pytest.raises(ValueError, match=r"within must not intersect itself"):
        pdl.largest_empty_circle([[1, 1]], within=[C_SHAPE, hole])


@pytest.mark.parametrize(
    ("within", "message"),
    [
        ([[0, 0], [1, 1]], r"within is not a valid polygon: exterior must have at least 3"),
        (
            [[0, 0], [1, np.inf], [2, 0]],
            r"within is not a valid polygon: exterior has a non-finite",
        ),
        ([C_SHAPE, [[0, 0], [1, 0]]], r"within is not a valid polygon: holes\[0\] must have"),
        ("square", r"within is not a valid polygon"),
    ],
)
def test_a_bad_polygon_is_an_error(within: object, message: str) -> None:
    with pytest.raises(ValueError, match=message):
        pdl.largest_empty_circle([[1, 1], [2, 2]], within=within)
