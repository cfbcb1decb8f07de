"""Pickled states: a round trip gives identical arrays for every object type, and a tampered
state is a ValueError or TypeError, never a crash in the compiled core (issue 11, section 4).

The tampering runs in a child interpreter (``run_isolated``), where a crash is a segfault that
fails one test instead of ending the run.
"""

from __future__ import annotations

import copy
import pickle
import re
import warnings
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

import pydelaunay as pdl
from cdt_helpers import CDT_ARRAYS, assert_same_arrays, assert_same_cdt, run_isolated

DELAUNAY_ARRAYS = (
    "points",
    "simplices",
    "neighbors",
    "vertex_of_point",
    "vertices",
    "edges",
    "hull_vertices",
    "convex_hull",
    "vertex_to_simplex",
    "circumcenters",
)
VORONOI_ARRAYS = ("points", "vertices", "ridge_points", "ridge_vertices", "point_region")


def round_trip(x: Any) -> Any:
    return pickle.loads(pickle.dumps(x))


# -- the objects ---------------------------------------------------------------------------------


def square_with_hole() -> tuple[list[list[float]], list[list[float]]]:
    return [[0, 0], [4, 0], [4, 4], [0, 4]], [[1, 1], [1, 2], [2, 2], [2, 1]]


def crossing_soup(rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    points = rng.random((12, 2))
    return points, np.array([[0, 1], [2, 3], [4, 5], [6, 7], [1, 8]])


def constrained_meshes(rng: np.random.Generator) -> dict[str, pdl.ConstrainedDelaunay]:
    """One of every kind: each domain rule, crossings, conforming, refined (hull domain or
    not, refined twice), a polygon."""
    exterior, hole = square_with_hole()
    points, segments = crossing_soup(rng)
    rings = np.array(exterior + hole, dtype=float)
    ring_segments = [[0, 1], [1, 2], [2, 3], [3, 0], [4, 5], [5, 6], [6, 7], [7, 4]]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        hull = pdl.ConstrainedDelaunay(points, segments)
        meshes = {
            "hull": hull,
            "enclosed": pdl.ConstrainedDelaunay(rings, ring_segments, holes=[[1.5, 1.5]]),
            "nesting": pdl.ConstrainedDelaunay(rings, ring_segments, domain="nesting"),
            "conforming": pdl.ConstrainedDelaunay(points, segments, conforming="gabriel"),
            "polygon": pdl.triangulate_polygon(exterior, holes=[hole]),
            "refined hull": hull.refine(20.0, max_area=0.002),
            "refined polygon": pdl.triangulate_polygon(exterior, holes=[hole]).refine(
                25.0, max_area=0.05
            ),
        }
        meshes["refined twice"] = meshes["refined hull"].refine(25.0, max_edge=0.05)
    return meshes


def polygon_batch() -> Any:
    exterior, hole = square_with_hole()
    polygons = [exterior, (exterior, [hole]), [[0, 0], [1, 0], [0, 1]]]
    return pdl.triangulate_many_polygons(polygons, max_area=0.5)


def delaunay_batch() -> Any:
    rng = np.random.default_rng(3)
    sets = [rng.random((n, 2)) for n in (30, 1, 3, 12)]
    sets.append(np.array([[0.0, np.nan]]))
    sets.append(np.array([[0.0, 0.0], [1.0, 1.0], [2.0, 2.0], [0.0, 0.0]]))
    return pdl.triangulate_many(sets, errors="collect")


# -- 2. a round trip gives identical arrays -----------------------------------------------------


@pytest.mark.parametrize("kind", list(constrained_meshes(np.random.default_rng(0))))
def test_every_kind_of_constrained_mesh_comes_back_identical(kind: str) -> None:
    mesh = constrained_meshes(np.random.default_rng(0))[kind]
    back = round_trip(mesh)
    assert type(back) is pdl.ConstrainedDelaunay
    assert_same_cdt(back, mesh)
    queries = np.random.default_rng(1).random((200, 2)) * 4
    np.testing.assert_array_equal(back.find_simplex(queries), mesh.find_simplex(queries))
    # a second round trip, and one of the copy
    assert_same_cdt(round_trip(back), mesh)
    assert_same_cdt(round_trip(copy.copy(mesh)), mesh)


def test_a_refined_hull_mesh_keeps_its_triangles() -> None:
    # The known failure: boundary points a rounding error inside the hull came back with
    # sliver triangles between them and the hull, when rebuilt from points and pieces.
    rng = np.random.default_rng(7)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        mesh = pdl.ConstrainedDelaunay(rng.random((60, 2)), [[0, 1], [2, 3]]).refine(
            20.0, max_area=0.0005
        )
    back = round_trip(mesh)
    assert back.nsimplex == mesh.nsimplex
    assert_same_cdt(back, mesh)


def test_a_lloyd_mesh_comes_back_identical() -> None:
    rng = np.random.default_rng(1)
    cdt = pdl.ConstrainedDelaunay(rng.random((40, 2)), [[0, 1], [2, 3], [4, 5]])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # min_angle 25 is above the mesher's guarantee
        mesh = cdt.refine(25.0, max_area=0.01, lloyd_iterations=3)
    assert_same_cdt(round_trip(mesh), mesh)


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    points=arrays(np.float64, st.tuples(st.integers(3, 25), st.just(2)), elements=st.floats(0, 1)),
    seed=st.integers(0, 2**16),
    domain=st.sampled_from(["hull", "enclosed", "nesting"]),
    conforming=st.sampled_from([None, "delaunay", "gabriel"]),
    refine=st.booleans(),
)
def test_random_constrained_meshes_round_trip(
    points: np.ndarray, seed: int, domain: str, conforming: str | None, refine: bool
) -> None:
    rng = np.random.default_rng(seed)
    n = len(points)
    segments = rng.integers(0, n, size=(rng.integers(0, 6), 2))
    segments = segments[(points[segments[:, 0]] != points[segments[:, 1]]).any(axis=1)]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        mesh = pdl.ConstrainedDelaunay(points, segments, domain=domain, conforming=conforming)
        if refine:
            mesh = mesh.refine(20.0, max_points=mesh.npoints + 200)
    assert_same_cdt(round_trip(mesh), mesh)


