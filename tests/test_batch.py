"""Batch triangulation: triangulate_many, iter_triangulate_many, triangulate_many_polygons."""

from __future__ import annotations

import pickle
import subprocess
import sys
from collections.abc import Iterator

import numpy as np
import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st

import pydelaunay as pdl
from conftest import DEGENERATE_CORPUS, assert_same_triangulation

PER_SET = ("points", "simplices", "neighbors", "vertex_of_point", "hull_vertices", "edges")


def random_sets(count: int, seed: int = 0, sizes: tuple[int, int] = (0, 60)) -> list[np.ndarray]:
    rng = np.random.default_rng(seed)
    return [rng.random((int(n), 2)) for n in rng.integers(*sizes, size=count)]


def degenerate_sets() -> list[np.ndarray]:
    """The shared corpus, and small degenerate sets mixed in between random ones."""
    corpus = [make() for make in DEGENERATE_CORPUS.values()]
    small = [
        np.empty((0, 2)),
        np.array([[1.0, 2.0]]),
        np.array([[1.0, 2.0], [1.0, 2.0]]),
        np.array([[0.0, 0.0], [3.0, 1.0]]),
        np.array([[0.0, 0.0], [1.0, 1.0], [2.0, 2.0], [1.0, 1.0]]),
        np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [1.0, 0.0], [0.0, 0.0]]),
    ]
    return [s for pair in zip(corpus + small, random_sets(len(corpus) + len(small))) for s in pair]


def assert_matches_single(res: pdl.DelaunayBatch, sets: list[np.ndarray]) -> None:
    """Every set of the batch is what pdl.Delaunay gives alone, arrays and row order."""
    assert len(res) == len(sets)
    for k, points in enumerate(sets):
        assert_same_triangulation(res[k], pdl.Delaunay(points))
    # and the flat arrays are the per-set arrays, concatenated
    singles = [pdl.Delaunay(p) for p in sets]
    np.testing.assert_array_equal(
        res.simplex_offsets, np.cumsum([0] + [t.nsimplex for t in singles])
    )
    for name in ("simplices", "neighbors"):
        flat = np.concatenate([np.empty((0, 3))] + [getattr(t, name) for t in singles])
        np.testing.assert_array_equal(getattr(res, name), flat, err_msg=name)
    np.testing.assert_array_equal(res.dimensions, [t.dimension for t in singles])


