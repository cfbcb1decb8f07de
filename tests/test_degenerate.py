"""Degenerate input has a defined result: collinear, single-point and empty sets, exact grids,
cocircular points, slivers, and coordinates offset by 1e15 or scaled by 1e-300 or 1e200."""

from __future__ import annotations

import numpy as np
import pytest

import pydelaunay as pdl
from conftest import (
    CLONES,
    assert_nearest,
    assert_valid_delaunay,
    edge_set,
    grid,
    is_unique_delaunay,
    lattice_circle,
    triangle_set,
)

# -- dimension 1: collinear ---------------------------------------------------------------------

LINES = {
    "horizontal": lambda t: np.stack([t, np.full_like(t, 7.0)], axis=1),
    "vertical": lambda t: np.stack([np.full_like(t, -3.0), t], axis=1),
    "diagonal": lambda t: np.stack([t, t], axis=1),
    "antidiagonal": lambda t: np.stack([t, -2 * t + 1], axis=1),  # exact for t integer
}


@pytest.fixture(params=sorted(LINES), ids=str)
def line_points(request: pytest.FixtureRequest, rng: np.random.Generator) -> np.ndarray:
    """Collinear points in random order, with duplicates; position along the line is t."""
    t = rng.permutation(np.arange(-20.0, 21.0))
    t = np.concatenate([t, t[:7]])
    return LINES[request.param](t)


def along_line_order(points: np.ndarray) -> np.ndarray:
    """Distinct points' indices (lowest of each group) sorted along the line."""
    _, first = np.unique(points, axis=0, return_index=True)
    key = points[first, 0] if np.ptp(points[:, 0]) > 0 else points[first, 1]
    return first[np.argsort(key, kind="stable")]


def test_collinear_is_one_dimensional(line_points: np.ndarray) -> None:
    tri = pdl.Delaunay(line_points)
    assert tri.dimension == 1
    assert tri.simplices.shape == (0, 3) and tri.simplices.dtype == np.int32
    assert tri.neighbors.shape == (0, 3) and tri.neighbors.dtype == np.int32
    assert tri.circumcenters.shape == (0, 2)
    np.testing.assert_array_equal(tri.vertex_to_simplex, -1)
    assert_valid_delaunay(tri)


def test_collinear_edges_chain_along_the_line(line_points: np.ndarray) -> None:
    tri = pdl.Delaunay(line_points)
    chain = along_line_order(line_points)
    assert len(chain) == 41
    assert tri.edges.shape == (40, 2) and np.all(tri.edges[:, 0] < tri.edges[:, 1])
    assert edge_set(tri.edges) == edge_set(np.stack([chain[:-1], chain[1:]], axis=1))
    np.testing.assert_array_equal(tri.convex_hull, tri.edges)
    loop = tri.hull_vertices
    assert set(loop.tolist()) == set(chain.tolist())
    assert np.array_equal(loop, chain) or np.array_equal(loop, chain[::-1])
    indptr, indices = tri.vertex_neighbor_vertices
    for prev, k, nxt in zip(chain[:-2], chain[1:-1], chain[2:]):
        np.testing.assert_array_equal(indices[indptr[k] : indptr[k + 1]], sorted([prev, nxt]))


def test_collinear_dimension_is_decided_exactly() -> None:
    line = [[0.0, 0.0], [1.0, 1.0], [0.5, 0.5], [0.1, 0.1], [1e-30, 1e-30]]
    assert pdl.Delaunay(line).dimension == 1
    off = [0.1, np.nextafter(0.1, 1.0)]  # one ulp above the line y = x
    tri = pdl.Delaunay([*line, off])
    assert tri.dimension == 2
    assert_valid_delaunay(tri)
    assert all(5 in t for t in triangle_set(tri.simplices))


# -- dimension 0 and -1 -------------------------------------------------------------------------


