"""No input is silently lost or misreported (issue 11, section 5), and every option of every
entry point refuses junk with a ValueError/TypeError naming it (section 3)."""

from __future__ import annotations

import math
import subprocess
import sys
import textwrap
from fractions import Fraction
from typing import Any, Callable

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from scipy.spatial import cKDTree

import pydelaunay as pdl

shapely = pytest.importorskip("shapely")

SQUARE = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]


# -- integers beyond 2**53 ----------------------------------------------------------------

BIG = np.array([[2**60, 0], [5, 5], [2**60 + 1, 0], [0, 2**60]], dtype=np.int64)
MERGED = r"rows 0 and 2 are different points .* equal as float64"

MERGING_CALLS: dict[str, tuple[Callable[[Any], object], str]] = {
    "Delaunay": (pdl.Delaunay, "points"),
    "ConstrainedDelaunay": (pdl.ConstrainedDelaunay, "points"),
    "knn queries": (lambda x: pdl.knn(SQUARE, 1, queries=x), "queries"),
    "triangulate_many": (lambda x: pdl.triangulate_many([SQUARE, x]), r"sets\[1\]"),
    "triangulate_many ragged": (
        lambda x: pdl.triangulate_many(np.concatenate([BIG[:1], x]), np.array([0, 1, 5])),
        r"sets\[1\]",
    ),
    "triangulate_polygon": (pdl.triangulate_polygon, "exterior"),
    "object ints": (lambda x: pdl.Delaunay(np.array(x.tolist(), dtype=object)), "points"),
    "list of ints": (lambda x: pdl.Delaunay(x.tolist()), "points"),
}


@pytest.mark.parametrize("call, name", MERGING_CALLS.values(), ids=MERGING_CALLS.keys())
def test_integers_that_float64_merges_are_refused_naming_the_rows(call, name: str) -> None:
    with pytest.raises(ValueError, match=rf"^{name} {MERGED}"):
        call(BIG)


def test_a_merge_is_collected_per_set() -> None:
    res = pdl.triangulate_many([SQUARE, BIG, SQUARE], errors="collect")
    assert list(res.errors) == [1] and "rows 0 and 2" in res.errors[1]


@settings(max_examples=60, deadline=None)
@given(
    st.lists(
        st.tuples(st.integers(-(2**62), 2**62), st.integers(-(2**62), 2**62)),
        min_size=1,
        max_size=12,
    ),
    st.integers(0, 2**62),
)
def test_wide_integers_are_refused_or_kept_distinct(
    rows: list[tuple[int, int]], shift: int
) -> None:
    # Points close together far out: rounding may merge some of them.
    ints = [(x % 64 + shift, y % 64 + shift) for x, y in rows]
    distinct_ints = len(set(ints))
    distinct_floats = len({(float(x), float(y)) for x, y in ints})
    arr = np.array(ints, dtype=np.int64)
    if distinct_floats < distinct_ints:
        with pytest.raises(ValueError, match=r"^points rows \d+ and \d+ are different points"):
            pdl.Delaunay(arr)
    else:
        tri = pdl.Delaunay(arr)
        assert len(tri.vertices) == distinct_ints
        np.testing.assert_array_equal(tri.points, arr.astype(np.float64))


def test_numeric_object_arrays_are_converted() -> None:
    values = [[0, Fraction(1, 2)], [1.0, np.float32(0.25)], [np.int64(1), 1], [0, 1]]
    tri = pdl.Delaunay(np.array(values, dtype=object))
    plain = pdl.Delaunay(np.array([[float(v) for v in row] for row in values]))
    np.testing.assert_array_equal(tri.points, plain.points)
    np.testing.assert_array_equal(tri.simplices, plain.simplices)


@pytest.mark.parametrize("bad", ["1.5", None, 1j, [1, 2], object()])
def test_non_numeric_object_arrays_are_refused_naming_the_argument(bad: object) -> None:
    rows = np.empty((4, 2), dtype=object)
    rows[:] = [[0, 0], [1, 0], [0, 1], [1, 1]]
    rows[2, 1] = bad
    with pytest.raises(ValueError, match=r"^holes must be a real-valued array .* at row 2"):
        pdl.ConstrainedDelaunay(SQUARE, holes=rows)