@settings(max_examples=25, deadline=None)
@given(
    points=arrays(np.float64, st.tuples(st.integers(0, 40), st.just(2)), elements=st.floats(-5, 5)),
    split=st.integers(0, 40),
    grid=st.booleans(),
)
def test_random_delaunay_and_voronoi_round_trip(points: np.ndarray, split: int, grid: bool) -> None:
    if grid:
        points = np.round(points)  # duplicates, cocircular and collinear points
    tri = pdl.Delaunay(points[:split])
    tri.insert(points[split:])
    back = round_trip(tri)
    assert_same_arrays(back, tri, DELAUNAY_ARRAYS)
    assert back.dimension == tri.dimension
    if len(tri.vertices):
        vor, vor_back = pdl.Voronoi(tri), pdl.Voronoi(back)
        assert_same_arrays(vor_back, vor, VORONOI_ARRAYS)
        assert vor_back.regions == vor.regions


def test_batches_and_their_items_round_trip() -> None:
    for batch in (delaunay_batch(), polygon_batch()):
        back = round_trip(batch)
        assert_same_arrays(back, batch, type(batch)._arrays)
        assert back.errors == batch.errors and back.start == batch.start
        assert_same_arrays(round_trip(batch[1:]), batch[1:], type(batch)._arrays)
        for k, item in enumerate(batch):
            if item is None:
                continue
            names = CDT_ARRAYS if isinstance(item, pdl.ConstrainedDelaunay) else DELAUNAY_ARRAYS
            assert_same_arrays(round_trip(item), item, names)
            assert_same_arrays(back[k], item, names)


