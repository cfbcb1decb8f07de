"""Property tests with hypothesis: any finite point set (floats, integer grids with their
duplicates, collinear and cocircular subsets, extreme scales) gives a valid Delaunay
triangulation, however it is split into insert() batches, and queries on it are right."""

from __future__ import annotations

import pickle

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

import pydelaunay as pdl
from conftest import (
    assert_globally_delaunay,
    assert_located,
    assert_nearest,
    assert_same_triangulation,
    assert_valid_delaunay,
    edge_set,
    is_unique_delaunay,
    triangle_set,
)

sizes = st.integers(0, 40)
finite = st.floats(-1e6, 1e6, allow_nan=False, allow_infinity=False)

float_points = sizes.flatmap(lambda n: arrays(np.float64, (n, 2), elements=finite))
grid_points = sizes.flatmap(
    lambda n: arrays(np.int64, (n, 2), elements=st.integers(-4, 4)).map(
        lambda a: a.astype(np.float64)
    )
)


@st.composite
def repeated_points(draw: st.DrawFn) -> np.ndarray:
    """A few distinct points, each repeated many times in any order."""
    pool = draw(arrays(np.float64, (draw(st.integers(1, 8)), 2), elements=finite))
    picks = draw(arrays(np.int64, draw(sizes), elements=st.integers(0, len(pool) - 1)))
    return pool[picks]


@st.composite
def rescaled_grid_points(draw: st.DrawFn) -> np.ndarray:
    """Grid points under an exact map: a power-of-two scale and an integer offset."""
    points = draw(grid_points)
    scale = 2.0 ** draw(st.integers(-1000, 1000))
    offset = draw(st.sampled_from([0.0, 1e15, -(2.0**52)]))
    return points * scale + offset


any_points = st.one_of(float_points, grid_points, repeated_points(), rescaled_grid_points())


@settings(max_examples=400, deadline=None)
@given(any_points)
def test_any_points_give_a_valid_delaunay_triangulation(points: np.ndarray) -> None:
    tri = pdl.Delaunay(points)
    assert tri.npoints == len(points)
    assert_valid_delaunay(tri)
    assert_globally_delaunay(tri)


@st.composite
def points_and_splits(draw: st.DrawFn) -> tuple[np.ndarray, list[int]]:
    points = draw(any_points)
    cuts = draw(st.lists(st.integers(0, len(points)), max_size=4))
    return points, sorted(cuts)


@settings(max_examples=200, deadline=None)
@given(points_and_splits())
def test_insert_in_batches_equals_one_go(case: tuple[np.ndarray, list[int]]) -> None:
    points, cuts = case
    batches = np.split(points, cuts)
    tri = pdl.Delaunay(batches[0])
    for batch in batches[1:]:
        tri.insert(batch)
    assert_valid_delaunay(tri)
    fresh = pdl.Delaunay(points)
    # The point set determines these even where the triangulation is not unique.
    assert tri.dimension == fresh.dimension
    np.testing.assert_array_equal(tri.vertex_of_point, fresh.vertex_of_point)
    np.testing.assert_array_equal(tri.hull_vertices, fresh.hull_vertices)
    assert tri.nsimplex == fresh.nsimplex and len(tri.edges) == len(fresh.edges)
    if tri.dimension < 2 or is_unique_delaunay(fresh):
        assert triangle_set(tri.simplices) == triangle_set(fresh.simplices)
        assert edge_set(tri.edges) == edge_set(fresh.edges)
    assert_same_triangulation(pickle.loads(pickle.dumps(tri)), tri)


@settings(max_examples=200, deadline=None)
@given(any_points, st.data())
def test_queries_are_right(points: np.ndarray, data: st.DataObject) -> None:
    tri = pdl.Delaunay(points)
    # Queries near the data: its own points, midpoints of pairs of them, and arbitrary floats.
    n = len(points)
    picks = data.draw(arrays(np.int64, 8 if n else 0, elements=st.integers(0, max(n - 1, 0))))
    own = points[picks]
    midpoints = (own + own[::-1]) / 2
    arbitrary = data.draw(arrays(np.float64, (8, 2), elements=finite))
    xi = np.concatenate([own, midpoints, arbitrary])

    found = tri.find_simplex(xi)
    if tri.dimension == 2:
        assert_located(tri, xi, found)
        assert np.all(found[: len(own)] >= 0), "a vertex was reported outside"
    else:
        np.testing.assert_array_equal(found, -1)

    nearest = tri.nearest_vertex(xi)
    if tri.npoints:
        assert_nearest(tri, xi, nearest)
        np.testing.assert_array_equal(nearest[: len(own)], tri.vertex_of_point[picks])
    else:
        np.testing.assert_array_equal(nearest, -1)