# -- indices reported as given ------------------------------------------------------------


@pytest.mark.parametrize(
    "segments, shown",
    [
        ([[0, 1e20]], r"1e\+20"),
        ([[0, -1e20]], r"-1e\+20"),
        (np.array([[0, 2**64 - 1]], dtype=np.uint64), "18446744073709551615"),
        (np.array([[0, 2**70]], dtype=object), str(2**70)),
        ([[0, 2**63]], str(2**63)),
    ],
)
def test_an_index_out_of_range_is_reported_as_given(segments: Any, shown: str) -> None:
    with pytest.raises(ValueError, match=rf"^segments has an index out of range \({shown}, "):
        pdl.ConstrainedDelaunay(SQUARE, segments)


def test_object_and_integral_float_segments_are_indices() -> None:
    expected = pdl.ConstrainedDelaunay(SQUARE, [[0, 2]]).constraint_edges
    for segments in (np.array([[0, 2]], dtype=object), [[0.0, 2.0]]):
        got = pdl.ConstrainedDelaunay(SQUARE, segments).constraint_edges
        np.testing.assert_array_equal(got, expected)
    with pytest.raises(ValueError, match=r"^segments must hold integer point indices, got object"):
        pdl.ConstrainedDelaunay(SQUARE, np.array([[0, 1.5]], dtype=object))


def test_offsets_are_compared_as_given() -> None:
    pts = np.zeros((3, 2))
    with pytest.raises(ValueError, match=r"offsets must lie in \[0, 3\] .* 18446744073709551615"):
        pdl.triangulate_many(pts, np.array([0, 2**64 - 1], dtype=np.uint64))


# -- knn agrees with cKDTree --------------------------------------------------------------

coords = st.integers(0, 6).map(float)
point_lists = st.lists(st.tuples(coords, coords), min_size=1, max_size=14)


def assert_same_neighbours(
    indices: np.ndarray, distances: np.ndarray, ck_i: np.ndarray, ck_d: np.ndarray, n: int
) -> None:
    np.testing.assert_array_equal(distances, ck_d)
    missing = indices < 0
    np.testing.assert_array_equal(missing, ck_i == n)
    for row in range(len(indices)):
        # Index sets agree at each distance (cKDTree orders ties arbitrarily) but the last,
        # where k may cut a tie short (either may keep any of the tied points).
        found = distances[row][~missing[row]]
        for d in np.unique(found):
            ours = set(indices[row][distances[row] == d].tolist())
            theirs = set(ck_i[row][ck_d[row] == d].tolist())
            assert ours == theirs or d == found.max(), (row, d)


def _distances(pts: np.ndarray, found: np.ndarray, row: int) -> list[float]:
    return sorted(np.hypot(*(pts[found] - pts[row]).T).tolist())


@settings(max_examples=120, deadline=None)
@given(point_lists, st.data())
def test_knn_agrees_with_ckdtree_with_duplicates(rows: list[tuple[float, float]], data) -> None:
    pts = np.array(rows)
    n = len(pts)
    k = data.draw(st.integers(1, n), label="k")
    queries = np.array(data.draw(st.lists(st.tuples(coords, coords), min_size=1, max_size=5)))
    indices, distances = pdl.knn(pts, k, queries=queries)
    ck_d, ck_i = cKDTree(pts).query(queries, k)
    assert_same_neighbours(
        indices, distances, ck_i.reshape(-1, k), ck_d.reshape(-1, k).astype(float), n
    )
    # Without queries: each point's neighbours but itself (a twin is at distance 0).
    indices, distances = pdl.knn(pts, k)
    ck_d, ck_i = cKDTree(pts).query(pts, k + 1)
    ck_d, ck_i = ck_d.reshape(n, -1), ck_i.reshape(n, -1)
    np.testing.assert_array_equal(distances, ck_d[:, 1:])
    assert not (indices == np.arange(n)[:, None]).any()
    total = np.concatenate([indices, np.arange(n)[:, None]], axis=1)
    for row in range(n):
        mine = total[row][total[row] >= 0]
        theirs = ck_i[row][ck_i[row] < n]
        # Same multiset of distances to the found points, self included.
        assert _distances(pts, mine, row) == _distances(pts, theirs, row)