def ragged(sets: list[np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    offsets = np.cumsum([0] + [len(s) for s in sets])
    return np.concatenate(sets).reshape(-1, 2), offsets


# -- identical to single triangulations, for every input form and worker count -----------------


@pytest.mark.parametrize("workers", [1, 2, 3, None])
def test_list_input_matches_delaunay_per_set(workers: int | None) -> None:
    sets = degenerate_sets()
    assert_matches_single(pdl.triangulate_many(sets, workers=workers), sets)


@pytest.mark.parametrize("workers", [1, 2, 3])
def test_ragged_input_matches_delaunay_per_set(workers: int) -> None:
    sets = random_sets(300, seed=1)
    points, offsets = ragged(sets)
    res = pdl.triangulate_many((points, offsets), workers=workers)
    assert_matches_single(res, sets)
    assert np.shares_memory(res.points, points)  # already C-contiguous float64: no copy
    assert_matches_single(pdl.triangulate_many(points, offsets, workers=workers), sets)


def test_ragged_offsets_need_not_start_at_zero() -> None:
    sets = random_sets(20, seed=2)
    points, offsets = ragged(sets)
    res = pdl.triangulate_many(points, offsets[5:12])
    assert_matches_single(res, sets[5:11])


def test_uniform_3d_array_and_generator_inputs() -> None:
    cube = np.random.default_rng(3).random((40, 15, 2))
    assert_matches_single(pdl.triangulate_many(cube, workers=2), list(cube))
    sets = random_sets(57, seed=4)
    res = pdl.triangulate_many((s for s in sets), chunk_size=10, workers=3)
    assert_matches_single(res, sets)


def test_integer_and_nested_list_input() -> None:
    sets = [[[0, 0], [2, 0], [0, 2], [2, 2]], [(0, 0), (1, 0), (0, 1)], []]
    assert_matches_single(
        pdl.triangulate_many(sets), [np.asarray(s, float).reshape(-1, 2) for s in sets]
    )


def test_results_do_not_depend_on_workers() -> None:
    points, offsets = ragged(random_sets(2000, seed=5, sizes=(0, 30)))
    one = pdl.triangulate_many(points, offsets, workers=1)
    for workers in (2, 3, 7):
        other = pdl.triangulate_many(points, offsets, workers=workers)
        for name in pdl.DelaunayBatch._arrays:
            np.testing.assert_array_equal(getattr(one, name), getattr(other, name), err_msg=name)


def test_a_large_set_among_small_ones() -> None:
    sets = [*random_sets(5, seed=6), np.random.default_rng(7).random((70_000, 2)), *random_sets(5)]
    res = pdl.triangulate_many(sets, workers=2)
    for k in (0, 5, 10):
        assert_same_triangulation(res[k], pdl.Delaunay(sets[k]))


def test_empty_batch() -> None:
    for empty in ([], iter([])):
        res = pdl.triangulate_many(empty)
        assert len(res) == 0 and res.simplices.shape == (0, 3) and list(res.simplex_offsets) == [0]


def test_members_are_full_delaunay_objects() -> None:
    sets = random_sets(5, seed=8, sizes=(20, 40))
    res = pdl.triangulate_many(sets)
    rng = np.random.default_rng(9)
    for k, points in enumerate(sets):
        alone, member = pdl.Delaunay(points), res[k]
        assert isinstance(member, pdl.Delaunay)
        xi = rng.random((50, 2)) * 1.4 - 0.2
        np.testing.assert_array_equal(member.find_simplex(xi), alone.find_simplex(xi))
        np.testing.assert_array_equal(member.nearest_vertex(xi), alone.nearest_vertex(xi))
        np.testing.assert_array_equal(member.circumcenters, alone.circumcenters)
        for a, b in zip(member.vertex_neighbor_vertices, alone.vertex_neighbor_vertices):
            np.testing.assert_array_equal(a, b)
        member.insert([[0.5, 0.5]])
        alone.insert([[0.5, 0.5]])
        assert_same_triangulation(member, alone)
    assert res[-1].npoints == len(sets[-1])
    with pytest.raises(IndexError, match="set index 5 out of range for a batch of 5"):
        res[5]
    assert [t.npoints for t in res] == [len(s) for s in sets]


def test_members_are_views_into_the_batch_until_they_change() -> None:
    sets = random_sets(4, seed=10, sizes=(20, 40))
    res = pdl.triangulate_many(sets)
    member = res[2]
    assert type(member) is pdl.Delaunay
    for name in ("points", "vertex_of_point", "simplices", "neighbors"):
        assert np.shares_memory(getattr(member, name), getattr(res, name)), name
    assert member._built_core is None  # built on the first query
    member.find_simplex([[0.5, 0.5]])
    assert member._built_core is not None
    member.insert([[0.5, 0.25]])
    assert not np.shares_memory(member.simplices, res.simplices)
    assert_same_triangulation(res[2], pdl.Delaunay(sets[2]))


def test_flat_arrays_are_read_only() -> None:
    res = pdl.triangulate_many(random_sets(3))
    for name in ("simplices", "neighbors", "simplex_offsets", "points"):
        with pytest.raises(ValueError, match="read-only"):
            getattr(res, name)[0] = 0


@settings(max_examples=25, deadline=None)
@given(
    st.lists(
        st.lists(
            st.tuples(st.integers(-3, 3), st.integers(-3, 3)).map(
                lambda p: [float(p[0]), float(p[1])]
            ),
            max_size=12,
        ),
        max_size=12,
    ),
    st.integers(1, 3),
)
def test_random_degenerate_batches(sets: list[list[list[float]]], workers: int) -> None:
    arrays = [np.array(s, dtype=np.float64).reshape(-1, 2) for s in sets]
    assert_matches_single(pdl.triangulate_many(arrays, workers=workers), arrays)


# -- errors ------------------------------------------------------------------------------------


BAD_SETS = [
    ([[0.0, 0.0], [1.0, float("nan")]], "sets[1] has a non-finite coordinate (nan) at row 1"),
    ([[0.0, 0.0], [float("-inf"), 1.0]], "sets[1] has a non-finite coordinate (-inf) at row 1"),
    (np.zeros((4, 3)), r"sets[1] must have shape (n, 2), got shape (4, 3)"),
    ([[0, 0], ["a", "b"]], "sets[1] must be a real-valued array of shape (n, 2); got non-numeric"),
    ([[0, 0], [1, 2, 3]], "sets[1] must be a real-valued array of shape (n, 2); got a ragged"),
    ([[0j, 1], [1, 0]], "sets[1] must be a real-valued array of shape (n, 2); got complex"),
]


@pytest.mark.parametrize(("bad", "message"), BAD_SETS)
def test_a_bad_set_raises_naming_its_index_and_row(bad: object, message: str) -> None:
    good = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]]
    with pytest.raises(ValueError) as info:
        pdl.triangulate_many([good, bad, good])
    assert str(info.value).startswith(message)


