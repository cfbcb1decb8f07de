"""Fuzz harness: every public entry point and every ``__setstate__``, driven by atheris.

The fuzzer's bytes decode into a choice of entry point and its arguments: arrays of doubles
(NaN, inf, huge, tiny, subnormal, duplicates, collinear rows, integer grids, huge offsets),
segment index lists (out of range, negative, float, huge, wrong shape), options of wrong types,
and pickled states (a valid object's ``__getstate__`` with fields corrupted, then
``__setstate__`` on a fresh ``object.__new__``). What an entry point returns is used in turn:
every property and method of the objects (find_simplex, insert, refine, cells, the graphs,
slicing and concatenating batches, a pickle round trip), so the compiled helpers behind them
run on whatever the entry point accepted.

An input is rejected with a ``ValueError`` or ``TypeError`` (warnings are ignored); any other
exception is a finding and atheris stops with its traceback, and a crash (segfault, abort)
kills the process, which libFuzzer reports. Only indexing a batch or a cell list out of range
may raise ``IndexError`` (the sequence protocol). The result classes (``Graph``,
``SpanningTree``, ``LargestEmptyCircle``, ``VoronoiCells``) are reached through the functions that
return them: their constructors are typed containers of the core's arrays, not entry points.

    python tests/fuzz/fuzz_pydelaunay.py -seed=1 -max_total_time=60 build/fuzz-corpus
    bash scripts/check.sh fuzz                 # the same, FUZZ_SECONDS=60 by default
    python tests/fuzz/fuzz_pydelaunay.py crash-<sha1>   # replay one input libFuzzer saved
    FUZZ_DEBUG=1 python tests/fuzz/fuzz_pydelaunay.py crash-<sha1>  # print each call first

Needs atheris (in the ``[dev]`` extra; wheels for CPython 3.8-3.11 on Linux x86-64).
"""

from __future__ import annotations

import contextlib
import faulthandler
import os
import pickle
import sys
import warnings
from collections.abc import Callable, Iterator
from typing import Any

import atheris

with atheris.instrument_imports(include=["pydelaunay"]):
    import pydelaunay as pdl
    import pydelaunay.dask as pdl_dask

import numpy as np

REJECTIONS = (ValueError, TypeError)
DEBUG = bool(os.environ.get("FUZZ_DEBUG"))
MAX_ROWS = 40  # small inputs: many calls per second, and no refinement runs for long

SPECIALS = (
    np.nan,
    np.inf,
    -np.inf,
    0.0,
    -0.0,
    1.0,
    -1.0,
    0.5,
    1e300,
    -1e300,
    1.7976931348623157e308,
    1e-300,
    5e-324,  # the smallest subnormal
    2.2250738585072014e-308,  # the smallest normal
    2.0**53,
    2.0**53 + 2,
    1e16,
    1e-16,
    3.0,
    7.0,
)


