"""Delaunay: agreement with scipy.spatial, Triangle and brute force on general-position input;
the degenerate corpus; duplicates; insert; pickling, copying and threads."""

from __future__ import annotations

import pickle
from concurrent.futures import ThreadPoolExecutor
from types import SimpleNamespace

import numpy as np
import pytest
import scipy.sparse.csgraph
import scipy.spatial
import triangle

import pydelaunay as pdl
from conftest import (
    CLONES,
    assert_globally_delaunay,
    assert_located,
    assert_nearest,
    assert_same_triangulation,
    assert_valid_delaunay,
    edge_set,
    grid,
    triangle_set,
)


@pytest.fixture
def tri(random_points: np.ndarray) -> pdl.Delaunay:
    return pdl.Delaunay(random_points)


@pytest.fixture
def queries(rng: np.random.Generator) -> np.ndarray:
    """Query points inside and outside the unit square."""
    return rng.uniform(-0.2, 1.2, (3000, 2))


def sorted_rows(simplices: np.ndarray, rows: np.ndarray) -> np.ndarray:
    """The sorted vertex triple of each selected row, (-1, -1, -1) where the row is -1."""
    triples = np.sort(simplices[rows], axis=1)
    triples[rows < 0] = -1
    return triples


# -- general position: agreement with scipy, Triangle and brute force ---------------------------


def test_random_points_are_valid_delaunay(tri: pdl.Delaunay) -> None:
    assert tri.dimension == 2 and tri.npoints == 1000
    assert_valid_delaunay(tri)


def test_small_random_points_are_globally_delaunay(rng: np.random.Generator) -> None:
    tri = pdl.Delaunay(rng.normal(size=(150, 2)))
    assert_globally_delaunay(tri)


def test_simplices_match_scipy(tri: pdl.Delaunay, random_points: np.ndarray) -> None:
    reference = scipy.spatial.Delaunay(random_points)
    assert triangle_set(tri.simplices) == triangle_set(reference.simplices)


def test_simplices_match_triangle(tri: pdl.Delaunay, random_points: np.ndarray) -> None:
    reference = triangle.triangulate({"vertices": random_points})["triangles"]
    assert tri.nsimplex == len(reference)
    assert triangle_set(tri.simplices) == triangle_set(reference)


def test_find_simplex_matches_scipy(
    tri: pdl.Delaunay, random_points: np.ndarray, queries: np.ndarray
) -> None:
    reference = scipy.spatial.Delaunay(random_points)
    found, expected = tri.find_simplex(queries), reference.find_simplex(queries)
    assert 0 < np.count_nonzero(found == -1) < len(queries)  # both inside and outside queried
    np.testing.assert_array_equal(
        sorted_rows(tri.simplices, found), sorted_rows(reference.simplices, expected)
    )
    assert_located(tri, queries, found)


def test_find_simplex_boundary_counts_as_inside() -> None:
    g = grid(6)
    tri = pdl.Delaunay(g)
    on_boundary = np.concatenate([g, g + np.array([0.5, 0]), g + np.array([0, 0.5]), g + 0.5])
    on_boundary = on_boundary[(on_boundary <= 5).all(axis=1)]
    found = tri.find_simplex(on_boundary)
    assert np.all(found >= 0)
    assert_located(tri, on_boundary, found)
    # One ulp beyond each side of the hull is outside.
    beyond = np.array([[np.nextafter(0.0, -1), 2.5], [2.5, np.nextafter(5.0, 6)], [-1e-300, 0]])
    np.testing.assert_array_equal(tri.find_simplex(beyond), -1)


def test_find_simplex_keeps_query_shape(tri: pdl.Delaunay, queries: np.ndarray) -> None:
    flat = tri.find_simplex(queries)
    assert tri.find_simplex(queries.reshape(3, 1000, 2)).shape == (3, 1000)
    np.testing.assert_array_equal(tri.find_simplex(queries.reshape(3, 1000, 2)).ravel(), flat)
    single = tri.find_simplex(queries[7])
    assert single.shape == () and single == flat[7]
    assert tri.find_simplex(np.empty((0, 2))).shape == (0,)
    assert tri.find_simplex(queries.tolist()).dtype == np.int32