@pytest.mark.parametrize(("bad", "message"), BAD_SETS)
def test_collected_errors_keep_every_other_result(bad: object, message: str) -> None:
    sets = random_sets(7, seed=10, sizes=(3, 30))
    given = [*sets[:1], bad, *sets[1:4], bad, *sets[4:]]
    res = pdl.triangulate_many(given, errors="collect", workers=2)
    assert sorted(res.errors) == [1, 5]
    assert res.errors[1].startswith(message)
    assert res.errors[5].startswith(message.replace("sets[1]", "sets[5]"))
    np.testing.assert_array_equal(res.ok, [k not in (1, 5) for k in range(9)])
    good = [k for k in range(9) if k not in (1, 5)]
    for k, points in zip(good, sets):
        assert_same_triangulation(res[k], pdl.Delaunay(points))
    with pytest.raises(ValueError, match=r"set 5 has no result: sets\[5\]"):
        res[5]
    assert list(res)[1] is None
    assert res.dimensions[1] == -1 and np.diff(res.simplex_offsets)[[1, 5]].tolist() == [0, 0]


def test_ragged_nan_names_the_set_and_its_row() -> None:
    sets = random_sets(10, seed=11, sizes=(5, 10))
    sets[6][3, 1] = np.nan
    points, offsets = ragged(sets)
    with pytest.raises(
        ValueError, match=r"^sets\[6\] has a non-finite coordinate \(nan\) at row 3$"
    ):
        pdl.triangulate_many(points, offsets)
    res = pdl.triangulate_many(points, offsets, errors="collect")
    assert list(res.errors) == [6]
    assert (res.vertex_of_point[offsets[6] : offsets[7]] == -1).all()
    assert_same_triangulation(res[7], pdl.Delaunay(sets[7]))


def test_stream_errors_use_stream_indices() -> None:
    sets: list[object] = list(random_sets(25, seed=12, sizes=(3, 10)))
    sets[17] = [[0, float("nan")]]
    with pytest.raises(ValueError, match=r"^sets\[17\] has a non-finite"):
        pdl.triangulate_many(iter(sets), chunk_size=5)
    chunks = list(pdl.iter_triangulate_many(iter(sets), chunk_size=5, errors="collect"))
    assert [c.errors for c in chunks[:3]] == [{}, {}, {}]
    assert list(chunks[3].errors) == [17] and chunks[3].start == 15
    assert chunks[3].ok.tolist() == [True, True, False, True, True]
    whole = pdl.triangulate_many(iter(sets), chunk_size=5, errors="collect")
    assert list(whole.errors) == [17] and whole.ok.sum() == 24


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"workers": 0}, "workers must be a positive integer or None, got 0"),
        ({"workers": 1.5}, "workers must be a positive integer or None, got 1.5"),
        ({"errors": "ignore"}, "errors must be 'raise' or 'collect', not 'ignore'"),
    ],
)
def test_bad_arguments(kwargs: dict[str, object], message: str) -> None:
    with pytest.raises(ValueError, match=f"^{message}$".replace("(", r"\(").replace(")", r"\)")):
        pdl.triangulate_many([[[0, 0]]], **kwargs)  # type: ignore[arg-type]


@pytest.mark.parametrize(
    ("offsets", "message"),
    [
        (np.array([0, 3, 2, 5]), r"offsets must not decrease, but offsets\[2\] < offsets\[1\]"),
        (np.array([0, 6]), r"offsets must lie in \[0, 5\] \(len\(points\)\), got 0 .. 6"),
        (np.array([-1, 2]), r"offsets must lie in \[0, 5\]"),
        (
            np.array([[0, 5]]),
            r"offsets must be a 1-D integer array of shape \(s \+ 1,\), got int64",
        ),
        (np.array([0.0, 5.0]), r"offsets must be a 1-D integer array .* got float64"),
        (np.array([], dtype=int), r"offsets must be a 1-D integer array"),
    ],
)
def test_bad_offsets(offsets: np.ndarray, message: str) -> None:
    with pytest.raises(ValueError, match=message):
        pdl.triangulate_many(np.zeros((5, 2)), offsets)


