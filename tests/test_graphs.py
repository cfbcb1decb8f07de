"""Proximity graphs: the Delaunay graph, Gabriel and relative neighbourhood graphs against
O(n^3) brute force with exact rational arithmetic, and the EMST against minimum spanning trees
of the complete graph and of the Delaunay graph (scipy's csgraph and Prim's algorithm)."""

from __future__ import annotations

from collections.abc import Callable
from fractions import Fraction

import numpy as np
import pytest
import scipy.sparse.csgraph
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

import pydelaunay as pdl
from cdt_helpers import run_isolated
from conftest import edge_set, lowest_equal_index


def kept_points(points: np.ndarray) -> list[int]:
    return np.flatnonzero(lowest_equal_index(points) == np.arange(len(points))).tolist()


def squared(p: np.ndarray, q: np.ndarray) -> Fraction:
    dx, dy = (
        Fraction(float(p[0])) - Fraction(float(q[0])),
        Fraction(float(p[1])) - Fraction(float(q[1])),
    )
    return dx * dx + dy * dy


def brute_graph(points: np.ndarray, blocks: Callable[[Fraction, Fraction, Fraction], bool]) -> set:
    """The pairs pq of distinct points that no other distinct point r blocks, as decided by
    ``blocks(|pr|^2, |qr|^2, |pq|^2)`` in rational arithmetic."""
    kept = kept_points(points)
    out = set()
    for a, i in enumerate(kept):
        for j in kept[a + 1 :]:
            p, q = points[i], points[j]
            pq = squared(p, q)
            others = (r for r in kept if r not in (i, j))
            if not any(blocks(squared(p, points[r]), squared(q, points[r]), pq) for r in others):
                out.add((i, j))
    return out


def brute_gabriel(points: np.ndarray) -> set:
    """r blocks pq inside or on the diametral circle: |pr|^2 + |qr|^2 <= |pq|^2 (Thales)."""
    return brute_graph(points, lambda pr, qr, pq: pr + qr <= pq)


def brute_rng(points: np.ndarray) -> set:
    """r blocks pq when max(|pr|, |qr|) < |pq|."""
    return brute_graph(points, lambda pr, qr, pq: pr < pq and qr < pq)


def prim_total(points: np.ndarray) -> float:
    """Total length of a minimum spanning tree of the complete graph, duplicates included."""
    n = len(points)
    if n < 2:
        return 0.0
    d = np.hypot(*(points[:, None, :] - points[None, :, :]).transpose(2, 0, 1))
    inside = np.zeros(n, dtype=bool)
    inside[0] = True
    best = d[0].copy()
    total = 0.0
    for _ in range(n - 1):
        best[inside] = np.inf
        j = int(np.argmin(best))
        total += best[j]
        inside[j] = True
        best = np.minimum(best, d[j])
    return total


def assert_graph(graph: pdl.Graph, points: np.ndarray) -> None:
    """Sorted unique edges with i < j, and their lengths."""
    e = graph.edges
    assert e.dtype == np.int32 and e.shape[1:] == (2,)
    assert np.all(e[:, 0] < e[:, 1])
    keys = e[:, 0].astype(np.int64) * len(points) + e[:, 1]
    assert np.all(np.diff(keys) > 0)
    d = points[e[:, 1]] - points[e[:, 0]]
    np.testing.assert_allclose(graph.lengths, np.hypot(d[:, 0], d[:, 1]), rtol=1e-15)
    assert graph.npoints == len(points)


def assert_spanning_tree(tree: pdl.SpanningTree, points: np.ndarray) -> None:
    n = len(points)
    assert tree.edges.shape == (max(n - 1, 0), 2)
    assert np.all(tree.edges[:, 0] < tree.edges[:, 1])
    assert np.all(np.diff(tree.lengths) >= 0), "edges are shortest first"
    if n > 1:
        count, _ = scipy.sparse.csgraph.connected_components(tree.to_scipy_sparse())
        assert count == 1
    # Between distinct points the tree uses Delaunay edges only.
    keep = lowest_equal_index(points)
    between = keep[tree.edges[:, 0]] != keep[tree.edges[:, 1]]
    mapped = np.sort(keep[tree.edges[between]], axis=1)
    assert edge_set(mapped) <= edge_set(pdl.Delaunay(points).edges)
    assert np.all(tree.lengths[~between] == 0)


# -- Delaunay graph -----------------------------------------------------------------------------


def test_delaunay_graph_is_the_sorted_edges(random_points: np.ndarray) -> None:
    tri = pdl.Delaunay(random_points)
    graph = tri.graph()
    assert_graph(graph, random_points)
    assert edge_set(graph.edges) == edge_set(tri.edges)
    assert len(graph.edges) == len(tri.edges)