@pytest.mark.parametrize("n_queries", [10, 3000], ids=["few", "many"])  # few: no query sort
def test_nearest_vertex_matches_brute_force(
    tri: pdl.Delaunay, queries: np.ndarray, n_queries: int
) -> None:
    xi = queries[:n_queries]
    assert_nearest(tri, xi, tri.nearest_vertex(xi))


def test_nearest_vertex_with_ties() -> None:
    tri = pdl.Delaunay(grid(8))
    # Cell centres tie four ways, edge midpoints two ways; a list goes in as well as an array.
    centers = np.concatenate([grid(7) + 0.5, grid(7) + np.array([0.5, 0])])
    assert_nearest(tri, centers, tri.nearest_vertex(centers.tolist()))
    np.testing.assert_array_equal(tri.nearest_vertex(grid(8)), np.arange(64))


def test_nearest_vertex_matches_ckdtree(tri: pdl.Delaunay, queries: np.ndarray) -> None:
    distance, _ = scipy.spatial.cKDTree(tri.points).query(queries)
    got = np.linalg.norm(queries - tri.points[tri.nearest_vertex(queries)], axis=1)
    np.testing.assert_allclose(got, distance, rtol=1e-12)


def test_vertex_neighbor_vertices_match_scipy(tri: pdl.Delaunay, random_points: np.ndarray) -> None:
    indptr, indices = tri.vertex_neighbor_vertices
    ref_indptr, ref_indices = scipy.spatial.Delaunay(random_points).vertex_neighbor_vertices
    assert indptr.dtype == np.int32 and indices.dtype == np.int32
    np.testing.assert_array_equal(indptr, ref_indptr)
    for k in range(tri.npoints):
        mine = indices[indptr[k] : indptr[k + 1]]
        assert np.all(np.diff(mine) > 0), "neighbour list not ascending"
        np.testing.assert_array_equal(mine, np.sort(ref_indices[ref_indptr[k] : ref_indptr[k + 1]]))


def test_vertex_to_simplex_points_to_a_triangle_of_the_vertex(tri: pdl.Delaunay) -> None:
    v2s = tri.vertex_to_simplex
    assert v2s.shape == (tri.npoints,) and np.all(v2s >= 0)
    assert np.all((tri.simplices[v2s] == np.arange(tri.npoints)[:, None]).any(axis=1))


def test_circumcenters_are_equidistant_and_empty(tri: pdl.Delaunay) -> None:
    cc = tri.circumcenters
    assert cc.shape == (tri.nsimplex, 2) and cc.dtype == np.float64
    r = np.linalg.norm(tri.points[tri.simplices] - cc[:, None, :], axis=2)
    np.testing.assert_allclose(r[:, 1], r[:, 0], rtol=1e-9)
    np.testing.assert_allclose(r[:, 2], r[:, 0], rtol=1e-9)
    # Voronoi vertices: no point is nearer than the three on the circle.
    nearest, _ = scipy.spatial.cKDTree(tri.points).query(cc)
    np.testing.assert_allclose(nearest, r[:, 0], rtol=1e-9)


def test_convex_hull_matches_scipy(tri: pdl.Delaunay, random_points: np.ndarray) -> None:
    hull = scipy.spatial.ConvexHull(random_points).vertices  # counter-clockwise in 2-D
    np.testing.assert_array_equal(tri.hull_vertices, np.roll(hull, -int(np.argmin(hull))))
    np.testing.assert_array_equal(tri.convex_hull[:, 0], tri.hull_vertices)
    np.testing.assert_array_equal(tri.convex_hull[:, 1], np.roll(tri.hull_vertices, -1))
    reference = scipy.spatial.Delaunay(random_points).convex_hull
    assert edge_set(tri.convex_hull) == edge_set(reference)