def test_bad_ragged_points_and_inputs() -> None:
    with pytest.raises(ValueError, match=r"points must have shape \(N, 2\), got shape \(5, 3\)"):
        pdl.triangulate_many(np.zeros((5, 3)), [0, 5])
    with pytest.raises(ValueError, match="points must be a real-valued array of shape"):
        pdl.triangulate_many(np.array([["a", "b"]]), [0, 1])
    with pytest.raises(
        ValueError, match=r"sets must have shape \(s, n, 2\), got shape \(2, 3, 4\)"
    ):
        pdl.triangulate_many(np.zeros((2, 3, 4)))
    with pytest.raises(ValueError, match=r"sets must be a sequence of .* not int"):
        pdl.triangulate_many(5)
    with pytest.raises(ValueError, match="chunk_size must be at least 1, got 0"):
        pdl.triangulate_many(iter([]), chunk_size=0)
    with pytest.raises(ValueError, match="chunk_size must be at least 1, got -3"):
        pdl.iter_triangulate_many(iter([]), chunk_size=-3)  # at the call, not the first chunk


# -- streaming -----------------------------------------------------------------------------------


class CountingStream:
    """An iterator of point sets that records how many have been taken from it."""

    def __init__(self, count: int) -> None:
        self.taken, self.count = 0, count

    def __iter__(self) -> Iterator[np.ndarray]:
        while self.taken < self.count:
            self.taken += 1
            yield np.random.default_rng(self.taken).random((20, 2))


def test_streaming_reads_one_chunk_ahead_at_most() -> None:
    stream = CountingStream(95)
    seen = []
    for chunk in pdl.iter_triangulate_many(stream, chunk_size=10, workers=2):
        # the chunk just yielded is the last one read: nothing beyond it has been consumed
        assert stream.taken == chunk.start + len(chunk)
        seen.append(len(chunk))
        first = chunk[0]
        assert_same_triangulation(
            first, pdl.Delaunay(np.random.default_rng(chunk.start + 1).random((20, 2)))
        )
    assert seen == [10] * 9 + [5]


def test_concatenated_chunks_equal_one_batch() -> None:
    sets = random_sets(33, seed=13)
    chunks = list(pdl.iter_triangulate_many(iter(sets), chunk_size=7))
    whole = pdl.DelaunayBatch.concatenate(chunks)
    one = pdl.triangulate_many(sets)
    for name in pdl.DelaunayBatch._arrays:
        np.testing.assert_array_equal(getattr(whole, name), getattr(one, name), err_msg=name)
    with pytest.raises(ValueError, match="batches must hold at least one batch"):
        pdl.DelaunayBatch.concatenate([])


@pytest.mark.parametrize("bounds", [(0, 40), (5, 17), (-9, None), (30, 12), (None, None)])
def test_slices_are_batches_of_their_sets(bounds: tuple[int | None, int | None]) -> None:
    sets = random_sets(40, seed=15)
    sets[8] = np.array([[0.0, np.nan]])
    sets[20] = np.array([[1.0, 2.0, 3.0]])
    res = pdl.triangulate_many(sets, errors="collect")
    s = slice(*bounds)
    part = res[s]
    a, b, _ = s.indices(len(sets))
    assert len(part) == max(b - a, 0) and part.start == a
    assert part.errors == {k: m for k, m in res.errors.items() if a <= k < b}
    ok = [k for k in range(a, b) if k not in res.errors]
    b = max(a, b)
    so, po = res.simplex_offsets, res.point_offsets
    np.testing.assert_array_equal(part.simplex_offsets, so[a : b + 1] - so[a])
    np.testing.assert_array_equal(part.point_offsets, po[a : b + 1] - po[a])
    np.testing.assert_array_equal(part.simplices, res.simplices[so[a] : so[b]])
    np.testing.assert_array_equal(part.vertex_of_point, res.vertex_of_point[po[a] : po[b]])
    np.testing.assert_array_equal(part.dimensions, res.dimensions[a:b])
    for k in ok:
        assert_same_triangulation(part[k - a], pdl.Delaunay(sets[k]))
    assert np.shares_memory(part.simplices, res.simplices) or len(part.simplices) == 0
    assert part.simplices.flags.writeable is False
    back = pickle.loads(pickle.dumps(part))
    for name in pdl.DelaunayBatch._arrays:
        np.testing.assert_array_equal(getattr(back, name), getattr(part, name), err_msg=name)