def test_every_public_method_works_after_a_round_trip() -> None:
    rng = np.random.default_rng(5)
    points = rng.random((50, 2))
    tri = round_trip(pdl.Delaunay(points[:30]))
    tri.insert(points[30:])
    reference = pdl.Delaunay(points[:30])
    reference.insert(points[30:])
    assert_same_arrays(tri, reference, DELAUNAY_ARRAYS)
    queries = rng.random((20, 2))
    np.testing.assert_array_equal(tri.find_simplex(queries), reference.find_simplex(queries))
    np.testing.assert_array_equal(tri.nearest_vertex(queries), reference.nearest_vertex(queries))
    for function in (pdl.nearest_neighbors, pdl.euclidean_mst, pdl.gabriel_graph):
        result = function(tri)
        expected = function(reference)
        for a, b in zip(np.atleast_1d(result), np.atleast_1d(expected)):
            np.testing.assert_array_equal(getattr(a, "edges", a), getattr(b, "edges", b))
    np.testing.assert_array_equal(pdl.knn(tri, 3, queries)[0], pdl.knn(reference, 3, queries)[0])
    circle = pdl.largest_empty_circle(tri)
    assert circle.radius == pdl.largest_empty_circle(reference).radius
    cells = pdl.Voronoi(tri).cells(clip=(0, 0, 1, 1))
    assert cells.areas.sum() == pytest.approx(1.0)
    _indptr, indices = tri.vertex_neighbor_vertices
    np.testing.assert_array_equal(indices, reference.vertex_neighbor_vertices[1])

    for mesh in constrained_meshes(rng).values():
        back = round_trip(mesh)
        assert back.find_simplex(queries).shape == (20,)
        assert back.smallest_angle == mesh.smallest_angle
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            again = back.refine(20.0, max_points=back.npoints + 50)
            expected = mesh.refine(20.0, max_points=mesh.npoints + 50)
        assert_same_cdt(again, expected)
        assert repr(back) == repr(mesh)

    batch = round_trip(delaunay_batch())
    assert pdl.nearest_neighbors(batch[0])[0].shape == (30,)
    assert pdl.Voronoi(batch[0]).cells(clip=(0, 0, 1, 1)).areas.sum() == pytest.approx(1.0)
    polygons = round_trip(polygon_batch())
    assert polygons[1].region.shape == (polygons[1].nsimplex,)
    assert polygons[1].find_simplex([[0.5, 0.5], [1.5, 1.5]]).tolist()[1] == -1


# -- 1. a tampered state is an error, never a crash --------------------------------------------


def _objects() -> dict[str, Any]:
    """One small object of each pickled type."""
    rng = np.random.default_rng(2)
    tri = pdl.Delaunay(rng.random((12, 2)))
    tri.insert(rng.random((5, 2)))
    meshes = constrained_meshes(rng)
    return {
        "Delaunay": tri,
        "ConstrainedDelaunay": meshes["hull"],
        "refined": meshes["refined polygon"],
        "DelaunayBatch": delaunay_batch(),
        "PolygonBatch": polygon_batch(),
    }


def _fields(state: dict[str, Any], prefix: tuple[str, ...] = ()) -> list[tuple[str, ...]]:
    out = []
    for name, value in state.items():
        out.append((*prefix, name))
        if isinstance(value, dict) and name != "errors":
            out.extend(_fields(value, (*prefix, name)))
    return out


TAMPERINGS = (
    "out of range",
    "negative",
    "nan",
    "wrong shape",
    "wrong dtype",
    "truncated",
    "swap columns",
    "string",
    "none",
    "one value",
)


def _tampered(value: Any, how: str, rng: np.random.Generator) -> Any:
    if how == "string":
        return "tampered"
    if how == "none":
        return None
    if isinstance(value, dict):
        return {**value, 10**9: "x"} if how == "out of range" else []
    if isinstance(value, (bool, np.bool_)):
        return 2 if how == "out of range" else -1
    if np.isscalar(value) or value is None:
        return {
            "out of range": 10**30,
            "negative": -3,
            "nan": float("nan"),
            "wrong dtype": 1.5,
        }.get(how, [value])
    a = np.array(value)
    if how == "wrong dtype":
        return a.astype(np.float64) + 0.5 if a.dtype.kind in "iub" else a.astype(np.int32)
    if how == "wrong shape":
        return a.reshape(-1) if a.ndim > 1 else a.reshape(-1, 1)
    if how == "truncated":
        return a[:-1]
    if how == "swap columns":
        return a[:, ::-1].copy() if a.ndim == 2 else a[::-1].copy()
    if a.size == 0:
        return np.ones((3, *a.shape[1:]), dtype=a.dtype)
    flat = a.reshape(-1).copy()
    k = int(rng.integers(0, flat.size))
    if how == "nan":
        flat = flat.astype(np.float64)
        flat[k] = np.nan
    elif a.dtype == np.bool_:
        flat[k] = not flat[k]
    elif how == "out of range":
        flat[k] = flat.max() + int(rng.integers(1, 100)) if a.dtype.kind in "iu" else 1e300
    elif how == "negative":
        flat[k] = -int(rng.integers(2, 100))
    else:  # one value: another one of the array's
        flat[k] = flat[int(rng.integers(0, flat.size))]
    return flat.reshape(a.shape)


def _set(state: dict[str, Any], path: tuple[str, ...], value: Any) -> dict[str, Any]:
    out = dict(state)
    if len(path) == 1:
        out[path[0]] = value
    else:
        out[path[0]] = _set(out[path[0]], path[1:], value)
    return out


