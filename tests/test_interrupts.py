"""progress= and Ctrl-C for the long calls on a triangulation: knn, euclidean_mst,
Voronoi.cells and largest_empty_circle.

Each reports rising counts that end at its total, stops with the exception a progress callback
raises, handles signals while its compiled work runs (the core polls for them every few
milliseconds), turns Ctrl-C into KeyboardInterrupt, and leaves the object it was called on as it
was. The signal checks run in child processes (tests/signal_helpers.py).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
import pytest

import pydelaunay as pdl
from conftest import assert_same_triangulation
from signal_helpers import INTERRUPTED, interrupted, signals_handled_during


class Stop(Exception):
    pass


def rising_to_the_total(calls: list[tuple[int, int]], total: int) -> None:
    assert len(calls) > 2, calls  # reports while it works, not only at the end
    assert {t for _, t in calls} == {total}
    done = [d for d, _ in calls]
    assert done == sorted(done)
    assert done[-1] == total
    assert any(0 < d < total for d in done)


def stop_at(share: float) -> Callable[[int, int], None]:
    """A progress callback that raises Stop once ``share`` of the work is done."""

    def stop(done: int, total: int) -> None:
        if done >= share * total:
            raise Stop

    return stop


@pytest.fixture(scope="module")
def points() -> np.ndarray:
    return np.random.default_rng(11).random((300_000, 2))


@pytest.fixture(scope="module")
def tri(points: np.ndarray) -> pdl.Delaunay:
    return pdl.Delaunay(points)


# -- knn ------------------------------------------------------------------------------------


def test_knn_progress_counts_the_queries(tri: pdl.Delaunay) -> None:
    calls: list[tuple[int, int]] = []
    pdl.knn(tri, 8, progress=lambda d, t: calls.append((d, t)))
    rising_to_the_total(calls, tri.npoints)
    queries = tri.points[:100_000] + 1e-4
    calls.clear()
    pdl.knn(tri, 8, queries=queries, progress=lambda d, t: calls.append((d, t)))
    rising_to_the_total(calls, len(queries))


def test_knn_progress_counts_the_build_then_the_queries(points: np.ndarray) -> None:
    calls: list[tuple[int, int]] = []
    pdl.knn(points, 4, progress=lambda d, t: calls.append((d, t)))
    rising_to_the_total(calls, 2 * len(points))
    assert any(d <= len(points) for d, _ in calls[:-1])  # the insertions
    assert any(d > len(points) for d, _ in calls[:-1])  # the queries


def test_knn_stopped_by_its_callback_leaves_the_triangulation_intact(
    tri: pdl.Delaunay, points: np.ndarray
) -> None:
    queries = points[:50_000] + 1e-4
    reference = pdl.knn(tri, 6), pdl.knn(tri, 6, queries=queries)
    copy = pdl.Delaunay(points)
    with pytest.raises(Stop):
        pdl.knn(tri, 6, progress=stop_at(0.5))
    with pytest.raises(Stop):
        pdl.knn(tri, 6, queries=queries, progress=stop_at(0.5))
    with pytest.raises(Stop):
        pdl.knn(points, 6, progress=stop_at(0.25))  # during the build
    assert_same_triangulation(tri, copy)
    again = pdl.knn(tri, 6), pdl.knn(tri, 6, queries=queries)
    for (i, d), (i2, d2) in zip(reference, again):
        assert np.array_equal(i, i2) and np.array_equal(d, d2)


KNN = """
points = np.random.default_rng(0).random(({n}, 2))
tri = pdl.Delaunay(points)
call = lambda: pdl.knn({target}, 8)
same = lambda a, b: all(np.array_equal(x, y) for x, y in zip(a, b))
"""


def test_knn_handles_signals_while_it_works() -> None:
    assert signals_handled_during(KNN.format(n=400_000, target="tri")) > 1


def test_knn_ctrl_c_raises_keyboard_interrupt() -> None:
    assert interrupted(KNN.format(n=400_000, target="tri")) == INTERRUPTED
    # From raw points, in the build.
    assert interrupted(KNN.format(n=400_000, target="points"), delay=0.05) == INTERRUPTED


# -- euclidean_mst --------------------------------------------------------------------------


def test_mst_progress_counts_the_tree_edges(tri: pdl.Delaunay, points: np.ndarray) -> None:
    calls: list[tuple[int, int]] = []
    pdl.euclidean_mst(tri, progress=lambda d, t: calls.append((d, t)))
    rising_to_the_total(calls, tri.npoints)
    calls.clear()
    pdl.euclidean_mst(points, progress=lambda d, t: calls.append((d, t)))
    rising_to_the_total(calls, 2 * len(points))


def test_mst_stopped_by_its_callback_leaves_the_triangulation_intact(
    tri: pdl.Delaunay, points: np.ndarray
) -> None:
    reference = pdl.euclidean_mst(tri)
    copy = pdl.Delaunay(points)
    with pytest.raises(Stop):
        pdl.euclidean_mst(tri, progress=stop_at(0.3))
    assert_same_triangulation(tri, copy)
    again = pdl.euclidean_mst(tri)
    assert np.array_equal(again.edges, reference.edges)
    assert np.array_equal(again.lengths, reference.lengths)


MST = """
points = np.random.default_rng(0).random((1_000_000, 2))
tri = pdl.Delaunay(points)
call = lambda: pdl.euclidean_mst(tri)
same = lambda a, b: np.array_equal(a.edges, b.edges) and np.array_equal(a.lengths, b.lengths)
"""


def test_mst_handles_signals_while_it_works() -> None:
    assert signals_handled_during(MST) > 1


def test_mst_ctrl_c_raises_keyboard_interrupt() -> None:
    assert interrupted(MST) == INTERRUPTED


# -- Voronoi.cells --------------------------------------------------------------------------

SQUARE_WITH_HOLE = [
    [[0, 0], [1, 0], [1, 1], [0, 1]],
    [[0.3, 0.3], [0.6, 0.3], [0.6, 0.6], [0.3, 0.6]],
]


def same_cells(a: pdl.VoronoiCells, b: pdl.VoronoiCells) -> bool:
    return np.array_equal(a.areas, b.areas) and all(
        np.array_equal(a.polygon(i), b.polygon(i)) for i in range(0, len(a), 997)
    )


@pytest.mark.parametrize("clip", [(0, 0, 1, 1), SQUARE_WITH_HOLE], ids=["box", "polygon"])
def test_cells_progress_counts_the_cells(tri: pdl.Delaunay, clip: Any) -> None:
    calls: list[tuple[int, int]] = []
    pdl.Voronoi(tri).cells(clip, progress=lambda d, t: calls.append((d, t)))
    rising_to_the_total(calls, tri.npoints * (1 if isinstance(clip, tuple) else 2))


@pytest.mark.parametrize("clip", [(0, 0, 1, 1), SQUARE_WITH_HOLE], ids=["box", "polygon"])
def test_cells_stopped_by_their_callback_leave_the_diagram_intact(
    tri: pdl.Delaunay, clip: Any
) -> None:
    vor = pdl.Voronoi(tri)
    reference = vor.cells(clip)
    for share in (0.3, 0.8):  # for a polygon: cutting to the box, then clipping
        with pytest.raises(Stop):
            vor.cells(clip, progress=stop_at(share))
    assert same_cells(vor.cells(clip), reference)


def test_cells_with_a_collinear_diagram_report_progress() -> None:
    line = np.stack([np.arange(20_000.0), np.zeros(20_000)], axis=1)
    calls: list[tuple[int, int]] = []
    cells = pdl.Voronoi(line).cells((-1, -1, 20_000, 1), progress=lambda d, t: calls.append((d, t)))
    assert calls[-1] == (len(line), len(line))
    assert cells.areas.sum() == pytest.approx(2 * 20_001)


CELLS = """
points = np.random.default_rng(0).random((400_000, 2))
vor = pdl.Voronoi(points)
call = lambda: vor.cells({clip})
def same(a, b):
    return np.array_equal(a.areas, b.areas)