def test_to_scipy_sparse_is_symmetric_with_the_lengths(random_points: np.ndarray) -> None:
    graph = pdl.Delaunay(random_points).graph()
    matrix = graph.to_scipy_sparse()
    assert matrix.shape == (len(random_points),) * 2
    assert (abs(matrix - matrix.T)).max() == 0
    i, j = graph.edges.T
    np.testing.assert_array_equal(matrix[i, j], graph.lengths)
    assert matrix.nnz == 2 * len(graph.edges)


def test_collinear_graphs_are_the_chain() -> None:
    t = np.array([3.0, -1.0, 0.5, 2.0, 7.0])
    pts = np.stack([t, -2 * t], axis=1)
    chain = {(min(a, b), max(a, b)) for a, b in [(1, 2), (2, 3), (0, 3), (0, 4)]}
    for graph in (
        pdl.Delaunay(pts).graph(),
        pdl.gabriel_graph(pts),
        pdl.relative_neighborhood_graph(pts),
    ):
        assert edge_set(graph.edges) == chain
    assert edge_set(pdl.euclidean_mst(pts).edges) == chain


# -- Gabriel and RNG by brute force -------------------------------------------------------------


def test_gabriel_and_rng_equal_brute_force_on_random_points(rng: np.random.Generator) -> None:
    pts = rng.random((40, 2))
    gabriel, rng_graph = pdl.gabriel_graph(pts), pdl.relative_neighborhood_graph(pts)
    assert_graph(gabriel, pts)
    assert_graph(rng_graph, pts)
    assert edge_set(gabriel.edges) == brute_gabriel(pts)
    assert edge_set(rng_graph.edges) == brute_rng(pts)


def test_gabriel_and_rng_equal_brute_force_on_the_degenerate_corpus(
    degenerate_points: np.ndarray,
) -> None:
    pts = degenerate_points
    if len(pts) > 40:  # O(n^3) in Fractions: a sample keeps the kind of degeneracy
        pts = pts[np.random.default_rng(1).choice(len(pts), 40, replace=False)]
    assert edge_set(pdl.gabriel_graph(pts).edges) == brute_gabriel(pts)
    assert edge_set(pdl.relative_neighborhood_graph(pts).edges) == brute_rng(pts)


def test_square_grid_gabriel_has_no_diagonals() -> None:
    """Cocircular squares: the diagonals have the other corners on their diametral circle."""
    pts = np.indices((4, 4)).reshape(2, -1).T.astype(np.float64)
    gabriel = pdl.gabriel_graph(pts)
    d = pts[gabriel.edges[:, 1]] - pts[gabriel.edges[:, 0]]
    assert np.all(np.abs(d).sum(axis=1) == 1)
    assert len(gabriel.edges) == 2 * 4 * 3
    assert edge_set(pdl.relative_neighborhood_graph(pts).edges) == edge_set(gabriel.edges)


def test_graph_inclusions(rng: np.random.Generator) -> None:
    pts = rng.normal(size=(3000, 2))
    tri = pdl.Delaunay(pts)
    emst = edge_set(pdl.euclidean_mst(tri).edges)
    rng_graph = edge_set(pdl.relative_neighborhood_graph(tri).edges)
    gabriel = edge_set(pdl.gabriel_graph(tri).edges)
    delaunay = edge_set(tri.graph().edges)
    assert emst <= rng_graph <= gabriel <= delaunay
    assert len(emst) < len(rng_graph) < len(gabriel) < len(delaunay)


# -- EMST ---------------------------------------------------------------------------------------


def test_emst_equals_the_mst_of_all_pairs(rng: np.random.Generator) -> None:
    pts = rng.random((80, 2))
    tree = pdl.euclidean_mst(pts)
    assert_spanning_tree(tree, pts)
    d = np.hypot(*(pts[:, None, :] - pts[None, :, :]).transpose(2, 0, 1))
    expected = scipy.sparse.csgraph.minimum_spanning_tree(d).sum()
    assert tree.total_length == pytest.approx(expected, rel=1e-12)
    assert tree.total_length == pytest.approx(prim_total(pts), rel=1e-12)


def test_emst_equals_the_mst_of_the_delaunay_graph_on_many_points(
    rng: np.random.Generator,
) -> None:
    pts = rng.random((50_000, 2))
    tri = pdl.Delaunay(pts)
    tree = pdl.euclidean_mst(tri)
    assert_spanning_tree(tree, pts)
    expected = scipy.sparse.csgraph.minimum_spanning_tree(tri.graph().to_scipy_sparse()).sum()
    assert tree.total_length == pytest.approx(expected, rel=1e-12)