def _use(obj: Any) -> None:
    """Every reader that the compiled core serves, on an accepted state."""
    items = list(obj) if hasattr(obj, "errors") else [obj]
    queries = np.array([[0.5, 0.5], [0.1, 0.9], [3.0, 3.0]])
    for item in items:
        if item is None:
            continue
        item.find_simplex(queries)
        if isinstance(item, pdl.Delaunay):
            item.vertex_neighbor_vertices  # noqa: B018
            item.nearest_vertex(queries)
            pdl.nearest_neighbors(item)
            pdl.euclidean_mst(item)
            pdl.gabriel_graph(item)
            if item.npoints:
                pdl.largest_empty_circle(item)
            if len(item.vertices) > 1:
                pdl.knn(item, 1, queries)
            vor = pdl.Voronoi(item)
            vor.regions  # noqa: B018
            vor.cells(clip=(-1, -1, 2, 2))
        else:
            for name in CDT_ARRAYS:
                getattr(item, name)
            item.refine(20.0, max_points=item.npoints + 20)


def _check(kind: str, path: tuple[str, ...], how: str, seed: int) -> str:
    """Tamper with one field of one object's state and unpickle it: "rejected" (ValueError or
    TypeError), "refused on use" (one as clear from a reader), or "accepted" after every
    reader ran on it."""
    obj = _objects()[kind]
    state = obj.__reduce_ex__(2)[2]
    value: Any = state
    for name in path:
        value = value[name]
    tampered = _set(state, path, _tampered(value, how, np.random.default_rng(seed)))
    cls = pdl.Delaunay if kind == "Delaunay" else type(obj)
    if kind == "refined":
        cls = pdl.ConstrainedDelaunay
    fresh = object.__new__(cls)
    try:
        fresh.__setstate__(tampered)
    except (ValueError, TypeError):
        return "rejected"
    # A state whose damage only a later call meets (a polygon batch's point moved to 1e300,
    # then refined) must be refused there as clearly: a ValueError or TypeError, no crash.
    try:
        _use(fresh)
    except (ValueError, TypeError):
        return "refused on use"
    return "accepted"


def _explore(max_examples: int) -> None:
    """The hypothesis search, run in the child interpreter."""
    cases = [
        (kind, path) for kind, obj in _objects().items() for path in _fields(obj.__getstate__())
    ]
    seen: dict[str, int] = {}

    @settings(max_examples=max_examples, deadline=None, database=None)
    @given(
        case=st.sampled_from(cases),
        how=st.sampled_from(TAMPERINGS),
        seed=st.integers(0, 2**16),
    )
    def run(case: tuple[str, tuple[str, ...]], how: str, seed: int) -> None:
        outcome = _check(*case, how, seed)
        seen[outcome] = seen.get(outcome, 0) + 1

    run()
    # Every field, every way, once each, then the random search's outcome counts.
    for kind, path in cases:
        for how in TAMPERINGS:
            outcome = _check(kind, path, how, 0)
            seen[outcome] = seen.get(outcome, 0) + 1
    print("OUTCOMES", seen)


def test_tampered_states_are_errors_not_crashes() -> None:
    here = Path(__file__).parent
    done = run_isolated(
        f"""
        import sys
        sys.path.insert(0, {str(here)!r})
        import test_pickle_hardening
        test_pickle_hardening._explore(150)
        """,
        timeout=600,
    )
    assert done.returncode == 0, done.stderr[-3000:]
    assert "'rejected'" in done.stdout, done.stdout


@pytest.mark.parametrize(
    ("make", "field", "value", "message"),
    [
        (
            "batch",
            "simplices",
            lambda a: a + 1000,
            r"simplices has an index out of range .* at row 0",
        ),
        ("batch", "point_offsets", lambda a: a[::-1].copy(), r"point_offsets must not decrease"),
        ("batch", "neighbors", lambda a: a[:, [1, 0, 2]], r"neighbors does not match"),
        (
            "cdt",
            "segments",
            lambda a: np.array([[0, 0]]),
            r"segments has a zero-length segment at row 0",
        ),
        (
            "cdt",
            "points",
            lambda a: np.where(np.arange(len(a))[:, None] == 2, np.nan, a),
            r"points has a non-finite coordinate \(nan\) at row 2",
        ),
        ("cdt", "sources", lambda a: np.array([0]), r"sources must have one entry per segment"),
        (
            "delaunay",
            "batch_ends",
            lambda a: [a[-1] + 5],
            r"batch_ends must end at the number of points",
        ),
    ],
)
def test_tampered_states_name_the_field_and_row(
    make: str, field: str, value: Any, message: str
) -> None:
    rng = np.random.default_rng(0)
    obj = {
        "batch": lambda: pdl.triangulate_many([rng.random((10, 2)), rng.random((8, 2))]),
        "cdt": lambda: pdl.ConstrainedDelaunay(rng.random((10, 2)), [[0, 1], [2, 3]]),
        "delaunay": lambda: pdl.Delaunay(rng.random((10, 2))),
    }[make]()
    state = obj.__getstate__()
    state[field] = value(state[field])
    with pytest.raises(ValueError, match=message):
        object.__new__(type(obj)).__setstate__(state)