def test_slices_put_back_together_are_the_batch() -> None:
    sets = random_sets(30, seed=16)
    res = pdl.triangulate_many(sets)
    whole = pdl.DelaunayBatch.concatenate([res[:7], res[7:7], res[7:19], res[19:]])
    for name in pdl.DelaunayBatch._arrays:
        np.testing.assert_array_equal(getattr(whole, name), getattr(res, name), err_msg=name)
    with pytest.raises(ValueError, match=r"a batch slice must be contiguous \(step 1, not 2\)"):
        res[::2]


# -- pickling, progress, interruption ------------------------------------------------------------


def test_batches_and_members_pickle() -> None:
    sets = random_sets(50, seed=14)
    sets[3] = np.array([[0.0, np.nan]])
    res = pdl.triangulate_many(sets, errors="collect")
    data = pickle.dumps(res, protocol=5)
    back = pickle.loads(data)
    for name in pdl.DelaunayBatch._arrays:
        np.testing.assert_array_equal(getattr(back, name), getattr(res, name), err_msg=name)
    assert back.errors == res.errors and back.start == res.start
    assert back.simplices.flags.writeable is False
    # compact: the flat arrays and little else
    nbytes = sum(getattr(res, name).nbytes for name in pdl.DelaunayBatch._arrays)
    assert len(data) < nbytes + 2000
    member = pickle.loads(pickle.dumps(res[7]))
    assert_same_triangulation(member, pdl.Delaunay(sets[7]))


def test_progress_callback_counts_sets() -> None:
    calls: list[tuple[int, int]] = []
    pdl.triangulate_many(random_sets(200), progress=lambda d, t: calls.append((d, t)))
    assert calls[-1] == (200, 200)
    assert all(t == 200 for _, t in calls)
    assert [d for d, _ in calls] == sorted(d for d, _ in calls)


def test_progress_true_reports_on_stderr(capsys: pytest.CaptureFixture[str]) -> None:
    pdl.triangulate_many(random_sets(20), progress=True)
    assert "triangulate_many" in capsys.readouterr().err
    list(pdl.iter_triangulate_many(iter(random_sets(20)), chunk_size=8, progress=True))
    assert "triangulate_many" in capsys.readouterr().err


def test_stream_progress_runs_across_chunks() -> None:
    calls: list[int] = []
    list(
        pdl.iter_triangulate_many(
            iter(random_sets(25)), chunk_size=10, progress=lambda d, t: calls.append(d)
        )
    )
    assert calls[-1] == 25 and calls == sorted(calls) and 10 in calls and 20 in calls


def test_an_exception_from_progress_stops_the_batch() -> None:
    class Stop(Exception):
        pass

    def stop(done: int, total: int) -> None:
        raise Stop

    sets = [np.random.default_rng(k).random((2000, 2)) for k in range(400)]
    with pytest.raises(Stop):
        pdl.triangulate_many(sets, progress=stop, workers=2)


CTRL_C = """
import os, signal, threading, time
import numpy as np, pydelaunay as pdl
points = np.random.default_rng(0).random((8_000_000, 2))  # seconds of work
offsets = np.arange(0, len(points) + 1, 100)
threads = threading.active_count()
os_threads = len(os.listdir(f"/proc/{os.getpid()}/task"))  # numpy's BLAS may have its own
def interrupt():
    time.sleep(0.5)
    global sent
    sent = time.monotonic()
    os.kill(os.getpid(), signal.SIGINT)
threading.Thread(target=interrupt).start()
try:
    pdl.triangulate_many(points, offsets, workers=2)
except KeyboardInterrupt:
    print("interrupted", round(time.monotonic() - sent, 3))
time.sleep(0.1)
print("threads", threading.active_count() - threads)
print("os_threads", len(os.listdir(f"/proc/{os.getpid()}/task")) - os_threads)
"""


def test_ctrl_c_stops_the_batch_and_joins_the_pool() -> None:
    result = subprocess.run(
        [sys.executable, "-c", CTRL_C], capture_output=True, text=True, timeout=300
    )
    lines = result.stdout.split("\n")
    assert lines[0].startswith("interrupted"), result.stdout + result.stderr
    # Stopped well within a second of the signal (not after the seconds the batch takes).
    assert float(lines[0].split()[1]) < 2.0
    assert lines[1] == "threads 0"
    # No worker thread survives.
    assert lines[2] == "os_threads 0", result.stdout


# -- polygons ------------------------------------------------------------------------------------

