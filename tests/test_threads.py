"""Readers of a triangulation see one consistent state while another thread inserts into it
(issue 11, section 4): every function that takes a :class:`Delaunay` reads a snapshot, so an
``insert()`` between its reads can neither crash it nor mix two states in its answer.

The stress runs in a child interpreter (``run_isolated``): a crash fails the test, not the run.
"""

from __future__ import annotations

import random
import threading
import time
from pathlib import Path
from typing import Any, Callable

import numpy as np
import pytest
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import minimum_spanning_tree
from scipy.spatial import Delaunay, cKDTree, distance_matrix

import pydelaunay as pdl
from cdt_helpers import run_isolated

BATCH = 150
BATCHES = 60
#: Answers of each reader kept for checking.
KEPT = 8

#: The queries of knn and the box of the cells: the points are uniform in the unit square.
QUERIES = np.random.default_rng(99).random((15, 2))


def _readers(tri: pdl.Delaunay) -> dict[str, Callable[[], Any]]:
    return {
        "knn queries": lambda: pdl.knn(tri, 3, QUERIES),
        "knn points": lambda: pdl.knn(tri, 2),
        "euclidean_mst": lambda: pdl.euclidean_mst(tri),
        "nearest_neighbors": lambda: pdl.nearest_neighbors(tri),
        "largest_empty_circle": lambda: pdl.largest_empty_circle(tri),
        "voronoi cells": lambda: pdl.Voronoi(tri).cells(clip=(0, 0, 1, 1)),
        "voronoi": lambda: (lambda v: (v.points, v.vertices, v.ridge_points, v.regions))(
            pdl.Voronoi(tri)
        ),
        "gabriel_graph": lambda: pdl.gabriel_graph(tri),
        "relative_neighborhood_graph": lambda: pdl.relative_neighborhood_graph(tri),
        "graph": lambda: tri.graph(),
        "vertex_neighbor_vertices": lambda: tri.vertex_neighbor_vertices,
        "nearest_vertex": lambda: tri.nearest_vertex(QUERIES),
    }


def _sizes(ends: list[int], at_least: int) -> list[int]:
    """The numbers of points that a reader may have seen: the states with at least
    ``at_least`` points."""
    return [m for m in ends if m >= at_least]


def _knn_brute(points: np.ndarray, queries: np.ndarray, k: int) -> np.ndarray:
    d = distance_matrix(queries, points)
    return np.sort(d, axis=1)[:, :k]


def _valid(name: str, result: Any, points: np.ndarray, ends: list[int]) -> bool:
    """Whether ``result`` is the reader's right answer for some state (the first m points,
    m the end of an inserted batch)."""
    if name == "knn queries":
        index, dist = result
        for m in _sizes(ends, int(index.max()) + 1):
            if np.allclose(dist, _knn_brute(points[:m], QUERIES, 3), rtol=0, atol=1e-12):
                return True
        return False
    if name == "knn points":
        index, dist = result
        m = len(index)
        d, _ = cKDTree(points[:m]).query(points[:m], 3)
        return m in ends and np.allclose(dist, d[:, 1:], rtol=0, atol=1e-12)
    if name == "nearest_neighbors":
        index, dist = result
        m = len(index)
        d, _ = cKDTree(points[:m]).query(points[:m], 2)
        return m in ends and np.allclose(dist, d[:, 1], rtol=0, atol=1e-12)
    if name == "euclidean_mst":
        m = len(result.edges) + 1
        # The minimum spanning tree lies in the Delaunay graph (scipy's, here).
        simplices = Delaunay(points[:m]).simplices
        pairs = np.stack([simplices.ravel(), np.roll(simplices, -1, axis=1).ravel()], axis=1)
        a, b = np.unique(np.sort(pairs, axis=1), axis=0).T
        lengths = np.hypot(*(points[a] - points[b]).T)
        graph = coo_matrix((lengths, (a, b)), shape=(m, m))
        expected = minimum_spanning_tree(graph.tocsr()).sum()
        return m in ends and np.isclose(result.total_length, expected, rtol=1e-9)
    if name == "largest_empty_circle":
        for m in _sizes(ends, int(result.sites.max()) + 1):
            gaps = np.hypot(*(points[:m] - result.center).T)
            # Empty, touching its sites, and the circle of a fresh triangulation of the
            # same points (its centre may lie on the hull, where find_simplex may round out).
            if (
                gaps.min() >= result.radius * (1 - 1e-9)
                and np.isclose(gaps[result.sites], result.radius).all()
                and pdl.largest_empty_circle(points[:m]).radius == result.radius
            ):
                return True
        return False
    if name == "voronoi cells":
        return len(result.areas) in ends and np.isclose(result.areas.sum(), 1.0)
    if name == "voronoi":
        sites, vertices, ridges, regions = result
        m = len(sites)
        return (
            m in ends
            and len(regions) == m
            and ridges.max() < m
            and max(max(r) for r in regions) < len(vertices)
        )
    if name in ("gabriel_graph", "relative_neighborhood_graph", "graph"):
        m = result.npoints
        reference = {
            "gabriel_graph": pdl.gabriel_graph,
            "relative_neighborhood_graph": pdl.relative_neighborhood_graph,
            "graph": lambda p: pdl.Delaunay(p).graph(),
        }[name](points[:m])
        return m in ends and np.array_equal(result.edges, reference.edges)
    if name == "vertex_neighbor_vertices":
        indptr, _ = result
        m = len(indptr) - 1
        reference = pdl.Delaunay(points[:m]).vertex_neighbor_vertices
        return m in ends and all(np.array_equal(a, b) for a, b in zip(result, reference))
    if name == "nearest_vertex":
        for m in _sizes(ends, int(result.max()) + 1):
            gaps = distance_matrix(QUERIES, points[:m])
            if np.array_equal(gaps[np.arange(len(QUERIES)), result], gaps.min(axis=1)):
                return True
        return False
    raise AssertionError(name)