def test_edges_match_scipy(tri: pdl.Delaunay, random_points: np.ndarray) -> None:
    s = scipy.spatial.Delaunay(random_points).simplices
    expected = edge_set(np.concatenate([s[:, [0, 1]], s[:, [1, 2]], s[:, [2, 0]]]))
    assert tri.edges.dtype == np.int32 and np.all(tri.edges[:, 0] < tri.edges[:, 1])
    assert len(tri.edges) == len(expected) and edge_set(tri.edges) == expected


def test_euclidean_mst_is_in_the_triangulation(tri: pdl.Delaunay) -> None:
    dense = scipy.spatial.distance_matrix(tri.points, tri.points)
    mst = scipy.sparse.csgraph.minimum_spanning_tree(dense).tocoo()
    assert edge_set(np.stack([mst.row, mst.col], axis=1)) <= edge_set(tri.edges)


def test_array_likes_give_the_same_result(random_points: np.ndarray) -> None:
    wide = np.concatenate([random_points, random_points[::-1]], axis=1)
    reference = pdl.Delaunay(random_points)
    for like in (
        wide[:, :2],  # strided view
        np.asfortranarray(random_points),
        random_points.tolist(),
        tuple(map(tuple, random_points)),
    ):
        tri = pdl.Delaunay(like)
        np.testing.assert_array_equal(tri.points, random_points)
        np.testing.assert_array_equal(tri.simplices, reference.simplices)
        np.testing.assert_array_equal(tri.find_simplex(like), reference.find_simplex(random_points))
        np.testing.assert_array_equal(tri.nearest_vertex(like), np.arange(len(random_points)))
    small = np.array([[0, 0], [3, 0], [0, 3], [1, 1]])
    for dtype in (np.int8, np.int64, np.uint16, np.float32):
        tri = pdl.Delaunay(small.astype(dtype))
        assert tri.points.dtype == np.float64 and triangle_set(tri.simplices) == triangle_set(
            pdl.Delaunay(small.astype(np.float64)).simplices
        )


def test_large_input_matches_triangle(rng: np.random.Generator) -> None:
    # Large enough for the core's pipelined insertion and multi-threaded output arrays.
    pts = rng.random((250_000, 2))
    tri = pdl.Delaunay(pts)
    assert_valid_delaunay(tri)
    reference = triangle.triangulate({"vertices": pts})["triangles"]
    assert triangle_set(tri.simplices) == triangle_set(reference)


def test_neighbouring_triangles_get_nearby_rows(rng: np.random.Generator) -> None:
    # Rows follow the insertion's Hilbert order, so walks over the arrays stay in cache (in
    # CGAL's own face order only about 58% of neighbours were within 1,000 rows).
    tri = pdl.Delaunay(rng.random((100_000, 2)))
    rows = np.repeat(np.arange(tri.nsimplex), 3)
    nb = tri.neighbors.ravel()
    gap = np.abs(rows[nb >= 0] - nb[nb >= 0])
    assert np.mean(gap <= 1000) > 0.9
    assert np.median(gap) < 100


def test_large_grid_with_duplicates_in_two_batches(rng: np.random.Generator) -> None:
    g = rng.permutation(grid(300))
    tri = pdl.Delaunay(g[:60_000])
    tri.insert(np.concatenate([g[60_000:], g[:20_000]]))
    assert_valid_delaunay(tri)
    assert tri.nsimplex == 2 * 90_000 - 2 - 4 * 299
    np.testing.assert_array_equal(tri.vertex_of_point[90_000:], np.arange(20_000))


# -- the checks themselves catch broken triangulations -----------------------------------------


def _neighbors_of(simplices: np.ndarray) -> np.ndarray:
    """Neighbour array computed from scratch, matching directed edges with their reverses."""
    owner = {}
    for j, t in enumerate(simplices.tolist()):
        for i in range(3):
            owner[t[(i + 1) % 3], t[(i + 2) % 3]] = j
    return np.array(
        [
            [owner.get((t[(i + 2) % 3], t[(i + 1) % 3]), -1) for i in range(3)]
            for t in simplices.tolist()
        ],
        dtype=np.int32,
    ).reshape(-1, 3)