"""


@pytest.mark.parametrize("clip", ["(0, 0, 1, 1)", repr(SQUARE_WITH_HOLE)], ids=["box", "polygon"])
def test_cells_handle_signals_while_they_work(clip: str) -> None:
    assert signals_handled_during(CELLS.format(clip=clip)) > 1


def test_cells_ctrl_c_raises_keyboard_interrupt() -> None:
    assert interrupted(CELLS.format(clip="(0, 0, 1, 1)")) == INTERRUPTED


# -- largest_empty_circle -------------------------------------------------------------------


def test_largest_empty_circle_progress_counts_its_triangles(
    tri: pdl.Delaunay, points: np.ndarray
) -> None:
    calls: list[tuple[int, int]] = []
    pdl.largest_empty_circle(tri, progress=lambda d, t: calls.append((d, t)))
    assert calls[-1] == (tri.npoints, tri.npoints)
    done = [d for d, _ in calls]
    assert done == sorted(done)
    calls.clear()
    pdl.largest_empty_circle(points, progress=lambda d, t: calls.append((d, t)))
    rising_to_the_total(calls, 2 * len(points))


def test_largest_empty_circle_stopped_by_its_callback_leaves_the_triangulation_intact(
    tri: pdl.Delaunay, points: np.ndarray
) -> None:
    reference = pdl.largest_empty_circle(tri)
    copy = pdl.Delaunay(points)
    for target in (tri, points):
        with pytest.raises(Stop):
            pdl.largest_empty_circle(target, progress=stop_at(0.0))
    assert_same_triangulation(tri, copy)
    again = pdl.largest_empty_circle(tri)
    assert np.array_equal(again.center, reference.center) and again.radius == reference.radius


LEC = """
points = np.random.default_rng(0).random((1_000_000, 2))
tri = pdl.Delaunay(points)
call = lambda: pdl.largest_empty_circle(tri)
same = lambda a, b: np.array_equal(a.center, b.center) and a.radius == b.radius
"""


def test_largest_empty_circle_handles_signals_while_it_works() -> None:
    assert signals_handled_during(LEC) > 1


def test_largest_empty_circle_ctrl_c_raises_keyboard_interrupt() -> None:
    assert interrupted(LEC, delay=0.05) == INTERRUPTED


# -- off the main thread ----------------------------------------------------------------------


def test_progress_from_another_thread(tri: pdl.Delaunay) -> None:
    """Signals reach only the main thread: elsewhere the callback still reports and stops."""
    import threading

    outcome: dict[str, Any] = {}

    def work() -> None:
        calls: list[tuple[int, int]] = []
        outcome["knn"] = pdl.knn(tri, 3, progress=lambda d, t: calls.append((d, t)))
        outcome["calls"] = calls
        try:
            pdl.euclidean_mst(tri, progress=stop_at(0.5))
        except Stop:
            outcome["stopped"] = True

    thread = threading.Thread(target=work)
    thread.start()
    thread.join()
    rising_to_the_total(outcome["calls"], tri.npoints)
    assert outcome["stopped"]
    assert np.array_equal(outcome["knn"][0], pdl.knn(tri, 3)[0])