SQUARE = [[0.0, 0.0], [4.0, 0.0], [4.0, 4.0], [0.0, 4.0]]
HOLE = [[1.0, 1.0], [2.0, 1.0], [2.0, 2.0], [1.0, 2.0]]
STAR = [
    [np.cos(a) * r, np.sin(a) * r]
    for a, r in zip(np.linspace(0, 2 * np.pi, 16, endpoint=False), [3, 1] * 8)
]


def polygon_inputs() -> list[object]:
    return [
        SQUARE,
        (SQUARE, [HOLE]),
        shapely.Polygon(SQUARE, [HOLE]).buffer(0.5),
        shapely.MultiPolygon(
            [shapely.Polygon(STAR), shapely.Polygon(np.array(SQUARE) + 10, [np.array(HOLE) + 10])]
        ),
        [*STAR, STAR[0]],  # closed ring
        [[0, 0], [2, 0], [2, 2], [1, -1], [0, 2]],  # self-crossing: split
    ]


def single_polygon(polygon: object, **kwargs: object) -> pdl.ConstrainedDelaunay:
    from pydelaunay._polygons import polygon_parts

    exterior, holes = polygon_parts(polygon)
    return pdl.triangulate_polygon(exterior, holes, **kwargs)  # type: ignore[arg-type]


@pytest.mark.parametrize("workers", [1, 2, 3])
def test_polygon_batch_matches_triangulate_polygon(workers: int) -> None:
    polygons = polygon_inputs()
    res = pdl.triangulate_many_polygons(polygons, workers=workers)
    assert len(res) == len(polygons)
    for k, polygon in enumerate(polygons):
        alone, mesh = single_polygon(polygon), res[k]
        for name in ("points", "simplices", "neighbors", "is_constrained", "vertex_of_point"):
            np.testing.assert_array_equal(getattr(mesh, name), getattr(alone, name), err_msg=name)
        np.testing.assert_allclose(mesh.areas, alone.areas)
        assert mesh.refinement_complete


@pytest.mark.parametrize("conforming", ["delaunay", "gabriel"])
def test_polygon_batch_conforming_matches_triangulate_polygon(conforming: str) -> None:
    # A thin hole: its long edge is no Delaunay edge (the vertices beside it crowd every
    # circle through its ends), so both kinds of conforming split it.
    thin_hole = ([[0, 0], [10, 0], [10, 10], [0, 10]], [[[1, 5], [9, 5], [5, 5.2]]])
    polygons = [*polygon_inputs(), thin_hole]
    res = pdl.triangulate_many_polygons(polygons, conforming=conforming, workers=2)  # type: ignore[arg-type]
    added = 0
    for k, polygon in enumerate(polygons):
        alone, mesh = single_polygon(polygon, conforming=conforming), res[k]
        for name in ("points", "simplices", "neighbors", "is_constrained", "vertex_of_point"):
            np.testing.assert_array_equal(getattr(mesh, name), getattr(alone, name), err_msg=name)
        added += len(mesh.points) - len(single_polygon(polygon).points)
    assert added > 0  # the inputs do need splitting


def test_polygon_batch_conforming_warns_naming_the_polygons_cut_short() -> None:
    # 18 degrees between two edges: Gabriel splitting stops where doubles run out (as for one
    # ConstrainedDelaunay).
    square = [[0, 0], [3, 0], [3, 3], [0, 3]]
    sharp = [[3.0, 0.0], [0.0, 1.0], [0.0, 2.0]]
    with pytest.warns(UserWarning, match=r"could not be split further .* in polygons \[1, 2\]"):
        res = pdl.triangulate_many_polygons([square, sharp, sharp], conforming="gabriel")
    with pytest.warns(UserWarning, match="could not be split further"):
        alone = pdl.triangulate_polygon(sharp, conforming="gabriel")
    np.testing.assert_array_equal(res[2].simplices, alone.simplices)


def test_polygon_batch_refinement_matches_refine() -> None:
    polygons = polygon_inputs()[:4]
    res = pdl.triangulate_many_polygons(polygons, min_angle=20, max_area=0.3, workers=2)
    for k, polygon in enumerate(polygons):
        alone = single_polygon(polygon).refine(20, 0.3)
        np.testing.assert_array_equal(res[k].points, alone.points)
        np.testing.assert_array_equal(res[k].simplices, alone.simplices)
        assert res[k].areas.max() <= 0.3 and res[k].refinement_complete
        assert pdl.ConstrainedDelaunay.smallest_angle.fget(alone) >= 20  # type: ignore[attr-defined]