def _with(tri: pdl.Delaunay, **changes: object) -> SimpleNamespace:
    names = [n for n in dir(pdl.Delaunay) if not n.startswith("_") and n not in ("insert", "plot")]
    fake = SimpleNamespace(**{n: getattr(tri, n) for n in names})
    fake.__dict__.update(changes)
    return fake


def _flip_one_edge(tri: pdl.Delaunay) -> np.ndarray:
    """Simplices with one flippable interior edge flipped: a triangulation, not Delaunay."""
    s, p = tri.simplices.copy(), tri.points
    for j, i in zip(*np.nonzero(tri.neighbors >= 0)):
        k = tri.neighbors[j, i]
        a, b, c = s[j, i], s[j, (i + 1) % 3], s[j, (i + 2) % 3]
        d = next(v for v in s[k] if v not in (b, c))
        if pdl.orient2d(p[a], p[b], p[d]) == 1 and pdl.orient2d(p[a], p[d], p[c]) == 1:
            s[j], s[k] = (a, b, d), (a, d, c)
            return s
    raise AssertionError("no flippable edge")


def test_validity_check_rejects_broken_triangulations(rng: np.random.Generator) -> None:
    tri = pdl.Delaunay(rng.random((40, 2)))
    flipped = _flip_one_edge(tri)
    broken = {
        "flipped edge": _with(tri, simplices=flipped, neighbors=_neighbors_of(flipped)),
        "clockwise": _with(tri, simplices=tri.simplices[:, ::-1]),
        "missing triangle": _with(tri, simplices=tri.simplices[1:], neighbors=tri.neighbors[1:]),
        "wrong neighbour": _with(tri, neighbors=np.roll(tri.neighbors, 1, axis=1)),
        "short hull": _with(tri, hull_vertices=tri.hull_vertices[:-1]),
        "extra edge": _with(tri, edges=np.concatenate([tri.edges, [[0, 1]]])),
        "dimension": _with(tri, dimension=1),
    }
    with pytest.raises(AssertionError, match="not Delaunay"):
        assert_valid_delaunay(broken.pop("flipped edge"))
    with pytest.raises(AssertionError, match="inside a circumcircle"):
        assert_globally_delaunay(_with(tri, simplices=flipped))
    for name, fake in broken.items():
        with pytest.raises(AssertionError):
            assert_valid_delaunay(fake)
            pytest.fail(f"{name} was accepted")


# -- degenerate corpus --------------------------------------------------------------------------


def test_degenerate_corpus_is_valid(degenerate_points: np.ndarray) -> None:
    tri = pdl.Delaunay(degenerate_points)
    assert tri.npoints == len(degenerate_points)
    np.testing.assert_array_equal(tri.points, degenerate_points)
    assert_valid_delaunay(tri)
    assert_globally_delaunay(tri)


# -- duplicates ---------------------------------------------------------------------------------


@pytest.fixture
def with_duplicates(rng: np.random.Generator) -> np.ndarray:
    base = np.concatenate([rng.random((60, 2)), grid(4)])
    return base[rng.integers(0, len(base), 300)]


def test_duplicates_map_to_lowest_equal_index(with_duplicates: np.ndarray) -> None:
    tri = pdl.Delaunay(with_duplicates)
    equal = (with_duplicates[:, None, :] == with_duplicates[None, :, :]).all(axis=2)
    lowest = np.argmax(equal, axis=1)
    np.testing.assert_array_equal(tri.vertex_of_point, lowest)
    np.testing.assert_array_equal(tri.vertices, np.unique(lowest))
    assert_valid_delaunay(tri)


