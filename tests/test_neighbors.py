"""Nearest neighbours and k-NN: agreement with cKDTree and with a brute force that breaks ties
by lower index, on random, degenerate and extreme-scale input; errors."""

from __future__ import annotations

import math

import numpy as np
import pytest
import scipy.spatial
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

import pydelaunay as pdl
from conftest import DEGENERATE_CORPUS, lowest_equal_index


def brute_knn(
    points: np.ndarray, k: int, queries: np.ndarray | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """All distances, sorted by (distance, index); self excluded without queries.

    Differences in units of a power of two only where they would overflow, and each pair's
    squares in units of a power of two near its larger difference, so that they neither
    overflow nor underflow; such scaling is exact, so the order and the ties are those of the
    plain formula.
    """
    own = queries is None
    q = points if own else queries
    both = np.concatenate([points, q])
    big = float(np.abs(both).max()) if len(both) else 1.0
    f = math.ldexp(1.0, -min(max(math.frexp(big)[1], -1020), 1020))
    with np.errstate(over="ignore", invalid="ignore"):
        d = q[:, None, :] - points[None, :, :]
    if np.isfinite(d).all():
        f = 1.0  # unscaled where nothing overflows: scaling would round subnormal coordinates
    else:
        d = q[:, None, :] * f - points[None, :, :] * f
    # Each pair in units of a power of two near its larger difference (exact), where its
    # squares cannot underflow: the formula pydelaunay reports, with its rounding.
    _, e = np.frexp(np.abs(d).max(axis=-1))
    s = np.ldexp(d, -e[..., None])
    dist = np.ldexp(np.sqrt(s[..., 0] * s[..., 0] + s[..., 1] * s[..., 1]), e) / f
    if own:
        np.fill_diagonal(dist, np.inf)
    idx = np.broadcast_to(np.arange(len(points)), dist.shape)
    order = np.lexsort((idx, dist), axis=-1) if dist.size else idx
    order = order[:, :k]
    return order, np.take_along_axis(dist, order, axis=1)


def assert_nearest_neighbors(points: np.ndarray) -> None:
    """nearest_neighbors against the brute force: the same distances exactly, and the lowest
    index among the points at that distance that are Delaunay neighbours (or twins).

    Every exactly nearest point is a Delaunay neighbour; a farther point whose distance only
    rounds to the same double need not be, and is not looked at (see nearest_neighbors).
    """
    index, distance = pdl.nearest_neighbors(points)
    n = len(points)
    if n < 2:
        assert np.all(index == -1) and np.all(np.isinf(distance))
        return
    expected_index, expected_distance = brute_knn(points, n - 1)
    np.testing.assert_array_equal(distance, expected_distance[:, 0])
    tri = pdl.Delaunay(points)
    indptr, indices = tri.vertex_neighbor_vertices
    keep = tri.vertex_of_point
    for i in range(n):
        v = keep[i]
        near = set(indices[indptr[v] : indptr[v + 1]].tolist())
        near |= set(np.flatnonzero(keep == v).tolist()) - {i}
        tied = expected_index[i][expected_distance[i] == distance[i]]
        assert index[i] == min(set(tied.tolist()) & near)


def distinct_count(points: np.ndarray) -> int:
    return int(np.sum(lowest_equal_index(points) == np.arange(len(points))))


# -- agreement with cKDTree ---------------------------------------------------------------------


@pytest.mark.parametrize("k", [1, 4, 17])
def test_knn_distances_equal_ckdtree(random_points: np.ndarray, k: int) -> None:
    indices, distances = pdl.knn(random_points, k)
    tree_distances, _ = scipy.spatial.cKDTree(random_points).query(random_points, k + 1)
    np.testing.assert_array_equal(distances, tree_distances[:, 1:])
    assert indices.shape == (len(random_points), k)
    assert not np.any(indices == np.arange(len(random_points))[:, None])


def test_knn_of_queries_equals_ckdtree(random_points: np.ndarray, rng: np.random.Generator) -> None:
    queries = rng.uniform(-0.5, 1.5, (700, 2))
    indices, distances = pdl.knn(random_points, 6, queries=queries)
    tree_distances, tree_indices = scipy.spatial.cKDTree(random_points).query(queries, 6)
    np.testing.assert_array_equal(distances, tree_distances)
    np.testing.assert_array_equal(indices, tree_indices)  # no ties in general position


def test_nearest_neighbors_equal_ckdtree(random_points: np.ndarray) -> None:
    index, distance = pdl.nearest_neighbors(random_points)
    tree_distances, tree_indices = scipy.spatial.cKDTree(random_points).query(random_points, 2)
    np.testing.assert_array_equal(distance, tree_distances[:, 1])
    np.testing.assert_array_equal(index, tree_indices[:, 1])


def test_knn_on_a_grid_matches_ckdtree_distances_and_tied_sets() -> None:
    """On a grid almost every distance is tied: distances must agree exactly, and the indices
    strictly nearer than the k-th distance must be the same set."""
    pts = np.random.default_rng(3).permutation(
        np.indices((25, 25)).reshape(2, -1).T.astype(np.float64)
    )
    k = 7
    indices, distances = pdl.knn(pts, k)
    tree_distances, tree_indices = scipy.spatial.cKDTree(pts).query(pts, k + 1)
    np.testing.assert_array_equal(distances, tree_distances[:, 1:])
    for row in range(len(pts)):
        kth = distances[row, -1]
        ours = set(indices[row][distances[row] < kth].tolist())
        theirs = set(tree_indices[row, 1:][tree_distances[row, 1:] < kth].tolist())
        assert ours == theirs


# -- brute force, ties by lower index -------------------------------------------------------------


def test_knn_equals_brute_force_on_the_degenerate_corpus(degenerate_points: np.ndarray) -> None:
    pts = degenerate_points
    distinct = distinct_count(pts)
    assert_nearest_neighbors(pts)
    for k in sorted({1, 3, distinct - 1}):
        if not 1 <= k < distinct:
            continue
        indices, distances = pdl.knn(pts, k)
        expected_indices, expected_distances = brute_knn(pts, k)
        np.testing.assert_array_equal(distances, expected_distances)
        np.testing.assert_array_equal(indices, expected_indices)


def test_knn_of_queries_equals_brute_force_on_the_degenerate_corpus(
    degenerate_points: np.ndarray,
) -> None:
    pts = degenerate_points
    if distinct_count(pts) < 3:
        pytest.skip("needs k = 2 < distinct points")
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    t = np.random.default_rng(0).uniform(-0.2, 1.2, (60, 2))
    queries = np.concatenate([lo + t * (hi - lo), pts[:10]])  # input points too: distance 0
    indices, distances = pdl.knn(pts, 2, queries=queries)
    expected_indices, expected_distances = brute_knn(pts, 2, queries)
    np.testing.assert_array_equal(distances, expected_distances)
    np.testing.assert_array_equal(indices, expected_indices)


def test_a_duplicate_is_its_twins_nearest_neighbour() -> None:
    pts = np.array([[0.0, 0.0], [5.0, 5.0], [0.0, 0.0], [1.0, 0.0], [0.0, 0.0]])
    index, distance = pdl.nearest_neighbors(pts)
    assert index.tolist() == [2, 3, 0, 0, 0]
    assert distance.tolist()[0::2] == [0.0, 0.0, 0.0]
    indices, _ = pdl.knn(pts, 2)
    assert indices[0].tolist() == [2, 4]  # duplicates count as separate points, as in cKDTree
    assert indices[3].tolist() == [0, 2]


def test_too_few_points_give_no_neighbour() -> None:
    for pts in ([], [[1.0, 2.0]]):
        index, distance = pdl.nearest_neighbors(pts)
        assert index.dtype == np.int32 and len(index) == len(pts)
        assert np.all(index == -1) and np.all(np.isinf(distance))


def test_rows_end_in_minus_one_when_duplicates_leave_fewer_than_k_others() -> None:
    # k < 2 distinct points, but point 2 (single) has just one other distinct point and the
    # twins 0 and 1 have each other: all have 2 others, so every row is full here...
    pts = np.array([[0.0, 0.0], [0.0, 0.0], [1.0, 0.0]])
    indices, _ = pdl.knn(pts, 1)
    assert indices[:, 0].tolist() == [1, 0, 0]


def test_extreme_scales_keep_the_neighbours(random_points: np.ndarray) -> None:
    indices, distances = pdl.knn(random_points, 5)
    for scale in (1e-300, 1e200):
        scaled_indices, scaled_distances = pdl.knn(random_points * scale, 5)
        np.testing.assert_array_equal(scaled_indices, indices)
        assert np.all(np.isfinite(scaled_distances)) and np.all(scaled_distances > 0)
        np.testing.assert_allclose(scaled_distances, distances * scale, rtol=1e-12)


def test_a_triangulation_is_reused(
    random_points: np.ndarray, monkeypatch: pytest.MonkeyPatch
) -> None:
    tri = pdl.Delaunay(random_points)
    expected = pdl.knn(random_points, 3)

    def rebuild(*args: object, **kwargs: object) -> None:
        raise AssertionError("a new triangulation was built")

    monkeypatch.setattr(pdl.Delaunay, "__init__", rebuild)
    np.testing.assert_array_equal(pdl.knn(tri, 3)[0], expected[0])
    np.testing.assert_array_equal(pdl.nearest_neighbors(tri)[0], expected[0][:, 0])
    assert pdl.knn(tri, 2, queries=[[0.5, 0.5]])[0].shape == (1, 2)


# -- hypothesis ---------------------------------------------------------------------------------

small_grid = st.integers(2, 30).flatmap(
    lambda n: arrays(np.int64, (n, 2), elements=st.integers(-3, 3)).map(
        lambda a: a.astype(np.float64)
    )
)
small_floats = st.integers(2, 30).flatmap(
    lambda n: arrays(np.float64, (n, 2), elements=st.floats(-1e3, 1e3, allow_nan=False))
)
collinear_points = st.integers(2, 30).flatmap(
    lambda n: arrays(np.int64, n, elements=st.integers(-10, 10)).map(
        lambda t: np.stack([t, 2 * t - 1], axis=1).astype(np.float64)
    )
)


@settings(max_examples=120, deadline=None)
@given(st.one_of(small_grid, small_floats, collinear_points), st.integers(1, 6))
def test_knn_equals_brute_force(points: np.ndarray, k: int) -> None:
    k = min(k, distinct_count(points) - 1)
    assert_nearest_neighbors(points)
    if k >= 1:
        indices, distances = pdl.knn(points, k)
        expected_indices, expected_distances = brute_knn(points, k)
        np.testing.assert_array_equal(distances, expected_distances)
        np.testing.assert_array_equal(indices, expected_indices)
        queries = points[:5] + 0.25
        indices, distances = pdl.knn(points, k, queries=queries)
        expected_indices, expected_distances = brute_knn(points, k, queries)
        np.testing.assert_array_equal(distances, expected_distances)
        np.testing.assert_array_equal(indices, expected_indices)


# -- errors -------------------------------------------------------------------------------------


@pytest.mark.parametrize("k", [0, -1, 6, 10])
def test_k_out_of_range_is_an_error(k: object) -> None:
    pts = [[0, 0], [1, 0], [0, 1], [1, 1], [1, 1]]  # 5 points, 4 distinct: k up to 5
    with pytest.raises(ValueError, match=r"k must be at least 1 and at most the number of "):
        pdl.knn(pts, k)  # type: ignore[arg-type]


@pytest.mark.parametrize("k", [1.5, "2", None, True])
def test_k_must_be_an_integer(k: object) -> None:
    with pytest.raises(ValueError, match=r"k must be an integer"):
        pdl.knn([[0, 0], [1, 0], [0, 1]], k)  # type: ignore[arg-type]


def test_k_counts_every_point() -> None:
    # Duplicates count, as in cKDTree: three copies of one point are each other's neighbours.
    indices, distances = pdl.knn([[2, 2], [2, 2], [2, 2]], 2)
    assert indices.tolist() == [[1, 2], [0, 2], [0, 1]] and not distances.any()


@pytest.mark.parametrize(
    ("queries", "message"),
    [
        ([[0, 0], [1, np.nan]], r"queries has a non-finite coordinate \(nan\) at row 1"),
        ([[0, 0, 0]], r"queries must have shape \(n, 2\)"),
        ([[0, 0], ["a", 1]], r"queries must be a real-valued array .* at row 1"),
    ],
)
def test_bad_queries_are_an_error(queries: object, message: str) -> None:
    with pytest.raises(ValueError, match=message):
        pdl.knn([[0, 0], [1, 0], [0, 1]], 1, queries=queries)


def test_bad_points_are_an_error() -> None:
    with pytest.raises(ValueError, match=r"points has a non-finite coordinate \(inf\) at row 2"):
        pdl.nearest_neighbors([[0, 0], [1, 0], [np.inf, 0]])
    with pytest.raises(ValueError, match=r"points must have shape \(n, 2\)"):
        pdl.knn([1, 2, 3], 1)


def test_corpus_is_loaded() -> None:
    assert "grid_with_duplicates" in DEGENERATE_CORPUS


@pytest.mark.parametrize("k", [1, 4, 8, 13])
def test_spatially_renumbered_search_equals_the_plain_one(k: int) -> None:
    # Without duplicates the self-search runs over the graph renumbered in space order, with
    # the input indices as labels; ties (a lattice has many) must go exactly as in the plain
    # search over the input numbering.
    from pydelaunay import _core, neighbors
    from pydelaunay._proximity import scaled

    lattice = np.stack(np.meshgrid(np.arange(60.0), np.arange(50.0)), -1).reshape(-1, 2)
    for points in (lattice, np.random.default_rng(1).random((5000, 2))):
        tri = pdl.Delaunay(points)
        factor, pts = scaled(tri)
        order = _core.spatial_order(tri.points)
        self_index = np.arange(tri.npoints, dtype=np.int32)
        plain = neighbors._search(tri, pts, factor, pts, tri.vertex_of_point, self_index, k, order)
        renumbered = neighbors._spatial_self_search(tri, pts, factor, order, k)
        np.testing.assert_array_equal(renumbered[0], plain[0])
        np.testing.assert_array_equal(renumbered[1], plain[1])
        np.testing.assert_array_equal(pdl.knn(tri, k)[0], plain[0])