def test_one_distinct_point_is_zero_dimensional() -> None:
    tri = pdl.Delaunay([[2.0, -1.0]] * 4)
    assert tri.dimension == 0 and tri.npoints == 4
    np.testing.assert_array_equal(tri.vertex_of_point, [0, 0, 0, 0])
    np.testing.assert_array_equal(tri.vertices, [0])
    np.testing.assert_array_equal(tri.hull_vertices, [0])
    assert tri.edges.shape == (0, 2) and tri.convex_hull.shape == (0, 2)
    indptr, indices = tri.vertex_neighbor_vertices
    np.testing.assert_array_equal(indptr, np.zeros(5))
    assert indices.shape == (0,)
    assert_valid_delaunay(tri)


EMPTY_SHAPES = {
    "points": ((0, 2), np.float64),
    "simplices": ((0, 3), np.int32),
    "neighbors": ((0, 3), np.int32),
    "edges": ((0, 2), np.int32),
    "convex_hull": ((0, 2), np.int32),
    "hull_vertices": ((0,), np.int32),
    "vertex_of_point": ((0,), np.int32),
    "vertices": ((0,), np.int32),
    "vertex_to_simplex": ((0,), np.int32),
    "circumcenters": ((0, 2), np.float64),
}


@pytest.mark.parametrize("empty", [[], np.empty((0, 2)), np.empty((0, 2), dtype=np.int64)])
def test_empty_input(empty: object) -> None:
    tri = pdl.Delaunay(empty)
    assert tri.dimension == -1 and tri.npoints == 0 and tri.nsimplex == 0
    for name, (shape, dtype) in EMPTY_SHAPES.items():
        array = getattr(tri, name)
        assert array.shape == shape and array.dtype == dtype, name
    indptr, indices = tri.vertex_neighbor_vertices
    np.testing.assert_array_equal(indptr, [0])
    assert indices.shape == (0,) and indices.dtype == np.int32
    np.testing.assert_array_equal(tri.find_simplex([[0.0, 0.0], [1.0, 2.0]]), [-1, -1])
    np.testing.assert_array_equal(tri.nearest_vertex([[0.0, 0.0], [1.0, 2.0]]), [-1, -1])
    assert_valid_delaunay(tri)


LOW_DIMENSIONAL = {
    "dimension 0": [[1.0, 1.0], [1.0, 1.0]],
    "dimension 1": [[0.0, 0.0], [4.0, 2.0], [2.0, 1.0], [-2.0, -1.0]],
}


@pytest.mark.parametrize("points", LOW_DIMENSIONAL.values(), ids=LOW_DIMENSIONAL.keys())
def test_find_simplex_is_outside_below_dimension_2(points: list[list[float]]) -> None:
    tri = pdl.Delaunay(points)
    on_points = np.asarray(points)
    midpoints = (on_points[:-1] + on_points[1:]) / 2
    np.testing.assert_array_equal(tri.find_simplex(on_points), -1)
    np.testing.assert_array_equal(tri.find_simplex(midpoints), -1)


@pytest.mark.parametrize("n_queries", [5, 500], ids=["few", "many"])
@pytest.mark.parametrize("points", LOW_DIMENSIONAL.values(), ids=LOW_DIMENSIONAL.keys())
def test_nearest_vertex_below_dimension_2(
    points: list[list[float]], n_queries: int, rng: np.random.Generator
) -> None:
    tri = pdl.Delaunay(points)
    xi = rng.uniform(-5, 5, (n_queries, 2))
    assert_nearest(tri, xi, tri.nearest_vertex(xi))


@pytest.mark.parametrize("clone", CLONES.values(), ids=CLONES.keys())
def test_collinear_queries_on_copies_and_after_insert(
    line_points: np.ndarray, rng: np.random.Generator, clone
) -> None:
    tri = pdl.Delaunay(line_points[:30])
    twin = clone(tri)
    twin.insert(line_points[30:])
    xi = rng.uniform(-30, 30, (200, 2))
    for t in (tri, twin):
        assert t.dimension == 1
        assert_nearest(t, xi, t.nearest_vertex(xi))
        np.testing.assert_array_equal(t.nearest_vertex(t.points), t.vertex_of_point)
    assert tri.npoints == 30 and twin.npoints == len(line_points)


# -- exact grids: many cocircular points --------------------------------------------------------

