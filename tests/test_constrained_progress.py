"""Progress reports and interruption of the constrained pipeline: ConstrainedDelaunay, refine and
the polygon batch with refinement."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

import pydelaunay as pdl
from cdt_helpers import assert_same_cdt
from signal_helpers import INTERRUPTED, interrupted, signals_handled_during

SQUARE = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], dtype=float)
RING = [[0, 1], [1, 2], [2, 3], [3, 0]]


class Stop(Exception):
    pass


def ring_input(n: int, seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """n random points inside the unit square, and a ring of 4 segments around them."""
    points = np.concatenate([SQUARE, np.random.default_rng(seed).random((n, 2)) * 0.98 + 0.01])
    return points, np.array(RING)


def test_constructor_reports_points_then_segments_ending_at_the_total() -> None:
    # A 600 x 500 grid, with segments between neighbours along its rows (no crossings).
    x, y = np.meshgrid(np.arange(600.0), np.arange(500.0))
    points = np.stack([x.ravel(), y.ravel()], axis=1)
    m = len(points)
    starts = np.arange(0, m - 1, 2)
    starts = starts[starts % 600 != 599][:20_000]
    segments = np.stack([starts, starts + 1], axis=1)
    calls: list[tuple[int, int]] = []
    pdl.ConstrainedDelaunay(points, segments, progress=lambda d, t: calls.append((d, t)))
    total = m + len(segments)
    assert calls[-1] == (total, total)
    assert len(calls) > 4  # points every 65,536, segments every 4,096
    assert all(t == total for _, t in calls)
    done = [d for d, _ in calls]
    assert done == sorted(done)


def test_refine_reports_added_points_against_its_estimate() -> None:
    cdt = pdl.ConstrainedDelaunay(SQUARE, RING)
    calls: list[tuple[int, int]] = []
    mesh = cdt.refine(max_area=2e-5, progress=lambda d, t: calls.append((d, t)))
    done = [d for d, _ in calls]
    assert done == sorted(done) and len(calls) > 3
    assert calls[-1][0] == calls[-1][1]
    # The estimate (lattice points over the domain) is within a factor 2 of the mesh's size.
    inputs = len(SQUARE) + len(RING)
    estimate = max(t for _, t in calls[:-1]) - inputs
    added = mesh.npoints - len(SQUARE)
    assert added / 2 < estimate < 2 * added


def test_a_raising_callback_stops_refine_and_leaves_the_mesh_as_it_was() -> None:
    points, segments = ring_input(2000, seed=1)
    cdt = pdl.ConstrainedDelaunay(points, segments)
    before = (cdt.points.copy(), cdt.simplices.copy(), cdt.constraint_edges.copy())

    def stop(done: int, total: int) -> None:
        if done > len(points) + len(segments):
            raise Stop

    with pytest.raises(Stop):
        cdt.refine(max_area=1e-6, progress=stop)
    assert np.array_equal(cdt.points, before[0])
    assert np.array_equal(cdt.simplices, before[1])
    assert np.array_equal(cdt.constraint_edges, before[2])
    # And it goes on working: the same mesh as never having been interrupted.
    fresh = pdl.ConstrainedDelaunay(points, segments)
    assert_same_cdt(cdt.refine(max_area=1e-4), fresh.refine(max_area=1e-4))


def test_lloyd_smoothing_polls_and_stops_on_a_raising_callback() -> None:
    cdt = pdl.ConstrainedDelaunay(SQUARE, RING)
    calls: list[tuple[int, int]] = []
    cdt.refine(max_area=1e-5, progress=lambda done, total: calls.append((done, total)))
    mesher_calls = len(calls)
    calls.clear()
    smooth = cdt.refine(max_area=1e-5, lloyd_iterations=3, progress=lambda *a: calls.append(a))
    # The mesher's polls, then Lloyd's: one per 1024 vertices moving (at first, nearly all).
    assert len(calls) >= mesher_calls + smooth.npoints // 1024

    def stop_in_lloyd(done: int, total: int) -> None:
        calls.append((done, total))
        if len(calls) > mesher_calls + 2:
            raise Stop

    calls.clear()
    with pytest.raises(Stop):
        cdt.refine(max_area=1e-5, lloyd_iterations=3, progress=stop_in_lloyd)
    assert len(calls) == mesher_calls + 3
    assert_same_cdt(cdt.refine(max_area=1e-5, lloyd_iterations=3), smooth)


def test_a_raising_callback_stops_the_constructor() -> None:
    points, segments = ring_input(200_000, seed=2)

    def stop(done: int, total: int) -> None:
        raise Stop

    with pytest.raises(Stop):
        pdl.ConstrainedDelaunay(points, segments, progress=stop)


def test_progress_true_reports_on_stderr(capsys: pytest.CaptureFixture[str]) -> None:
    pdl.ConstrainedDelaunay(SQUARE, RING).refine(max_area=1e-4, progress=True)
    assert "refine" in capsys.readouterr().err


# Each defines call() (the long call, returning its triangles) and same(a, b) for
# tests/signal_helpers.py.
SETUP = """
import warnings
warnings.simplefilter("ignore")
square = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], dtype=float)
ring = [[0, 1], [1, 2], [2, 3], [3, 0]]
same = np.array_equal
"""
CALLS = {
    "constructor": """