def test_polygon_errors_raise_or_collect() -> None:
    crossing = [[0, 0], [1, 1], [1, 0], [0, 1]]
    polygons = [SQUARE, crossing, [[0, 0], [1, np.nan], [1, 1]], [[0, 0], [1, 1]], (SQUARE, [HOLE])]
    with pytest.raises(
        ValueError, match=r"^polygons\[2\]: exterior has a non-finite coordinate \(nan\) at row 1$"
    ):
        pdl.triangulate_many_polygons(polygons)
    with pytest.raises(
        pdl.IntersectingConstraintsError,
        match=r"^polygons\[1\]: segments 0 and 2 cross or overlap at \(0.5, 0.5\)$",
    ):
        pdl.triangulate_many_polygons(polygons[:2], on_intersection="raise")
    res = pdl.triangulate_many_polygons(polygons, on_intersection="raise", errors="collect")
    assert res.errors == {
        1: "polygons[1]: segments 0 and 2 cross or overlap at (0.5, 0.5)",
        2: "polygons[2]: exterior has a non-finite coordinate (nan) at row 1",
        3: "polygons[3]: exterior must have at least 3 distinct points, got 2",
    }
    assert res.ok.tolist() == [True, False, False, False, True]
    np.testing.assert_array_equal(res[4].simplices, single_polygon(polygons[4]).simplices)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"on_intersection": "ignore"}, "on_intersection must be 'split' or 'raise', not 'ignore'"),
        ({"conforming": "yes"}, "conforming must be None, 'delaunay' or 'gabriel', not 'yes'"),
        ({"min_angle": 70}, r"min_angle must be in \(0, 60\) degrees, got 70"),
        ({"max_area": -1}, "max_area must be a positive finite number, got -1"),
        ({"workers": -2}, "workers must be a positive integer or None, got -2"),
    ],
)
def test_bad_polygon_arguments(kwargs: dict[str, object], message: str) -> None:
    with pytest.raises(ValueError, match=message):
        pdl.triangulate_many_polygons([SQUARE], **kwargs)  # type: ignore[arg-type]


def test_polygon_batch_slices() -> None:
    polygons = polygon_inputs()
    res = pdl.triangulate_many_polygons(polygons)
    part = res[2:5]
    assert len(part) == 3 and part.start == 2
    for k in range(3):
        for name in ("points", "simplices", "neighbors", "is_constrained", "vertex_of_point"):
            np.testing.assert_array_equal(
                getattr(part[k], name), getattr(res[k + 2], name), err_msg=name
            )
        assert part[k].refinement_complete == res[k + 2].refinement_complete
    whole = pdl.PolygonBatch.concatenate([res[:2], part, res[5:]])
    for name in pdl.PolygonBatch._arrays:
        np.testing.assert_array_equal(getattr(whole, name), getattr(res, name), err_msg=name)


def test_polygon_batches_pickle() -> None:
    res = pdl.triangulate_many_polygons(polygon_inputs())
    back = pickle.loads(pickle.dumps(res))
    for name in pdl.PolygonBatch._arrays:
        np.testing.assert_array_equal(getattr(back, name), getattr(res, name), err_msg=name)
    assert repr(back[1]).startswith("PolygonMesh(")


def test_the_gil_is_released_while_the_batch_runs() -> None:
    import threading

    ticks = 0
    done = threading.Event()

    def count() -> None:
        nonlocal ticks
        while not done.is_set():
            ticks += 1

    points, offsets = ragged(random_sets(4000, seed=15, sizes=(50, 100)))
    counter = threading.Thread(target=count)
    counter.start()
    before = ticks
    try:
        res = pdl.triangulate_many(points, offsets, workers=1)
    finally:
        done.set()
        counter.join()
    assert len(res) == 4000
    assert ticks - before > 1000  # the other thread ran Python code meanwhile


@pytest.mark.parametrize(
    ("kind", "error"),
    [
        ("value", ValueError),
        ("cgal", pdl.CGALError),
        ("memory", MemoryError),
        ("intersection", pdl.IntersectingConstraintsError),
        ("other", RuntimeError),
    ],
)
def test_core_errors_keep_their_type(kind: str, error: type[Exception]) -> None:
    from types import SimpleNamespace

    from pydelaunay import _core
    from pydelaunay.batch._base import _raise_first

    found = SimpleNamespace(set=2, kind=_core.ErrorKind.__members__[kind], message="what happened")
    with pytest.raises(error, match=r"^sets\[12\]: "):
        _raise_first([found], 10, "sets")  # type: ignore[list-item]