# (scale, offset) maps that are exact in floating point on integers below 2^20, so every
# predicate's sign, and with it the grid's cocircularities, survives them.
EXACT_MAPS = {
    "identity": (1.0, 0.0),
    "offset_1e15": (1.0, 1e15),
    "offset_2^52": (1.0, 2.0**52 - 64),
    "scale_2^-1000": (2.0**-1000, 0.0),
    "scale_2^600": (2.0**600, 0.0),
    "mirror_and_offset": (-1.0, -3e14),
}


@pytest.mark.parametrize("scale, offset", EXACT_MAPS.values(), ids=EXACT_MAPS.keys())
def test_grid_is_triangulated_cell_by_cell(scale: float, offset: float) -> None:
    g = grid(30)
    tri = pdl.Delaunay(g * scale + offset)
    assert_valid_delaunay(tri)
    assert tri.nsimplex == 2 * 900 - 2 - 116 and len(tri.hull_vertices) == 116
    # Each triangle is half of one unit cell, on the untransformed grid.
    t = g[tri.simplices]
    np.testing.assert_array_equal(np.ptp(t, axis=1), 1.0)
    d1, d2 = t[:, 1] - t[:, 0], t[:, 2] - t[:, 0]
    np.testing.assert_array_equal(d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0], 1.0)
    lengths = (np.diff(g[tri.edges], axis=1) ** 2).sum(axis=2).ravel()
    assert np.count_nonzero(lengths == 1) == 2 * 30 * 29
    assert np.count_nonzero(lengths == 2) == 29 * 29


@pytest.mark.parametrize("scale, offset", EXACT_MAPS.values(), ids=EXACT_MAPS.keys())
def test_exact_maps_keep_general_position_triangulation(
    rng: np.random.Generator, scale: float, offset: float
) -> None:
    # Integer points below 2^20: every map above is exact on them.
    pts = rng.integers(0, 2**20, (400, 2)).astype(np.float64)
    reference = pdl.Delaunay(pts)
    assert is_unique_delaunay(reference)
    mapped = pdl.Delaunay(pts * scale + offset)
    assert_valid_delaunay(mapped)
    assert triangle_set(mapped.simplices) == triangle_set(reference.simplices)


# Insertion decides its tests with one error bound per point set (a semi-static filter) inside
# these extents, and with Epick's per-test filter outside them: the edges of both ranges.
FILTER_RANGES = {
    "in_circle_low": 2.0**-240,  # 5.7e-73: both bounds in force
    "orientation_only_low": 2.0**-248,  # 2.2e-75
    "orientation_low": 2.0**-480,  # 3.2e-145
    "unbound_low": 2.0**-490,  # 3.1e-148
    "in_circle_high": 2.0**245,  # 5.7e73; the grid's extent is about 30 times the scale
    "orientation_only_high": 2.0**250,
    "orientation_high": 2.0**500,  # 3.3e150
    "unbound_high": 2.0**505,
}


@pytest.mark.parametrize("scale", FILTER_RANGES.values(), ids=FILTER_RANGES.keys())
def test_nearly_cocircular_points_at_the_filter_ranges(
    rng: np.random.Generator, scale: float
) -> None:
    # Rounded points of a circle, and a grid whose points are moved by 0 to 8 units of 2^-48
    # (the last bits of 30) up to 2^-20: in-circle tests from exactly cocircular through within
    # rounding error to beyond the set's error bound. Scaling by a power of two is exact, so the
    # triangulation must not change.
    t = rng.uniform(0, 2 * np.pi, 200)
    g = grid(30)
    g += rng.integers(-8, 9, g.shape) * 2.0 ** -rng.integers(20, 49, g.shape).astype(np.float64)
    for points in (np.stack([np.cos(t), np.sin(t)], axis=1), g):
        reference = pdl.Delaunay(points)
        assert_valid_delaunay(reference)
        scaled = pdl.Delaunay(points * scale)
        assert_valid_delaunay(scaled)
        np.testing.assert_array_equal(scaled.simplices, reference.simplices)