points = np.random.default_rng(0).random((2_000_000, 2))
def call():
    return pdl.ConstrainedDelaunay(points, [[0, 1], [2, 3]]).simplices
""",
    "refine": """
cdt = pdl.ConstrainedDelaunay(square, ring)
def call():
    return cdt.refine(max_area=1e-6).simplices
""",
    "lloyd": """
cdt = pdl.ConstrainedDelaunay(square, ring).refine(max_area=2e-6)
def call():
    return cdt.refine(max_area=2e-6, lloyd_iterations=20).simplices
""",
    "polygon batch": """
polygons = [square + k for k in range(4)]
def call():
    return pdl.triangulate_many_polygons(polygons, max_area=2e-6, workers=2).simplices
""",
    # Polygons with region seeds are triangulated one by one: on threads, whose cores poll a
    # flag the main thread sets, or with one worker on the main thread, whose core polls.
    "seeded polygon batch": """
polygons = [square + k for k in range(4)]
seeds = [[[k + 0.5, 0.5, 1.0, 2e-6]] for k in range(4)]
def call():
    return pdl.triangulate_many_polygons(polygons, regions=seeds, min_angle=20, workers=2).simplices
""",
    "seeded polygon batch, one worker": """
polygons = [square + k for k in range(2)]
seeds = [[[k + 0.5, 0.5, 1.0, 2e-6]] for k in range(2)]
def call():
    return pdl.triangulate_many_polygons(polygons, regions=seeds, min_angle=20, workers=1).simplices
""",
}


@pytest.mark.parametrize("name", list(CALLS))
def test_signals_are_handled_while_the_pipeline_works(name: str) -> None:
    assert signals_handled_during(SETUP + CALLS[name]) >= 5


@pytest.mark.parametrize("name", list(CALLS))
def test_ctrl_c_raises_keyboard_interrupt_and_leaves_things_as_they_were(name: str) -> None:
    # Lloyd's Ctrl-C comes after the mesher's second or so.
    delay = 2.0 if name == "lloyd" else 0.3
    assert interrupted(SETUP + CALLS[name], delay=delay) == INTERRUPTED


def test_an_interrupted_polygon_batch_can_run_again() -> None:
    polygons = [SQUARE + k for k in range(6)]

    def stop(done: int, total: int) -> None:
        raise Stop

    with pytest.raises(Stop):
        pdl.triangulate_many_polygons(polygons, max_area=1e-3, workers=2, progress=stop)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        batch = pdl.triangulate_many_polygons(polygons, max_area=1e-3, workers=2)
    single = pdl.triangulate_polygon(SQUARE).refine(max_area=1e-3)
    for mesh in batch:
        assert mesh.nsimplex == single.nsimplex