# -- Voronoi cells at every scale ---------------------------------------------------------

SITES = np.random.default_rng(1).random((30, 2))
CLIP_RINGS = [
    [[0.05, 0.05], [0.95, 0.1], [0.9, 0.95], [0.1, 0.9]],
    [[0.4, 0.4], [0.6, 0.4], [0.6, 0.6], [0.4, 0.6]],
]


def _float(q: Fraction) -> float:
    try:
        return float(q)
    except OverflowError:
        return math.inf


@pytest.mark.parametrize("kind", ["box", "polygon"])
def test_voronoi_cells_are_the_same_at_every_scale(kind: str) -> None:
    def cells(scale: float) -> pdl.VoronoiCells:
        vor = pdl.Voronoi(SITES * scale)
        if kind == "box":
            return vor.cells(clip=(0, 0, scale, scale))
        return vor.cells(clip=[np.array(r) * scale for r in CLIP_RINGS])

    ref = cells(1.0)
    for k in range(-200, 201, 20):
        got = cells(10.0**k)
        assert len(got) == len(ref)
        np.testing.assert_array_equal(np.diff(got.offsets), np.diff(ref.offsets))
        expected = np.array([_float(Fraction(a) * Fraction(10) ** (2 * k)) for a in ref.areas])
        if 2 * k > -290:  # areas below the normal doubles are rounded to few bits, or to 0
            np.testing.assert_allclose(got.areas, expected, rtol=1e-12)
        assert not np.isnan(got.areas).any()
        np.testing.assert_allclose(got.coords / 10.0**k, ref.coords, rtol=1e-12, atol=1e-12)
        # The areas from the coordinates (the shoelace sum) agree with the core's.
        again = pdl.VoronoiCells(got.cell_offsets, got.part_offsets, got.ring_offsets, got.coords)
        np.testing.assert_allclose(again.areas, got.areas, rtol=1e-12)


# -- boxes and shapely inputs -------------------------------------------------------------


def test_boxes_are_polygons_everywhere() -> None:
    ring = [[0, 0], [2, 0], [2, 1], [0, 1]]
    box = (0, 0, 2, 1)
    pts = np.random.default_rng(3).random((20, 2)) * [2, 1]
    a = pdl.largest_empty_circle(pts, within=box)
    b = pdl.largest_empty_circle(pts, within=ring)
    assert a.radius == b.radius and a.center.tolist() == b.center.tolist()
    assert pdl.triangulate_polygon(box).areas.sum() == 2.0
    holed = pdl.triangulate_polygon((0, 0, 3, 3), holes=[(1, 1, 2, 2)])
    assert holed.areas.sum() == 8.0
    batch = pdl.triangulate_many_polygons([box, ((0, 0, 3, 3), [(1, 1, 2, 2)])])
    assert [float(m.areas.sum()) for m in batch] == [2.0, 8.0]
    vor = pdl.Voronoi(pts)
    np.testing.assert_allclose(vor.cells(clip=ring).areas, vor.cells(clip=box).areas, atol=1e-15)


@pytest.mark.parametrize("box", [(1, 0, 0, 1), (0, 0, 1, float("nan"))])
def test_a_bad_box_is_named(box: tuple[float, ...]) -> None:
    with pytest.raises(ValueError, match=r"^within is not a valid polygon: a box must have"):
        pdl.largest_empty_circle(SQUARE, within=box)
    res = pdl.triangulate_many_polygons([SQUARE, box], errors="collect")
    assert list(res.errors) == [1] and res.errors[1].startswith("polygons[1]: a box must")