def test_worker_count() -> None:
    from pydelaunay import _core

    assert _core.worker_count(3) == 3
    assert _core.worker_count(0) >= 1  # every core


def test_polygon_progress_counts_polygons() -> None:
    calls: list[tuple[int, int]] = []
    pdl.triangulate_many_polygons(polygon_inputs(), progress=lambda d, t: calls.append((d, t)))
    assert calls[-1] == (6, 6) and all(t == 6 for _, t in calls)


def test_huge_finite_coordinates_are_not_mistaken_for_infinite() -> None:
    # Their sum overflows: the quick finiteness test must fall back to checking each value.
    huge = [np.array([[1.7e308, 1.7e308], [1.7e308, -1.7e308], [-1.7e308, 0.0], [1e308, 1e308]])]
    assert_matches_single(pdl.triangulate_many(huge), huge)
    assert_matches_single(pdl.triangulate_many(huge[0], [0, 4]), huge)


def test_huge_finite_polygon_coordinates_are_not_mistaken_for_infinite() -> None:
    # The polygon reader's quick finiteness test overflows too: it must neither reject the
    # rings nor warn (warnings are errors in the tests), alone or in a batch.
    square = [[0.0, 0.0], [1.5e308, 0.0], [1.5e308, 1.5e308], [0.0, 1.5e308]]
    single = pdl.triangulate_polygon(square)
    assert single.nsimplex == 2
    batch = pdl.triangulate_many_polygons([square, square])
    assert all(np.array_equal(m.simplices, single.simplices) for m in batch)


def star_ring(radii: list[int], repeats: list[int], scale: float) -> list[list[float]]:
    """A star-shaped ring (radii at equal angles, so it never crosses itself) with points
    repeated in place ``repeats[i]`` times: the batch must drop the repeats as
    triangulate_polygon does. Fewer than 3 radii make a ring too short to be a polygon."""
    angles = np.linspace(0, 2 * np.pi, len(radii), endpoint=False)
    ring = []
    for a, r, times in zip(angles, radii, repeats):
        ring += [[scale * r * np.cos(a), scale * r * np.sin(a)]] * (1 + times)
    return ring


# Rings that do not cross each other (crossing ones: test_crossing_rings_do_not_crash).
polygon_strategy = st.tuples(
    st.lists(st.integers(2, 4), max_size=8),
    st.lists(st.integers(0, 2), min_size=8, max_size=8),
    st.booleans(),
).map(
    lambda t: (
        star_ring(t[0], t[1], 1.0),
        [star_ring([1] * max(len(t[0]) - 2, 0), t[1], 0.5)] if t[2] else [],
    )
)


@settings(max_examples=40, deadline=None)
@given(st.lists(polygon_strategy, max_size=6))
def test_random_polygons_are_packed_as_triangulate_polygon_does(
    polygons: list[tuple[list[list[float]], list[list[list[float]]]]],
) -> None:
    """Repeated points, short rings, holes: the batch accepts exactly what triangulate_polygon
    accepts, with its points, triangles and errors."""
    res = pdl.triangulate_many_polygons(polygons, errors="collect")
    assert len(res) == len(polygons)
    for k, (exterior, holes) in enumerate(polygons):
        try:
            alone = pdl.triangulate_polygon(exterior, holes)
        except ValueError as exc:
            assert res.errors[k] == f"polygons[{k}]: {exc}"
            continue
        assert k not in res.errors
        np.testing.assert_array_equal(res[k].points, alone.points)
        np.testing.assert_array_equal(res[k].simplices, alone.simplices)
        np.testing.assert_array_equal(res[k].vertex_of_point, alone.vertex_of_point)


def test_crossing_rings_do_not_crash() -> None:
    """A self-crossing ring (one crossing halfway between doubles crashed an earlier build):
    run apart, then compared with triangulate_polygon."""
    ring = [[2, 0], [1, 3], [3, 1], [0, 1], [2, 2], [2, 1], [1, 2]]
    script = f"import pydelaunay as pdl\npdl.triangulate_many_polygons([{ring}])\n"
    result = subprocess.run([sys.executable, "-c", script], capture_output=True, timeout=120)
    assert result.returncode == 0, result.stderr[-2000:]
    res, alone = pdl.triangulate_many_polygons([ring]), pdl.triangulate_polygon(ring)
    np.testing.assert_array_equal(res[0].points, alone.points)
    np.testing.assert_array_equal(res[0].simplices, alone.simplices)