def test_emst_on_the_degenerate_corpus(degenerate_points: np.ndarray) -> None:
    pts = degenerate_points
    tree = pdl.euclidean_mst(pts)
    assert_spanning_tree(tree, pts)
    if (
        len(pts) <= 500
        and np.abs(pts).max(initial=0) < 1e100
        and np.abs(pts).max(initial=1) > 1e-100
    ):
        assert tree.total_length == pytest.approx(prim_total(pts), rel=1e-9)


def test_emst_joins_duplicates_with_zero_length_edges() -> None:
    pts = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 0.0], [1.0, 0.0], [0.0, 0.0]])
    tree = pdl.euclidean_mst(pts)
    assert tree.edges.tolist() == [[0, 2], [0, 4], [1, 3], [0, 1]]
    assert tree.lengths.tolist() == [0.0, 0.0, 0.0, 1.0]
    assert tree.total_length == 1.0
    assert tree.to_scipy_sparse().nnz == 8  # zero lengths stay as explicit entries


@pytest.mark.parametrize("pts", [[], [[1.0, 1.0]]])
def test_emst_of_fewer_than_two_points_is_empty(pts: list[list[float]]) -> None:
    tree = pdl.euclidean_mst(pts)
    assert tree.edges.shape == (0, 2) and tree.total_length == 0.0
    assert pdl.gabriel_graph(pts).edges.shape == (0, 2)
    assert pdl.relative_neighborhood_graph(pts).edges.shape == (0, 2)


def test_extreme_scales(rng: np.random.Generator) -> None:
    pts = rng.random((300, 2))
    base = pdl.euclidean_mst(pts)
    for scale in (1e-300, 1e200):
        tree = pdl.euclidean_mst(pts * scale)
        assert edge_set(tree.edges) == edge_set(base.edges)
        assert tree.total_length == pytest.approx(base.total_length * scale, rel=1e-12)
        assert edge_set(pdl.relative_neighborhood_graph(pts * scale).edges) == edge_set(
            pdl.relative_neighborhood_graph(pts).edges
        )


def test_a_tiny_extent_far_from_the_origin_is_not_scaled_to_infinity() -> None:
    """Two points 1e-16 apart at y = 1e300 (the fuzz harness's find): scaled up by their
    extent alone, they overflowed to infinity and the spanning tree never finished. In a
    fresh interpreter, so that a hang fails the test instead of the run."""
    result = run_isolated(
        "import numpy as np\n"
        "p = np.array([[1e-16, 1e300], [-2.2250738585072014e-308, 1e300]])\n"
        "tree = pdl.euclidean_mst(p)\n"
        "assert tree.edges.tolist() == [[0, 1]], tree.edges\n"
        "assert tree.total_length == 1e-16, tree.total_length\n"
        "assert pdl.gabriel_graph(p).edges.tolist() == [[0, 1]]\n"
    )
    assert result.returncode == 0, result.stderr[-2000:]


# -- hypothesis ---------------------------------------------------------------------------------

grid_points = st.integers(0, 14).flatmap(
    lambda n: arrays(np.int64, (n, 2), elements=st.integers(-3, 3)).map(
        lambda a: a.astype(np.float64)
    )
)
float_points = st.integers(0, 14).flatmap(
    lambda n: arrays(np.float64, (n, 2), elements=st.floats(-1e3, 1e3, allow_nan=False))
)


@settings(max_examples=80, deadline=None)
@given(st.one_of(grid_points, float_points))
def test_graphs_equal_brute_force(points: np.ndarray) -> None:
    assert edge_set(pdl.gabriel_graph(points).edges) == brute_gabriel(points)
    assert edge_set(pdl.relative_neighborhood_graph(points).edges) == brute_rng(points)
    tree = pdl.euclidean_mst(points)
    assert_spanning_tree(tree, points)
    assert tree.total_length == pytest.approx(prim_total(points), rel=1e-12, abs=1e-300)


# -- errors -------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "function", [pdl.euclidean_mst, pdl.gabriel_graph, pdl.relative_neighborhood_graph]
)
def test_bad_points_are_an_error(function: object) -> None:
    with pytest.raises(ValueError, match=r"points has a non-finite coordinate \(nan\) at row 1"):
        function([[0, 0], [np.nan, 1]])  # type: ignore[operator]
    with pytest.raises(ValueError, match=r"points must be a real-valued array .* at row 0"):
        function([["x", 0], [1, 1]])  # type: ignore[operator]


@pytest.mark.parametrize("module", ["neighbors", "graphs", "empty_circle"])
def test_docstring_examples_run(module: str) -> None:
    import doctest
    import importlib

    result = doctest.testmod(importlib.import_module(f"pydelaunay.{module}"))
    assert result.attempted > 0 and result.failed == 0