def test_shapely_points_are_points() -> None:
    expected = pdl.Delaunay(SQUARE)
    pd = pytest.importorskip("pandas")
    points = [shapely.Point(p) for p in SQUARE]
    for given_points in (
        shapely.MultiPoint(SQUARE),
        np.array(points, dtype=object),
        points,
        pd.Series(points, dtype=object),  # as a GeoSeries holds them
    ):
        tri = pdl.Delaunay(given_points)
        np.testing.assert_array_equal(tri.points, expected.points)
        np.testing.assert_array_equal(tri.simplices, expected.simplices)
    assert pdl.knn(SQUARE, 1, queries=shapely.Point(0.1, 0))[0].tolist() == [[0]]


class FakeGeoSeries:
    """What pydelaunay reads of a GeoSeries / GeoDataFrame: its ``geometry``."""

    def __init__(self, geoms: list[Any]) -> None:
        self.geometry = geoms


def test_geodataframe_like_inputs_are_read_by_their_geometry() -> None:
    tri = pdl.Delaunay(FakeGeoSeries([shapely.Point(p) for p in SQUARE]))
    np.testing.assert_array_equal(tri.points, SQUARE)


@pytest.mark.parametrize(
    "geometry, message",
    [
        (shapely.Polygon(SQUARE), r"^points must be points .* not a shapely Polygon"),
        (shapely.LineString(SQUARE), r"^points must be points .* not a shapely LineString"),
        (
            [shapely.Point(0, 0), shapely.Polygon(SQUARE)],
            r"^points must hold shapely Points, got a shapely Polygon at row 1",
        ),
        ([shapely.Point(0, 0), shapely.Point()], r"^points has an empty Point at row 1"),
    ],
)
def test_other_geometries_are_refused_naming_the_type(geometry: Any, message: str) -> None:
    with pytest.raises((TypeError, ValueError), match=message):
        pdl.Delaunay(geometry)


def test_non_polygon_geometries_are_refused_where_polygons_are_expected() -> None:
    line = shapely.LineString(SQUARE)
    with pytest.raises(TypeError, match=r"^within is not a polygon: .* not a shapely LineString"):
        pdl.largest_empty_circle(SQUARE, within=line)
    with pytest.raises(TypeError, match=r"not a shapely LineString"):
        pdl.triangulate_polygon(line)
    res = pdl.triangulate_many_polygons([SQUARE, line], errors="collect")
    assert list(res.errors) == [1] and "not a shapely LineString" in res.errors[1]


# -- dask: sets that straddle partitions --------------------------------------------------


def test_dataframe_sets_straddling_partitions_are_triangulated_whole() -> None:
    pd = pytest.importorskip("pandas")
    dd = pytest.importorskip("dask.dataframe")
    import pydelaunay.dask as pdask

    rng = np.random.default_rng(5)
    sizes = rng.integers(3, 40, size=12)
    frame = pd.DataFrame(
        {
            "cell": np.repeat(np.arange(12) * 3, sizes),
            "x": rng.random(sizes.sum()),
            "y": rng.random(sizes.sum()),
        }
    ).sample(frac=1.0, random_state=1)  # every set's rows spread over every partition
    for ddf, by in (
        (dd.from_pandas(frame, npartitions=5, sort=False), "cell"),
        (dd.from_pandas(frame.set_index("cell"), npartitions=5, sort=False), "cell"),
        (dd.from_pandas(frame.set_index("cell"), npartitions=5, sort=True), "cell"),
    ):
        out = pdask.triangulate_dataframe(ddf, by).compute(scheduler="sync")
        assert sorted(out["cell"].unique().tolist()) == sorted(frame["cell"].unique().tolist())
        # Each set's rows in their order in the dask frame (from_pandas may sort them).
        rows_in_order = ddf.compute().reset_index()
        for cell, group in rows_in_order.groupby("cell", sort=False):
            alone = pdl.Delaunay(group[["x", "y"]].to_numpy())
            rows = out[out["cell"] == cell]
            np.testing.assert_array_equal(rows[["v0", "v1", "v2"]].to_numpy(), alone.simplices)
            np.testing.assert_array_equal(rows[["n0", "n1", "n2"]].to_numpy(), alone.neighbors)


# -- optional dependencies ----------------------------------------------------------------