@pytest.mark.parametrize("small_first", [True, False], ids=["small_first", "large_first"])
def test_the_error_bound_covers_every_insertion(
    rng: np.random.Generator, small_first: bool
) -> None:
    # Nearly cocircular sets 2^20 apart in size, inserted one after the other: the second
    # insertion's tests need the error bound of everything inserted so far, not that of the
    # first batch nor of the second alone.
    t = rng.uniform(0, 2 * np.pi, 200)
    circle = np.stack([np.cos(t), np.sin(t)], axis=1)
    first, second = circle * 2.0**-10, circle * 2.0**10
    if not small_first:
        first, second = second, first
    tri = pdl.Delaunay(first)
    tri.insert(second)
    assert_valid_delaunay(tri)
    fresh = pdl.Delaunay(np.concatenate([first, second]))
    assert triangle_set(tri.simplices) == triangle_set(fresh.simplices)


def test_exact_cocircular_points() -> None:
    circle = lattice_circle()
    tri = pdl.Delaunay(circle)
    assert len(tri.hull_vertices) == len(circle) == 48
    assert tri.nsimplex == 46
    assert_valid_delaunay(tri)
    with_center = pdl.Delaunay(np.concatenate([circle, [[0.0, 0.0]]]))
    assert with_center.nsimplex == 48
    assert np.all((with_center.simplices == 48).any(axis=1)), "every triangle has the centre"


def test_near_collinear_convex_chain() -> None:
    x = np.arange(-25.0, 26.0)
    tri = pdl.Delaunay(np.stack([x, 1e-12 * x**2], axis=1))
    assert tri.dimension == 2
    assert len(tri.hull_vertices) == 51 and tri.nsimplex == 49
    assert_valid_delaunay(tri)


# -- huge offsets and extreme scales ------------------------------------------------------------


def rows_by_triangle(simplices: np.ndarray) -> dict[tuple[int, ...], int]:
    return {t: r for r, t in enumerate(map(tuple, np.sort(simplices, axis=1).tolist()))}


# Subnormal coordinates carry fewer significant bits, hence the looser tolerance.
SCALES = {"1e-300": (1e-300, 1e-9), "1e200": (1e200, 1e-9), "subnormal": (1e-310, 1e-6)}


@pytest.mark.parametrize("scale, rtol", SCALES.values(), ids=SCALES.keys())
def test_circumcenters_scale_with_the_points(
    rng: np.random.Generator, scale: float, rtol: float
) -> None:
    pts = rng.random((400, 2))
    reference, scaled = pdl.Delaunay(pts), pdl.Delaunay(pts * scale)
    assert_valid_delaunay(scaled)
    assert np.all(np.isfinite(scaled.circumcenters))
    # Compare the triangles the two triangulations share (scaling rounds the points).
    ref_rows, rows = rows_by_triangle(reference.simplices), rows_by_triangle(scaled.simplices)
    common = sorted(ref_rows.keys() & rows.keys())
    assert len(common) > 0.9 * reference.nsimplex
    expected = reference.circumcenters[[ref_rows[t] for t in common]]
    got = scaled.circumcenters[[rows[t] for t in common]] / scale
    radius = np.linalg.norm(pts[[t[0] for t in common]] - expected, axis=1)
    assert np.all(np.abs(got - expected).max(axis=1) <= rtol * radius)


def test_circumcenters_near_the_largest_double() -> None:
    # Coordinate differences overflow here, yet every circumcentre is a side's midpoint: a
    # representable double.
    s = 1.5e308
    tri = pdl.Delaunay([[s, s], [-s, s], [-s, -s], [s, -s], [0.0, 0.0]])
    assert tri.nsimplex == 4 and np.all((tri.simplices == 4).any(axis=1))
    got = sorted(map(tuple, tri.circumcenters.tolist()))
    np.testing.assert_allclose(got, sorted([(s, 0.0), (0.0, s), (-s, 0.0), (0.0, -s)]), rtol=1e-12)


@pytest.mark.parametrize("offset", [1e15, -1e15, 2.0**52], ids=["1e15", "-1e15", "2^52"])
def test_huge_offsets(rng: np.random.Generator, offset: float) -> None:
    # Near 1e15 doubles are 1/8 apart: these points sit on a fine grid with many duplicates,
    # collinear and cocircular subsets, where float predicates give wrong answers.
    pts = rng.random((500, 2)) * np.array([50.0, 3.0]) + offset
    tri = pdl.Delaunay(pts)
    assert_valid_delaunay(tri)
    assert len(tri.vertices) < 500