class Draw:
    """The fuzzer's bytes as pydelaunay arguments."""

    def __init__(self, data: bytes) -> None:
        self.fdp = atheris.FuzzedDataProvider(data)

    def int(self, lo: int, hi: int) -> int:
        return int(self.fdp.ConsumeIntInRange(lo, hi))

    def bool(self) -> bool:
        return bool(self.fdp.ConsumeBool())

    def pick(self, options: Any) -> Any:
        return options[self.int(0, len(options) - 1)]

    def scalar(self) -> float:
        kind = self.int(0, 3)
        if kind == 0:
            return float(self.pick(SPECIALS))
        if kind == 1:
            return float(self.int(-4, 8))
        return float(self.fdp.ConsumeRegularFloat()) if kind == 2 else self.fdp.ConsumeFloat()

    def floats(self, n: int, cols: int = 2) -> np.ndarray:
        """(n, cols) doubles: uniform, an integer grid, duplicates, collinear, a huge offset,
        a tiny scale, or any doubles at all."""
        style = self.int(0, 7)
        seed = self.int(0, 2**16)
        rng = np.random.default_rng(seed)
        if style == 0:
            a = rng.random((n, cols))
        elif style == 1:
            a = rng.integers(-3, 4, size=(n, cols)).astype(np.float64)
        elif style == 2:
            base = rng.random((max(1, n // 3), cols))
            a = base[rng.integers(0, len(base), size=n)]
        elif style == 3:
            t = rng.integers(0, 5, size=(n, 1)).astype(np.float64)
            a = np.hstack([t] * cols) if cols else np.empty((n, 0))
        elif style == 4:
            a = rng.random((n, cols)) + self.pick((1e15, 1e100, 2.0**60, -1e200))
        elif style == 5:
            a = rng.random((n, cols)) * self.pick((1e-300, 1e-200, 1e-160, 5e-324, 1e200))
        else:
            a = np.array([self.scalar() for _ in range(n * cols)], dtype=np.float64)
            a = a.reshape(n, cols)
        if a.size and self.int(0, 3) == 0:  # one special value somewhere
            a = a.copy()
            a.flat[self.int(0, a.size - 1)] = self.scalar()
        return a

    def points(self, lo: int = 0) -> Any:
        """Points as users pass them, well formed or not."""
        n = self.int(lo, MAX_ROWS)
        form = self.int(0, 15)
        if form <= 6:
            return self.floats(n)
        if form == 7:
            return self.floats(n).tolist()
        if form == 8:
            return self.floats(n).astype(self.pick((np.float32, np.int64, np.int32, np.int8)))
        if form == 9:  # int64 beyond 2**53: rows that collapse when converted to float64
            big = np.int64(2**62) + np.arange(n, dtype=np.int64).reshape(-1, 1)
            return np.hstack([big, big[::-1]])
        if form == 10:
            return np.array(self.floats(n).tolist(), dtype=object)
        if form == 11:
            return self.floats(n, cols=self.pick((0, 1, 3)))
        if form == 12:
            return self.floats(n).reshape(-1) if self.bool() else self.floats(n)[None]
        return self.pick(
            (
                None,
                "points",
                3.5,
                [[0, 0], [1]],
                [["a", "b"]],
                np.array([1 + 2j, 3j]).reshape(1, 2),
                np.zeros((2, 2), dtype=bool),
                {"x": 1},
                [],
                np.ma.masked_array(np.ones((3, 2)), mask=[[1, 0], [0, 0], [0, 0]]),
            )
        )

    def segments(self, n: int) -> Any:
        count = self.int(0, 12)
        form = self.int(0, 9)
        rng = np.random.default_rng(self.int(0, 2**16))
        hi = max(n, 1)
        if form <= 4:
            return rng.integers(0, hi, size=(count, 2))
        if form == 5:
            a = rng.integers(0, hi, size=(count, 2))
            if count:
                a[self.int(0, count - 1), self.int(0, 1)] = self.pick((-1, n, 2**40, -(2**31)))
            return a
        if form == 6:
            a = rng.integers(0, hi, size=(count, 2)).astype(np.float64)
            if count:
                a[self.int(0, count - 1), 0] = self.pick((0.5, 1e20, np.nan, np.inf, -1e20))
            return a
        if form == 7:
            return [*rng.integers(0, hi, size=(count, 2)).tolist(), [self.int(-3, 3), 2**70]]
        if form == 8:
            return rng.integers(0, hi, size=(count, self.pick((1, 3))))
        return self.pick((None, [], "01", [[0, 0]], [[0, 1, 2]], 5, [[0.0, 1.0]], [(0, 1)]))

    def positive(self) -> Any:
        """A bound as refine and the batches take it, or something that is not one."""
        return self.pick(
            (
                None,
                0.1,
                0.01,
                1.0,
                self.scalar(),
                0.0,
                -1.0,
                np.nan,
                "0.1",
                1e-170,
                1e300,
                10**400,
                True,
                [0.1],
            )
        )

    def count(self) -> Any:
        return self.pick((None, 0, 1, 2, 3, -1, 2**40, 2**70, 1.5, "2", np.int64(2), True, np.nan))

    def progress(self) -> Any:
        def callback(done: int, total: int) -> None:
            pass

        def refusing(done: int, total: int) -> None:
            raise ValueError("stopped by the fuzzer's progress callback")

        # (a truthy non-callable means True: a line on stderr per call, noise in the log)
        return self.pick((False, None, callback, refusing, 0, ""))

    def within(self) -> Any:
        """A clip region: a box, a ring, rings, or garbage."""
        form = self.int(0, 6)
        if form == 0:
            return (0.0, 0.0, 1.0, 1.0)
        if form == 1:
            return tuple(self.scalar() for _ in range(4))
        if form == 2:
            return self.floats(self.int(0, 8))
        if form == 3:
            return [[[0, 0], [2, 0], [2, 2], [0, 2]], [[0.5, 0.5], [1, 0.5], [1, 1]]]
        if form == 4:
            return [[0, 0], [1, 0], [1, 1], [0, 1], [0, 0]]
        return self.pick((None, "box", (0, 0, 1), 5, [[]], (1, 1, 0, 0)))

    def polygon(self) -> Any:
        """A polygon as triangulate_polygon and the polygon batch take it."""
        exterior = self.pick(
            (
                [[0, 0], [4, 0], [4, 4], [0, 4]],
                [[0, 0], [2, 0], [2, 2], [0, 2]],
                [[0, 0], [1, 0], [0, 1]],
            )
        )
        if self.int(0, 2) == 0:
            exterior = self.floats(self.int(0, 10))
        holes: Any = self.pick(
            (
                [],
                [[[1, 1], [1, 2], [2, 2], [2, 1]]],
                [[[0, 0], [1, 0], [1, 1], [0, 1]]],  # a hole in a corner, sharing two edges
                [exterior],  # a hole equal to the exterior
                [[[5, 5], [6, 5], [6, 6]]],  # outside
                "holes",
                None,
            )
        )
        if self.int(0, 3) == 0:
            holes = [self.floats(self.int(0, 6))]
        return exterior if self.bool() else (exterior, holes)


# -- using what an entry point returned -------------------------------------------------------


def use_delaunay(d: Draw, tri: pdl.Delaunay) -> None:
    for name in (
        "points",
        "npoints",
        "simplices",
        "nsimplex",
        "neighbors",
        "dimension",
        "vertex_of_point",
        "vertices",
        "edges",
        "hull_vertices",
        "convex_hull",
        "vertex_neighbor_vertices",
        "vertex_to_simplex",
        "circumcenters",
    ):
        getattr(tri, name)
    repr(tri)
    step = d.int(0, 12)
    if step == 0:
        tri.insert(d.points(), progress=d.progress())
    elif step == 1:
        tri.find_simplex(d.points())
    elif step == 2:
        tri.nearest_vertex(d.points())
    elif step == 3:
        tri.graph()
    elif step == 4:
        use_voronoi(d, tri.voronoi())
    elif step == 5:
        pickle.loads(pickle.dumps(tri))
    elif step == 6:
        pdl.knn(tri, d.count(), d.pick((None, d.points())))
    elif step == 7:
        pdl.largest_empty_circle(tri, within=d.pick((None, d.within())))
    elif step == 8:
        use_graph(d, d.pick(GRAPHS)(tri))
    elif step == 9:
        pdl.nearest_neighbors(tri)
    elif step == 10:
        use_voronoi(d, pdl.Voronoi(tri))
    elif step == 11:
        plot(d, tri)


def use_constrained(d: Draw, cdt: pdl.ConstrainedDelaunay) -> None:
    for name in (
        "points",
        "simplices",
        "neighbors",
        "is_constrained",
        "constraint_edges",
        "constraint_source",
        "region",
        "points_outside_domain",
        "vertex_of_point",
        "npoints",
        "nsimplex",
        "areas",
        "angles",
        "smallest_angle",
        "point_markers",
        "point_attributes",
        "point_kind",
        "point_segment",
        "point_parameter",
        "edges",
        "edge_markers",
        "boundary_edges",
        "triangle_attributes",
        "radius_edge_ratio",
    ):
        getattr(cdt, name)
    if d.bool():
        cdt.quadratic()
    repr(cdt)
    step = d.int(0, 4)
    if step == 0:
        cdt.find_simplex(d.points())
    elif step == 1:
        mesh = refine(d, cdt)
        if d.bool():
            use_constrained(d, mesh)
    elif step == 2:
        pickle.loads(pickle.dumps(cdt))
    elif step == 3:
        plot(d, cdt)


def refine(d: Draw, cdt: pdl.ConstrainedDelaunay) -> pdl.ConstrainedDelaunay:
    kwargs: dict[str, Any] = {}
    if d.bool():
        kwargs["lloyd_iterations"] = d.pick((0, 1, 2, -1, 1.5, "1", 2**31))
    # a point budget near the current size keeps each run short; other budgets test the checks
    budget = d.pick((cdt.npoints + 50, cdt.npoints + 200, d.count(), cdt.npoints))
    # A valid budget of millions is honoured quickly now (a lattice fills it): gigabytes, not a
    # finding. Budgets that are no count still test the checks.
    # So is the default budget (None: 10 million) above the guarantee, where the mesher, not a
    # lattice, fills it: minutes, not a finding.
    if (isinstance(budget, int) and cdt.npoints + 10_000 < budget < 2**63) or budget is None:
        budget = cdt.npoints + 10_000
    kwargs["max_points"] = budget
    angle = d.pick((20.0, 0.0, 25.0, 33.0, 40.0, -5.0, np.nan, "20", d.scalar()))
    max_area, max_edge = d.positive(), d.positive()
    graded = d.int(0, 3)
    if graded == 1:
        m = cdt.nsimplex
        kwargs["triangle_max_area"] = d.pick(
            (d.floats(m, 1).reshape(-1), np.abs(d.floats(m, 1)).reshape(-1), [1.0], "a")
        )
    elif graded == 2:
        scale = d.scalar()
        kwargs["size"] = d.pick(
            (
                lambda xy: np.full(len(xy), scale),
                lambda xy: np.abs(xy[:, 0]) + 1e-3,
                lambda xy: np.ones(len(xy) + 1),
                lambda xy: "x",
                1.0,
            )
        )
    note("refine", cdt, angle, max_area, max_edge, kwargs)
    return cdt.refine(angle, max_area, max_edge, **kwargs)


def use_voronoi(d: Draw, vor: pdl.Voronoi) -> None:
    for name in (
        "point_region",
        "vertices",
        "ridge_points",
        "ridge_vertices",
        "points",
        "ridge_directions",
        "regions",
    ):
        getattr(vor, name)
    if d.bool():
        within = d.within()
        note("cells", within)
        use_cells(d, vor.cells(within))
    elif d.bool():
        plot(d, vor)


def use_cells(d: Draw, cells: pdl.VoronoiCells) -> None:
    cells.areas  # noqa: B018
    if len(cells):
        with index_error_allowed():
            cells.polygon(d.int(-len(cells) - 1, len(cells)))
    if d.bool():
        cells.to_shapely()
    elif d.int(0, 5) == 0:
        plot(d, cells)


def use_graph(d: Draw, graph: pdl.Graph) -> None:
    graph.to_scipy_sparse()
    if isinstance(graph, pdl.SpanningTree):
        graph.total_length  # noqa: B018


def use_batch(d: Draw, batch: Any) -> None:
    repr(batch)
    batch.ok  # noqa: B018
    for item in batch:
        if item is not None and d.int(0, 3) == 0:
            (use_delaunay if isinstance(item, pdl.Delaunay) else use_constrained)(d, item)
    with index_error_allowed():
        batch[d.int(-len(batch) - 1, len(batch))]
    piece = batch[d.int(-2, len(batch)) : d.int(-2, len(batch) + 1) : d.pick((None, 1, 2, -1))]
    step = d.int(0, 2)
    if step == 0:
        type(batch).concatenate([piece, batch][: d.int(0, 2)])
    elif step == 1:
        pickle.loads(pickle.dumps(piece))


def note(*what: Any) -> None:
    """With FUZZ_DEBUG set, the arguments of a call, to turn a saved input into a test."""
    if DEBUG:
        with np.printoptions(threshold=1000, precision=17):
            print(*(repr(x) for x in what), file=sys.stderr)


@contextlib.contextmanager
def index_error_allowed() -> Iterator[None]:
    try:
        yield
    except IndexError:
        pass


def plot(d: Draw, obj: Any) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    try:
        obj.plot(**d.pick(({}, {"color": "red"}, {"voronoi": True}, {"bogus": object()})))
    finally:
        plt.close("all")


# -- the entry points ---------------------------------------------------------------------------


GRAPHS = (pdl.gabriel_graph, pdl.relative_neighborhood_graph, pdl.euclidean_mst)


def fuzz_delaunay(d: Draw) -> None:
    use_delaunay(d, pdl.Delaunay(d.points(), progress=d.progress()))


def fuzz_constrained(d: Draw) -> None:
    points = d.points()
    n = len(points) if hasattr(points, "__len__") else 0
    kwargs: dict[str, Any] = {}
    if d.bool():
        kwargs["holes"] = d.pick((None, [[0.5, 0.5]], d.points(), "hole", [[np.nan, 0]]))
    if d.bool():
        kwargs["conforming"] = d.pick((None, "delaunay", "gabriel", "yes", 1))
    if d.bool():
        kwargs["domain"] = d.pick((None, "hull", "enclosed", "nesting", "all", 0))
    if d.bool():
        kwargs["on_intersection"] = d.pick(("split", "raise", "ignore", None))
    segments = d.segments(n)
    s = len(segments) if hasattr(segments, "__len__") else 0
    if d.bool():
        kwargs["vertex_markers"] = d.pick((None, np.arange(n), [1], np.ones(n) * 0.5, "m"))
    if d.bool():
        kwargs["segment_markers"] = d.pick((None, np.arange(s) - 3, [2**40] * s, [True] * s))
    if d.bool():
        kwargs["point_attributes"] = d.pick((None, d.floats(n, 1), d.floats(n, 3), d.floats(1)))
    if d.bool():
        kwargs["regions"] = d.pick(
            (None, [(0.5, 0.5, 1.0, 0.1)], [(d.scalar(), d.scalar(), d.scalar(), d.scalar())])
        )
    cdt = pdl.ConstrainedDelaunay(points, segments, **kwargs)
    use_constrained(d, cdt)


def fuzz_polygon(d: Draw) -> None:
    polygon = d.polygon()
    exterior, holes = polygon if isinstance(polygon, tuple) else (polygon, ())
    kwargs = d.pick(({}, {"conforming": "gabriel"}, {"on_intersection": "raise"}, {"bad": 1}))
    use_constrained(d, pdl.triangulate_polygon(exterior, holes, **kwargs))


def fuzz_voronoi(d: Draw) -> None:
    of_points = d.bool()
    points = d.points()
    note("voronoi", points, of_points)
    use_voronoi(d, pdl.Voronoi(points if of_points else pdl.Delaunay(points)))


def fuzz_graphs(d: Draw) -> None:
    use_graph(d, d.pick(GRAPHS)(d.points()))


def fuzz_neighbors(d: Draw) -> None:
    if d.bool():
        pdl.nearest_neighbors(d.points())
    else:
        pdl.knn(d.points(), d.count(), d.pick((None, d.points())))


def fuzz_empty_circle(d: Draw) -> None:
    circle = pdl.largest_empty_circle(d.points(), within=d.pick((None, d.within())))
    circle.center, circle.radius, circle.sites  # noqa: B018


def fuzz_predicates(d: Draw) -> None:
    arity = d.int(3, 4)
    n = d.int(0, 6)
    args = [
        d.pick((d.floats(n), d.floats(1)[0], d.floats(n + 1), d.points())) for _ in range(arity)
    ]
    (pdl.orient2d if arity == 3 else pdl.incircle)(*args)


def batch_sets(d: Draw) -> Any:
    form = d.int(0, 3)
    if form == 0:
        return [d.points() for _ in range(d.int(0, 5))]
    if form == 1:
        return np.stack([d.floats(5) for _ in range(d.int(1, 4))])
    if form == 2:
        return d.floats(d.int(0, MAX_ROWS))  # flat, with offsets
    return d.pick((None, "sets", 3, [[[0, 0]], "x"], iter([d.floats(4)])))


def batch_kwargs(d: Draw) -> dict[str, Any]:
    kwargs: dict[str, Any] = {}
    if d.bool():
        kwargs["workers"] = d.count()
    if d.bool():
        kwargs["errors"] = d.pick(("raise", "collect", "ignore", None))
    if d.bool():
        kwargs["progress"] = d.progress()
    return kwargs


def fuzz_triangulate_many(d: Draw) -> None:
    sets = batch_sets(d)
    kwargs = batch_kwargs(d)
    if d.bool():
        kwargs["chunk_size"] = d.count()
    if d.bool():
        n = len(sets) if isinstance(sets, np.ndarray) else 0
        kwargs["offsets"] = d.pick(([0, n], [0, n // 2, n], [n, 0], d.segments(n), "0"))
    use_batch(d, pdl.triangulate_many(sets, **kwargs))


def fuzz_iter_triangulate_many(d: Draw) -> None:
    kwargs = batch_kwargs(d)
    kwargs["chunk_size"] = d.count()
    for batch in pdl.iter_triangulate_many(batch_sets(d), **kwargs):
        use_batch(d, batch)


def fuzz_polygon_batch(d: Draw) -> None:
    polygons = [d.polygon() for _ in range(d.int(0, 4))]
    kwargs = batch_kwargs(d)
    for name in ("min_angle", "max_area", "max_edge"):
        if d.bool():
            kwargs[name] = d.positive()
    if d.bool():
        kwargs["on_intersection"] = d.pick(("split", "raise", 1))
    if d.bool():
        kwargs["conforming"] = d.pick((None, "delaunay", "gabriel", "no"))
    # As in refine(): the default budget (10 million points) is filled by the mesher, not a
    # lattice, on a polygon that no budget satisfies (a strip 0.75 wide and 1e300 long, whose
    # width is under 16 ulps of its base, so the estimate does not refuse it): minutes, not a
    # finding. Budgets that are no count still test the checks.
    budget = d.pick((None, 200, d.count(), -1, "1"))
    too_many = budget is None or (isinstance(budget, int) and budget > 20_000)
    kwargs["max_points"] = 20_000 if too_many else budget
    # Per-polygon marks: plausible ones (a marker per vertex, one attribute column, a seed) or junk.
    sizes = [
        len(np.asarray(p[0] if isinstance(p, tuple) else p).reshape(-1)) // 2 for p in polygons
    ]
    if d.bool():
        kwargs["vertex_markers"] = d.pick(
            (
                [np.arange(k) for k in sizes],
                [None] * len(sizes),
                [[1]],
                "m",
                [None] * (len(sizes) + 1),
            )
        )
    if d.bool():
        kwargs["point_attributes"] = d.pick(([d.floats(k, 1) for k in sizes], [np.nan], None))
    if d.bool():
        kwargs["regions"] = d.pick(
            ([[[d.scalar(), d.scalar(), 1.0, d.positive()]] for _ in sizes], [[[0, 0, 1]]], [3])
        )
    note("triangulate_many_polygons", polygons, kwargs)
    use_batch(d, pdl.triangulate_many_polygons(polygons, **kwargs))


def fuzz_dask_free(d: Draw) -> None:
    """The functions pydelaunay.dask runs inside each task, which need no dask."""
    kwargs = batch_kwargs(d)
    if d.bool():
        batches = pdl_dask._triangulate_partition(batch_sets(d), **kwargs)
    else:
        batches = pdl_dask._triangulate_block(d.floats(d.int(0, 12)).reshape(-1, 2, 2), **kwargs)
    for batch in batches:
        use_batch(d, batch)


# -- pickled states -----------------------------------------------------------------------------


def _valid_objects() -> dict[str, Any]:
    rng = np.random.default_rng(0)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        tri = pdl.Delaunay(rng.random((10, 2)))
        tri.insert(rng.random((4, 2)))
        square = [[0, 0], [4, 0], [4, 4], [0, 4]]
        hole = [[1, 1], [1, 2], [2, 2], [2, 1]]
        rings = np.array(square + hole, dtype=float)
        ring_segments = [[0, 1], [1, 2], [2, 3], [3, 0], [4, 5], [5, 6], [6, 7], [7, 4]]
        return {
            "Delaunay": tri,
            "collinear": pdl.Delaunay([[0, 0], [1, 1], [2, 2]]),
            "hull": pdl.ConstrainedDelaunay(rng.random((10, 2)), [[0, 1], [2, 3], [4, 5]]),
            "nesting": pdl.ConstrainedDelaunay(rings, ring_segments, domain="nesting"),
            "refined": pdl.triangulate_polygon(square, [hole]).refine(25.0, max_area=0.5),
            "DelaunayBatch": pdl.triangulate_many(
                [rng.random((6, 2)), [[0.0, np.nan]], rng.random((3, 2))], errors="collect"
            ),
            # (With a point budget, carried in their state: a damaged polygon, a needle 1e-16
            # wide and 9e15 long, filled the default 10 million points, as refine() would.)
            "PolygonBatch": pdl.triangulate_many_polygons(
                [square, (square, [hole]), [[0, 0], [1, 0], [0, 1]]],
                max_area=1.0,
                max_points=20_000,
            ),
            "MarkedPolygonBatch": pdl.triangulate_many_polygons(
                [square, (square, [hole])],
                max_area=1.0,
                max_points=20_000,
                vertex_markers=[np.arange(4), np.arange(8)],
                point_attributes=[rng.random((4, 1)), rng.random((8, 1))],
                regions=[[[2, 2, 7.0, 0.5]], None],
            ),
        }


VALID = _valid_objects()
STATES = {kind: obj.__getstate__() for kind, obj in VALID.items()}


def _paths(state: dict[str, Any], prefix: tuple[Any, ...] = ()) -> list[tuple[Any, ...]]:
    out = []
    for name, value in state.items():
        out.append((*prefix, name))
        if isinstance(value, dict):
            out.extend(_paths(value, (*prefix, name)))
    return out


PATHS = {kind: _paths(state) for kind, state in STATES.items()}


def corrupt(d: Draw, value: Any) -> Any:
    """``value`` damaged one of many ways."""
    how = d.int(0, 12)
    a = np.array(value) if isinstance(value, (np.ndarray, list, tuple)) else None
    if how == 0:
        return d.pick((None, "tampered", 1.5, -1, 10**30, {}, [], np.nan, True))
    if how == 1:
        return d.points()
    if how == 2:
        return d.segments(d.int(0, 20))
    if a is None or a.size == 0:
        return d.pick((np.ones((3, 2)), np.arange(3), [value], {"k": value}, d.scalar()))
    if how == 3:
        return a[: d.int(0, len(a))]
    if how == 4:
        return a.reshape(-1) if a.ndim > 1 else a.reshape(-1, 1)
    if how == 5:
        return a.T.copy()
    if how == 6:
        dtype = d.pick((np.float64, np.int32, np.int64, np.uint8, np.bool_, object))
        try:
            return a.astype(dtype)
        except (OverflowError, ValueError, TypeError):  # an earlier damage put 10**30 in it
            return a
    if how == 7:
        return np.concatenate([a, a[:1]])
    if how == 8:
        return a[::-1].copy()
    flat = a.reshape(-1).copy()
    k = d.int(0, flat.size - 1)
    if flat.dtype.kind in "iu":
        flat = flat.astype(np.int64)
        flat[k] = d.pick((-1, -2, flat.max() + 1, flat.max() + 1000, 2**31 - 1, -(2**31), 0))
    elif flat.dtype.kind == "f":
        flat[k] = d.scalar()
    elif flat.dtype.kind == "b":
        flat[k] = not flat[k]
    else:
        flat = flat.astype(object)
        flat[k] = d.pick((None, "x", 1.5))
    return flat.reshape(a.shape)


def _replace(state: Any, path: tuple[Any, ...], value: Any, delete: bool) -> Any:
    if not isinstance(state, dict):  # an earlier damage replaced the parent
        return value
    out = dict(state)
    if len(path) == 1:
        if delete:
            out.pop(path[0], None)
        else:
            out[path[0]] = value
    else:
        out[path[0]] = _replace(out.get(path[0]), path[1:], value, delete)
    return out


def fuzz_setstate(d: Draw) -> None:
    kind = d.pick(sorted(STATES))
    state: Any = STATES[kind]
    for _ in range(d.int(1, 3)):
        path = d.pick(PATHS[kind])
        value: Any = state
        for name in path:
            value = value.get(name) if isinstance(value, dict) else None
        form = d.int(0, 9)
        if form == 0:
            state = _replace(state, path, None, delete=True)
        elif form == 1:
            state = {**state, "extra": d.scalar()}
        else:
            state = _replace(state, path, corrupt(d, value), delete=False)
    if d.int(0, 15) == 0:
        state = d.pick((None, [], "state", 3, (state,)))
    note("setstate", kind, state)
    fresh = object.__new__(type(VALID[kind]))
    fresh.__setstate__(state)
    if isinstance(fresh, pdl.Delaunay):
        use_delaunay(d, fresh)
    elif isinstance(fresh, pdl.ConstrainedDelaunay):
        use_constrained(d, fresh)
    else:
        use_batch(d, fresh)


ENTRY_POINTS: tuple[Callable[[Draw], None], ...] = (
    fuzz_delaunay,
    fuzz_constrained,
    fuzz_polygon,
    fuzz_voronoi,
    fuzz_graphs,
    fuzz_neighbors,
    fuzz_empty_circle,
    fuzz_predicates,
    fuzz_triangulate_many,
    fuzz_iter_triangulate_many,
    fuzz_polygon_batch,
    fuzz_dask_free,
    fuzz_setstate,
    fuzz_setstate,  # the states have the most fields to damage: twice the share
)


def test_one_input(data: bytes) -> None:
    d = Draw(data)
    entry = d.pick(ENTRY_POINTS)
    if DEBUG:
        print("entry point:", entry.__name__, file=sys.stderr)
        faulthandler.dump_traceback_later(10, repeat=True)  # where a slow input spends its time
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            entry(d)
        except REJECTIONS:
            pass


def main() -> None:
    np.seterr(all="ignore")
    atheris.Setup(sys.argv, test_one_input)
    atheris.Fuzz()


if __name__ == "__main__":
    main()