def run_without(blocked: list[str], code: str) -> subprocess.CompletedProcess[str]:
    prelude = "import sys\n" + "".join(f"sys.modules[{m!r}] = None\n" for m in blocked)
    return subprocess.run(
        [sys.executable, "-c", prelude + textwrap.dedent(code)],
        capture_output=True,
        text=True,
        timeout=120,
    )


def test_plotting_without_matplotlib_says_what_to_install() -> None:
    done = run_without(
        ["matplotlib", "matplotlib.pyplot", "matplotlib.collections"],
        """
        import pydelaunay as pdl
        for draw in (lambda: pdl.Delaunay([[0, 0], [1, 0], [0, 1]]).plot(),
                     lambda: pdl.ConstrainedDelaunay([[0, 0], [1, 0], [0, 1]]).plot(),
                     lambda: pdl.Voronoi([[0, 0], [1, 0], [0, 1]]).plot(),
                     lambda: pdl.Voronoi([[0, 0], [1, 0]]).cells((0, 0, 1, 1)).plot()):
            try:
                draw()
            except ImportError as exc:
                assert "install pydelaunay[plot]" in str(exc), exc
                assert not isinstance(exc, ModuleNotFoundError) or "pydelaunay[plot]" in str(exc)
            else:
                raise AssertionError("drew without matplotlib")
        print("ok")
        """,
    )
    assert done.stdout.strip() == "ok", done.stderr


def test_pydelaunay_dask_imports_without_dask_or_pandas() -> None:
    done = run_without(
        ["dask", "dask.array", "dask.bag", "dask.dataframe", "dask.delayed", "pandas"],
        """
        import pydelaunay.dask as pdask
        try:
            pdask.triangulate_array(None)
        except (ImportError, AttributeError):
            pass
        class Bag:
            def map_partitions(self, f, **kw):
                return f([[[0, 0], [1, 0], [0, 1]]], **kw)
        assert len(pdask.triangulate_bag(Bag())[0]) == 1  # needs no dask of its own
        try:
            pdask.triangulate_dataframe(None, "id")
        except ImportError as exc:
            assert "pip install 'pydelaunay[dask]'" in str(exc), exc
        print("ok")
        """,
    )
    assert done.stdout.strip() == "ok", done.stderr


def test_dask_docstrings_parse() -> None:
    pytest.importorskip("dask")
    import pydoc

    import pydelaunay.dask as pdask

    for name in pdask.__all__:
        doc = pydoc.getdoc(getattr(pdask, name))
        assert (doc and "Examples" in doc) or name == "compute_batch"


# -- junk options -------------------------------------------------------------------------

junk = st.one_of(
    st.text(max_size=5),
    st.floats(allow_nan=True, allow_infinity=True),
    st.integers(min_value=-(2**80), max_value=2**80),
    st.sampled_from([2**40, 2**63, 2**64, 2**70, -1, 0, True, False, None, 1.5, -0.0]),
    st.none(),
    st.lists(st.integers(0, 3), max_size=3),
)

CDT = pdl.ConstrainedDelaunay(SQUARE)


def _iterable(**kw: Any) -> object:
    return pdl.triangulate_many(iter([SQUARE]), **kw)


# (call with one keyword, the option's name); None is a valid value for some of them.
# Valid bounds may ask for a huge mesh: refine() runs within a small point budget, and the
# polygon batch (which has none) only gets invalid ones.
def _refine(**kw: Any) -> object:
    iterations = kw.get("lloyd_iterations")
    assume(not (isinstance(iterations, int) and iterations > 20))  # valid, but many rounds
    return CDT.refine(**{"max_points": 300, "max_area": 0.1, **kw})


def _polygons(**kw: Any) -> object:
    (name, value), *_ = kw.items()
    if name in ("min_angle", "max_area", "max_edge"):
        valid = isinstance(value, (int, float)) and not isinstance(value, bool)
        assume(not (valid and math.isfinite(value) and 0 < value < 60))
    return pdl.triangulate_many_polygons([SQUARE], **kw)