def test_duplicates_are_not_vertices(with_duplicates: np.ndarray) -> None:
    tri = pdl.Delaunay(with_duplicates)
    dropped = np.flatnonzero(tri.vertex_of_point != np.arange(tri.npoints))
    assert len(dropped) > 0
    assert not np.isin(tri.simplices, dropped).any()
    assert not np.isin(tri.edges, dropped).any()
    np.testing.assert_array_equal(tri.vertex_to_simplex[dropped], -1)
    indptr, _ = tri.vertex_neighbor_vertices
    np.testing.assert_array_equal(indptr[dropped + 1] - indptr[dropped], 0)
    np.testing.assert_array_equal(
        tri.nearest_vertex(with_duplicates[dropped]), tri.vertex_of_point[dropped]
    )


# -- insert -------------------------------------------------------------------------------------


@pytest.mark.parametrize("splits", [[500], [1, 2, 3], [0, 999], [250, 500, 750]], ids=str)
def test_insert_equals_fresh_triangulation(random_points: np.ndarray, splits: list[int]) -> None:
    batches = np.split(random_points, splits)
    tri = pdl.Delaunay(batches[0])
    for batch in batches[1:]:
        before = tri.npoints
        old_points = tri.points.copy()
        tri.insert(batch)
        assert tri.npoints == before + len(batch)
        np.testing.assert_array_equal(tri.points[:before], old_points)
    fresh = pdl.Delaunay(random_points)
    assert_valid_delaunay(tri)
    assert triangle_set(tri.simplices) == triangle_set(fresh.simplices)
    np.testing.assert_array_equal(tri.hull_vertices, fresh.hull_vertices)
    np.testing.assert_array_equal(tri.nearest_vertex(random_points), np.arange(1000))


def test_insert_lifts_dimension() -> None:
    tri = pdl.Delaunay([])
    tri.insert([[1.0, 1.0]])
    assert tri.dimension == 0
    tri.insert([[2.0, 2.0], [1.0, 1.0]])
    assert tri.dimension == 1
    tri.insert([[0.0, 3.0]])
    assert tri.dimension == 2
    np.testing.assert_array_equal(tri.vertex_of_point, [0, 1, 0, 3])
    assert triangle_set(tri.simplices) == {(0, 1, 3)}
    assert_valid_delaunay(tri)


def test_insert_duplicates_of_existing_points(tri: pdl.Delaunay, rng: np.random.Generator) -> None:
    before = triangle_set(tri.simplices)
    old = rng.integers(0, 1000, 50)
    tri.insert(tri.points[old])
    np.testing.assert_array_equal(tri.vertex_of_point[1000:], old)
    assert triangle_set(tri.simplices) == before
    np.testing.assert_array_equal(tri.vertices, np.arange(1000))
    tri.insert([[0.123, 0.456], [0.123, 0.456], tri.points[3]])
    np.testing.assert_array_equal(tri.vertex_of_point[1050:], [1050, 1050, 3])
    assert_valid_delaunay(tri)


# -- pickling and copying -----------------------------------------------------------------------


def test_pickle_round_trip(degenerate_points: np.ndarray) -> None:
    tri = pdl.Delaunay(degenerate_points)
    assert_same_triangulation(pickle.loads(pickle.dumps(tri)), tri)


def test_pickle_after_insert(random_points: np.ndarray, queries: np.ndarray) -> None:
    tri = pdl.Delaunay(random_points[:400])
    tri.insert(random_points[400:])
    tri.insert(random_points[:10])  # duplicates
    restored = pickle.loads(pickle.dumps(tri))
    assert_same_triangulation(restored, tri)
    np.testing.assert_array_equal(restored.find_simplex(queries), tri.find_simplex(queries))
    restored.insert([[0.5, 0.5]])
    assert_valid_delaunay(restored)