def _stress(seconds: float, seed: int = 0) -> dict[str, int]:
    """One thread inserting batches into a Delaunay while the others call every reader in a
    loop; afterwards each answer is checked against the states there were."""
    rng = np.random.default_rng(seed)
    points = rng.random((BATCH * BATCHES, 2))
    tri = pdl.Delaunay(points[:BATCH])
    ends = [BATCH]
    stop = threading.Event()
    results: dict[str, list[Any]] = {name: [] for name in _readers(tri)}
    failures: list[BaseException] = []

    def insert() -> None:
        try:
            for b in range(1, BATCHES):
                if stop.is_set():
                    break
                tri.insert(points[b * BATCH : (b + 1) * BATCH])
                ends.append((b + 1) * BATCH)
        except BaseException as exc:
            failures.append(exc)

    def read(name: str, reader: Callable[[], Any]) -> None:
        try:
            while not stop.is_set():
                result = reader()
                kept = results[name]
                # A sample of the answers over the whole run, to check afterwards.
                if len(kept) < KEPT:
                    kept.append(result)
                else:
                    kept[random.randrange(KEPT)] = result
        except BaseException as exc:
            failures.append(exc)

    threads = [threading.Thread(target=insert)]
    threads += [threading.Thread(target=read, args=item) for item in _readers(tri).items()]
    for t in threads:
        t.start()
    deadline = time.monotonic() + seconds
    while time.monotonic() < deadline and threads[0].is_alive():
        time.sleep(0.05)
    stop.set()
    for t in threads:
        t.join()
    assert not failures, repr(failures[0])
    counts = {}
    for name, answers in results.items():
        assert answers, f"{name} never answered"
        for answer in answers:
            assert _valid(name, answer, points, ends), f"{name}: no state gives this answer"
        counts[name] = len(answers)
    print("ANSWERS", counts, "POINTS", ends[-1])
    return counts


def test_readers_see_a_consistent_state_while_another_thread_inserts() -> None:
    here = Path(__file__).parent
    done = run_isolated(
        f"""
        import sys
        sys.path.insert(0, {str(here)!r})
        import test_threads
        test_threads._stress(4.0)
        """,
        timeout=300,
    )
    assert done.returncode == 0, (done.stdout + done.stderr)[-3000:]
    assert "ANSWERS" in done.stdout


def test_a_snapshot_does_not_follow_later_insertions() -> None:
    rng = np.random.default_rng(1)
    tri = pdl.Delaunay(rng.random((30, 2)))
    vor = pdl.Voronoi(tri)
    before = tri.simplices
    tri.insert(rng.random((10, 2)))
    assert vor.delaunay is tri
    assert len(vor.points) == 30 and len(vor.regions) == 30
    assert vor.cells(clip=(0, 0, 1, 1)).areas.sum() == pytest.approx(1.0)
    assert len(before) < tri.nsimplex
    snap = tri._snapshot()
    with pytest.raises(TypeError, match="snapshot"):
        snap.insert([[0.5, 0.5]])
    tri.insert(rng.random((10, 2)))
    # A snapshot left behind still answers queries for its own state.
    assert snap.npoints == 40
    same = pdl.Delaunay(tri.points[:30])
    same.insert(tri.points[30:40])
    np.testing.assert_array_equal(snap.simplices, same.simplices)
    np.testing.assert_array_equal(snap.find_simplex(QUERIES), same.find_simplex(QUERIES))
    np.testing.assert_array_equal(snap.nearest_vertex(QUERIES), same.nearest_vertex(QUERIES))