OPTIONS: list[tuple[Callable[..., object], str]] = [
    *[(_refine, n) for n in ("min_angle", "max_area", "max_edge", "lloyd_iterations")],
    (lambda **kw: CDT.refine(max_area=0.1, **kw), "max_points"),
    *[
        (lambda **kw: pdl.ConstrainedDelaunay(SQUARE, **kw), n)
        for n in ("conforming", "domain", "on_intersection")
    ],
    *[
        (lambda **kw: pdl.triangulate_polygon(SQUARE, **kw), n)
        for n in ("conforming", "on_intersection")
    ],
    *[(lambda **kw: pdl.triangulate_many([SQUARE], **kw), n) for n in ("workers", "chunk_size")],
    (lambda **kw: pdl.triangulate_many([SQUARE], **kw), "errors"),
    *[(_iterable, n) for n in ("workers", "chunk_size", "errors")],
    *[
        (_polygons, n)
        for n in ("workers", "errors", "min_angle", "max_area", "max_edge", "conforming")
    ],
    (lambda **kw: pdl.knn(SQUARE, **kw), "k"),
]


@settings(max_examples=25, deadline=None)
@pytest.mark.parametrize(
    "call, name", OPTIONS, ids=[f"{n}-{i}" for i, (_, n) in enumerate(OPTIONS)]
)
@given(value=junk)
def test_junk_options_are_refused_naming_them(call, name: str, value: Any) -> None:
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # a valid value may warn (a min_angle above 20.7)
        try:
            call(**{name: value})
        except (ValueError, TypeError) as exc:
            assert name in str(exc), (name, value, exc)
            assert "incompatible function arguments" not in str(exc)


@pytest.mark.parametrize("workers", [2**40, 0, -1, 1.5, "2"])
def test_dask_options_are_checked_when_the_graph_is_built(workers: object) -> None:
    db = pytest.importorskip("dask.bag")
    import pydelaunay.dask as pdask

    with pytest.raises((ValueError, TypeError), match="workers"):
        pdask.triangulate_bag(db.from_sequence([SQUARE]), workers=workers)  # type: ignore[arg-type]


# -- found by the fuzz harness (tests/fuzz/fuzz_pydelaunay.py) ----------------------------------


@pytest.mark.parametrize("x", [-1e308, -1.7976931344601946e308])
def test_refining_a_polygon_with_a_huge_coordinate_does_not_crash(x: float) -> None:
    # A quadrilateral with one corner near -DBL_MAX: the mesh must come out, or a ValueError
    # say the coordinates are out of the range refinement can work in. (CGAL's Gabriel test
    # overflowed to inf, and GMP raised SIGFPE converting it to an exact Gmpq; refinement in
    # coordinates near 1 computes no such value.)
    from cdt_helpers import run_isolated

    done = run_isolated(
        f"""
        try:
            pdl.triangulate_polygon([[0, 0], [4, 0], [4, 4], [{x!r}, 4]]).refine(20.0)
        except (ValueError, TypeError) as exc:
            print("refused:", exc)
        """,
        timeout=120,
    )
    assert done.returncode == 0, (done.returncode, done.stderr[-2000:])


@pytest.mark.parametrize("conforming", ["gabriel", "delaunay"])
def test_conforming_a_polygon_with_a_huge_coordinate_does_not_crash(conforming: str) -> None:
    # The split points' midpoints (a + b) / 2 overflowed to inf near DBL_MAX, and GMP raised
    # SIGFPE on the first predicate that took one. Every point of the mesh must be finite,
    # and every input point a vertex of it.
    from cdt_helpers import run_isolated

    done = run_isolated(
        f"""
        import warnings
        polygon = [[-1.0, 1.1491136177162332e308], [1, -1], [-3, -1], [2, -2]]
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            mesh = pdl.triangulate_polygon(polygon, conforming={conforming!r})
        assert np.isfinite(mesh.points).all()
        assert (mesh.points[:4] == np.array(polygon)).all()
        assert set(range(4)) <= set(np.unique(mesh.simplices))
        print("ok")
        """,
        timeout=120,
    )
    assert done.returncode == 0, (done.returncode, done.stderr[-2000:])
    assert "ok" in done.stdout