@pytest.mark.parametrize("clone", CLONES.values(), ids=CLONES.keys())
def test_copies_are_independent(
    tri: pdl.Delaunay, queries: np.ndarray, rng: np.random.Generator, clone
) -> None:
    snapshot = pickle.loads(pickle.dumps(tri))  # rebuilt from the points alone
    located, nearest = tri.find_simplex(queries), tri.nearest_vertex(queries)
    twin = clone(tri)
    assert twin is not tri
    assert_same_triangulation(twin, tri)
    np.testing.assert_array_equal(twin.find_simplex(queries), located)

    extra = rng.random((200, 2))
    twin.insert(extra)
    assert_same_triangulation(tri, snapshot)
    np.testing.assert_array_equal(tri.find_simplex(queries), located)
    np.testing.assert_array_equal(tri.nearest_vertex(queries), nearest)
    assert twin.npoints == 1200 and tri.npoints == 1000
    assert triangle_set(twin.simplices) == triangle_set(
        pdl.Delaunay(np.concatenate([tri.points, extra])).simplices
    )
    assert_located(twin, queries, twin.find_simplex(queries))
    assert_same_triangulation(pickle.loads(pickle.dumps(twin)), twin)

    tri.insert(extra[:5])  # and the other way round
    assert twin.npoints == 1200


def test_from_arrays_uses_the_arrays_and_builds_the_core_when_queried(
    random_points: np.ndarray, queries: np.ndarray
) -> None:
    tri = pdl.Delaunay(random_points[:600])
    tri.insert(random_points[600:])
    hull_loop = np.roll(tri.hull_vertices, 3)  # as the core may give it: from any vertex

    def from_arrays() -> pdl.Delaunay:
        return pdl.Delaunay._from_arrays(
            tri.points,
            tri.vertex_of_point,
            tri.simplices,
            tri.neighbors,
            hull_loop,
            tri.dimension,
            batch_ends=[600, len(random_points)],
        )

    made = from_arrays()
    assert type(made) is pdl.Delaunay
    assert made.simplices is tri.simplices and made.points is tri.points  # not copied
    assert_same_triangulation(made, tri)
    assert made._built_core is None  # until the first query
    np.testing.assert_array_equal(made.find_simplex(queries), tri.find_simplex(queries))
    np.testing.assert_array_equal(made.nearest_vertex(queries), tri.nearest_vertex(queries))
    for clone in CLONES.values():  # copies of one without its core yet
        twin = clone(from_arrays())
        np.testing.assert_array_equal(twin.find_simplex(queries), tri.find_simplex(queries))
    made.insert([[0.5, 0.5]])
    tri.insert([[0.5, 0.5]])
    assert_same_triangulation(made, tri)


# -- threads ------------------------------------------------------------------------------------


def test_concurrent_queries_match_single_thread(rng: np.random.Generator) -> None:
    tri = pdl.Delaunay(rng.random((5000, 2)))
    batches = [rng.uniform(-0.1, 1.1, (20000, 2)) for _ in range(4)]
    methods = [tri.find_simplex, tri.nearest_vertex]
    expected = {(m.__name__, b): m(batches[b]) for m in methods for b in range(4)}
    jobs = [(m, b) for _ in range(3) for m in methods for b in range(4)]
    with ThreadPoolExecutor(max_workers=4) as pool:
        results = list(pool.map(lambda job: job[0](batches[job[1]]), jobs))
    for (m, b), got in zip(jobs, results):
        np.testing.assert_array_equal(got, expected[m.__name__, b])


def test_queries_during_insert_see_before_or_after(rng: np.random.Generator) -> None:
    tri = pdl.Delaunay(rng.random((20000, 2)))
    extra = rng.random((20000, 2)) + np.array([2.0, 0.0])  # beside the old points: nearest changes
    xi = extra.copy()
    before = tri.nearest_vertex(xi)
    with ThreadPoolExecutor(max_workers=4) as pool:
        pending = [pool.submit(tri.nearest_vertex, xi) for _ in range(6)]
        pool.submit(tri.insert, extra).result()
        pending += [pool.submit(tri.nearest_vertex, xi) for _ in range(2)]
        results = [f.result() for f in pending]
    after = np.arange(20000, 40000)
    for got in results:
        assert np.array_equal(got, before) or np.array_equal(got, after)
    np.testing.assert_array_equal(results[-1], after)