@pytest.mark.parametrize("kind", ["DelaunayBatch", "PolygonBatch"])
@pytest.mark.parametrize(
    ("field", "damage", "message"),
    [
        ("points", lambda a, row: a.__setitem__((row, 1), np.inf), "points has a non-finite"),
        ("simplices", lambda a, row: a.__setitem__((row, 2), 10**6), "simplices has an index"),
        ("simplices", lambda a, row: a.__setitem__((row, 2), a[row, 0]), "repeated corner"),
        ("neighbors", lambda a, row: a.__setitem__((row, 0), 10**6), "neighbors has an index"),
        ("neighbors", lambda a, row: a.__setitem__(row, a[row, [1, 2, 0]]), "does not match"),
        ("vertex_of_point", lambda a, row: a.__setitem__(row, row + 5), "vertex_of_point has"),
    ],
)
def test_a_tampered_batch_row_is_named_with_its_set(kind, field, damage, message) -> None:
    """The compiled check names the batch-wide row it found and the set that row is in: a
    row of the largest set, damaged one way at a time, the other sets good."""
    batch = delaunay_batch() if kind == "DelaunayBatch" else polygon_batch()
    state = batch.__getstate__()
    offsets = state[
        "simplex_offsets"
        if field in ("simplices", "neighbors")
        else "input_offsets"
        if field == "vertex_of_point" and kind == "PolygonBatch"
        else "point_offsets"
    ]
    k = int(np.argmax(np.diff(offsets)))
    row = int(offsets[k]) + 1
    values = np.array(state[field])
    damage(values, row)
    state[field] = values
    fresh = object.__new__(type(batch))
    with pytest.raises(ValueError, match=rf"{message}.* at row (\d+) \(set {k}\)") as info:
        fresh.__setstate__(state)
    found = re.search(r"at row (\d+)", str(info.value))
    assert found is not None and offsets[k] <= int(found.group(1)) < offsets[k + 1]


@pytest.mark.parametrize("kind", ["DelaunayBatch", "PolygonBatch"])
def test_a_batch_state_whose_triangles_do_not_turn_left_is_refused(kind: str) -> None:
    """A state whose points were moved so that triangles collapse (the fuzz harness's find:
    six points at the origin, five triangles on them, and the Voronoi diagram of that set
    divided by their zero area) or flip: the first such triangle is named with its set."""
    batch = delaunay_batch() if kind == "DelaunayBatch" else polygon_batch()
    state = batch.__getstate__()
    offsets = state["point_offsets"]
    k = int(np.argmax(np.diff(state["simplex_offsets"])))
    for moved in (np.zeros(2), None):
        points = np.array(state["points"])
        if moved is None:
            points[offsets[k] : offsets[k + 1], 0] *= -1  # mirrored: every triangle clockwise
        else:
            points[offsets[k] : offsets[k + 1]] = moved
        fresh = object.__new__(type(batch))
        with pytest.raises(ValueError, match=rf"not counter-clockwise .* at row (\d+) \(set {k}\)"):
            fresh.__setstate__({**state, "points": points})


def test_a_polygon_batch_whose_points_were_moved_is_refused_when_its_pieces_are_asked_for() -> None:
    """Points moved in the state (the fuzz harness's find): the triangles still index the right
    rows, but the input no longer triangulates to them, and the pieces rebuilt from the input
    indexed points beyond the mesh's (IndexError in plot). Moved by a scaling and a shift, so
    that every triangle still turns counter-clockwise (random points are refused at once)."""
    square = [[0, 0], [4, 0], [4, 4], [0, 4]]
    hole = [[1, 1], [1, 3], [3, 3], [3, 1]]
    batch = pdl.triangulate_many_polygons([(square, [hole]), square], max_area=1.0)
    state = batch.__getstate__()
    state["points"] = 2.0 * state["points"] + [10.0, 0.0]
    fresh = object.__new__(type(batch))
    fresh.__setstate__(state)
    with pytest.raises(ValueError, match="not the triangulation of its input"):
        fresh[0].constraint_edges  # noqa: B018