def test_refining_a_polygon_of_extreme_aspect_ratio_answers_quickly() -> None:
    from cdt_helpers import run_isolated

    done = run_isolated(
        """
        try:
            pdl.triangulate_polygon([[0, 0], [4, 0], [4, 4], [-1e200, 4]]).refine(20.0)
        except (ValueError, TypeError) as exc:
            print("refused:", exc)
        """,
        timeout=15,
    )
    assert done.returncode == 0, (done.returncode, done.stderr[-2000:])


def test_voronoi_cells_of_points_spanning_every_magnitude_are_refused() -> None:
    """Sites near 1e-301 and one near 1e308 (the fuzz harness's find): scaled to units near 1,
    the small ones round; unscaled, squared distances overflow and the rings came out open
    (shapely refused them). A ValueError says so instead."""
    rng = np.random.default_rng(4)
    points = np.concatenate([rng.random((20, 2)) * 1e-300, [[4e-301, 1.05e308]]])
    vor = pdl.Voronoi(points)
    with pytest.raises(ValueError, match="span too many powers of two"):
        vor.cells((0.0, 0.0, 1.0, 1.0))


@pytest.mark.parametrize("progress", ["yes", 3, 1.0, [1]])
def test_progress_must_be_a_flag_or_a_callable(progress) -> None:
    with pytest.raises(TypeError, match="progress must be True, False or a callable"):
        pdl.Delaunay([[0, 0], [1, 0], [0, 1]], progress=progress)
    with pytest.raises(TypeError, match="progress must be True, False or a callable"):
        pdl.ConstrainedDelaunay([[0, 0], [1, 0], [0, 1]], progress=progress)


# Points 1e15 apart by a few ulps (the fuzz harness's find).
AT_RESOLUTION = (
    [
        [1000000000000000.2, 1000000000000000.1],
        [1000000000000000.6, 1000000000000000.2],
        [1000000000000001.0, 1000000000000000.4],
        [1000000000000000.5, 1000000000000000.6],
        [1000000000000000.2, 1000000000000000.1],
        [1000000000000000.6, 1000000000000000.1],
        [1000000000000000.8, 1000000000000000.2],
        [1000000000000000.4, 1000000000000000.1],
        [1000000000000000.1, 1000000000000000.8],
        [1000000000000000.4, 1000000000000000.9],
        [1000000000000000.6, 1000000000000000.5],
        [1000000000000000.8, 1000000000000000.4],
        [1000000000000000.6, 1000000000000000.1],
        [1000000000000000.8, 1000000000000000.6],
        [1000000000000000.4, 1000000000000000.8],
        [1000000000000000.6, 1000000000000000.0],
        [1000000000000000.9, 1000000000000000.4],
        [1000000000000000.0, 1000000000000000.6],
        [1000000000000000.1, 1000000000000000.4],
        [1000000000000000.2, 1000000000000001.0],
        [1000000000000000.4, 1000000000000000.8],
        [1000000000000000.2, 1000000000000000.1],
        [1000000000000001.0, 1000000000000000.9],
        [1000000000000000.8, 1000000000000000.1],
        [1000000000000000.5, 1000000000000000.9],
        [1000000000000000.1, 1000000000000000.1],
        [1000000000000000.6, 1000000000000000.0],
        [1000000000000000.8, 1000000000000000.8],
        [1000000000000000.0, 1000000000000000.5],
        [1000000000000000.5, 1000000000000000.9],
    ],
    [[22, 8], [6, 4], [15, 4], [28, 5], [9, 4], [8, 27]],
)


def test_refining_points_at_the_resolution_of_doubles_answers() -> None:
    from cdt_helpers import run_isolated

    points, segments = AT_RESOLUTION
    done = run_isolated(
        f"cdt = pdl.ConstrainedDelaunay({points!r}, {segments!r}, domain='enclosed')\n"
        "cdt.refine(20.0, max_points=82)\n",
        timeout=20,
    )
    assert done.returncode == 0, (done.returncode, done.stderr[-2000:])
