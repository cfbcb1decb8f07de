"""Shared checks and fixtures: Delaunay validity by the theory, brute-force references and a
fixed corpus of degenerate inputs.

The checks use the library's exact predicates (themselves tested against rational arithmetic
in test_predicates.py) and numpy; they never trust the arrays they check to be consistent.
"""

from __future__ import annotations

import copy
import pickle
from collections.abc import Callable
from fractions import Fraction

import numpy as np
import pytest
from numpy.typing import ArrayLike

import pydelaunay as pdl

# -- small references --------------------------------------------------------------------------


def triangle_set(simplices: np.ndarray) -> set[tuple[int, ...]]:
    """Triangles as a set of sorted vertex triples (row order and rotation forgotten)."""
    return set(map(tuple, np.sort(np.asarray(simplices), axis=1).tolist()))


def edge_set(edges: np.ndarray) -> set[tuple[int, ...]]:
    """Undirected edges as a set of sorted pairs."""
    return set(map(tuple, np.sort(np.asarray(edges), axis=1).tolist()))


def lowest_equal_index(points: np.ndarray) -> np.ndarray:
    """For each row, the lowest index of a row with equal coordinates (== semantics, so -0.0
    equals 0.0), by sorting rather than hashing bytes."""
    points = np.asarray(points, dtype=np.float64)
    n = len(points)
    order = np.lexsort((np.arange(n), points[:, 1], points[:, 0]))
    s = points[order]
    starts = np.ones(n, dtype=bool)
    starts[1:] = (s[1:] != s[:-1]).any(axis=1)
    group_first = order[np.flatnonzero(starts)][np.cumsum(starts) - 1]
    out = np.empty(n, dtype=np.int64)
    out[order] = group_first
    return out


def shoelace(polygon: np.ndarray) -> float:
    """Signed area of a closed polygon given by its vertex loop (positive if CCW)."""
    x, y = polygon[:, 0], polygon[:, 1]
    return 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))


def normalized(points: np.ndarray) -> np.ndarray:
    """Points mapped affinely onto [0, 1]^2, axis by axis.

    An affine map keeps a tiling a tiling and multiplies all areas by one factor, so area
    checks stay meaningful; it avoids underflow (1e-300), overflow (1e200) and cancellation
    (1e15 offsets, slivers) in float area sums.
    """
    if len(points) == 0:
        return points
    lo = points.min(axis=0)
    span = points.max(axis=0) - lo
    span[span == 0] = 1.0
    return (points - lo) / span


def rational(v: float | Fraction) -> Fraction:
    """A float (numpy's included) as the exact Fraction it stands for; Fractions unchanged."""
    return v if isinstance(v, Fraction) else Fraction(float(v))


def exact_orient(a: ArrayLike, b: ArrayLike, c: ArrayLike) -> int:
    """Sign of the orientation of (a, b, c), with rational arithmetic (coordinates may be
    floats or Fractions)."""
    ax, ay, bx, by, cx, cy = (rational(v) for v in (*a, *b, *c))
    det = (bx - ax) * (cy - ay) - (by - ay) * (cx - ax)
    return (det > 0) - (det < 0)


def exact_incircle(a: ArrayLike, b: ArrayLike, c: ArrayLike, d: ArrayLike) -> int:
    """Sign of the in-circle determinant of (a, b, c; d), with rational arithmetic:
    +1 if d is inside the circle through a, b, c taken counter-clockwise."""
    dx, dy = Fraction(float(d[0])), Fraction(float(d[1]))
    rows = []
    for p in (a, b, c):
        px, py = Fraction(float(p[0])) - dx, Fraction(float(p[1])) - dy
        rows.append((px, py, px * px + py * py))
    (a0, a1, a2), (b0, b1, b2), (c0, c1, c2) = rows
    det = a0 * (b1 * c2 - b2 * c1) - a1 * (b0 * c2 - b2 * c0) + a2 * (b0 * c1 - b1 * c0)
    return (det > 0) - (det < 0)


def expected_dimension(points: np.ndarray) -> int:
    """Affine dimension of a point set, decided with exact orientation tests."""
    points = np.asarray(points, dtype=np.float64)
    if len(points) == 0:
        return -1
    distinct = points[lowest_equal_index(points) == np.arange(len(points))]
    if len(distinct) == 1:
        return 0
    a, b = distinct[0], distinct[1]
    return 2 if np.any(pdl.orient2d(a, b, distinct) != 0) else 1


def interior_edge_pairs(tri: pdl.Delaunay) -> tuple[np.ndarray, ...]:
    """(j, i, k, i2) for every ordered pair of adjacent triangles: k = neighbors[j, i] and
    neighbors[k, i2] = j (i2 = -1 if k does not point back)."""
    nb = tri.neighbors
    j, i = np.nonzero(nb >= 0)
    k = nb[j, i]
    back = nb[k] == j[:, None]
    i2 = np.where(back.any(axis=1), np.argmax(back, axis=1), -1)
    return j, i, k, i2


def opposite_incircle(tri: pdl.Delaunay) -> tuple[np.ndarray, np.ndarray]:
    """For every ordered pair of adjacent triangles (j, k): the exact in-circle sign of k's
    vertex opposite the shared edge against triangle j, and that vertex."""
    j, _, k, i2 = interior_edge_pairs(tri)
    p, s = tri.points, tri.simplices
    opposite = s[k, i2]
    return pdl.incircle(p[s[j, 0]], p[s[j, 1]], p[s[j, 2]], p[opposite]), opposite


def is_unique_delaunay(tri: pdl.Delaunay) -> bool:
    """True when no interior edge is cocircular with its two triangles: then the Delaunay
    triangulation of the points is unique and any correct implementation must find it."""
    return bool(np.all(opposite_incircle(tri)[0] < 0))


def assert_nearest(tri: pdl.Delaunay, xi: np.ndarray, found: np.ndarray) -> None:
    """``found`` are kept vertices at the brute-force minimum distance from the queries ``xi``
    (distances compared, not indices: ties may go either way)."""
    xi = np.asarray(xi, dtype=np.float64).reshape(-1, 2)
    found = np.asarray(found).reshape(-1)
    v = tri.vertices
    assert np.all(tri.vertex_of_point[found] == found), "nearest_vertex returned a non-kept point"
    # hypot neither overflows nor underflows at coordinates near 1e300 or 1e-300.
    best = np.empty(len(xi))
    for start in range(0, len(xi), 1000):
        diff = xi[start : start + 1000, None, :] - tri.points[v][None, :, :]
        best[start : start + 1000] = np.hypot(diff[..., 0], diff[..., 1]).min(axis=1)
    diff = xi - tri.points[found]
    got = np.hypot(diff[:, 0], diff[:, 1])
    np.testing.assert_allclose(got, best, rtol=1e-12, atol=0)


def assert_located(tri: pdl.Delaunay, xi: np.ndarray, found: np.ndarray) -> None:
    """Each query with ``found >= 0`` lies in (or on) that triangle; each with -1 lies strictly
    outside the hull. Decided with exact orientation tests."""
    xi = np.asarray(xi, dtype=np.float64).reshape(-1, 2)
    found = np.asarray(found).reshape(-1)
    assert found.dtype == np.int32 and np.all((found >= -1) & (found < tri.nsimplex))
    inside = found >= 0
    p, s, q = tri.points, tri.simplices[found[inside]], xi[inside]
    for r in range(3):
        assert np.all(pdl.orient2d(p[s[:, r]], p[s[:, (r + 1) % 3]], q) >= 0), "not in triangle"
    out = xi[~inside]
    if len(out) == 0:
        return
    loop = tri.hull_vertices
    a, b = np.repeat(p[loop], len(out), axis=0), np.repeat(p[np.roll(loop, -1)], len(out), axis=0)
    signs = pdl.orient2d(a, b, np.tile(out, (len(loop), 1))).reshape(len(loop), len(out))
    assert np.all((signs < 0).any(axis=0)), "a point inside the hull was reported outside"


def assert_same_triangulation(t1: pdl.Delaunay, t2: pdl.Delaunay) -> None:
    """Identical arrays, row order included."""
    assert t1.dimension == t2.dimension
    for name in ("points", "simplices", "neighbors", "vertex_of_point", "hull_vertices", "edges"):
        np.testing.assert_array_equal(getattr(t1, name), getattr(t2, name), err_msg=name)


# -- validity checks ---------------------------------------------------------------------------


def _assert_vertices_and_duplicates(tri: pdl.Delaunay) -> np.ndarray:
    """vertex_of_point is the lowest equal index; vertices are the kept points. Returns them."""
    n = tri.npoints
    assert tri.points.shape == (n, 2) and tri.points.dtype == np.float64
    assert tri.vertex_of_point.dtype == np.int32 and tri.vertex_of_point.shape == (n,)
    np.testing.assert_array_equal(tri.vertex_of_point, lowest_equal_index(tri.points))
    kept = np.flatnonzero(lowest_equal_index(tri.points) == np.arange(n))
    np.testing.assert_array_equal(tri.vertices, kept)
    assert tri.dimension == expected_dimension(tri.points)
    return kept


def _assert_lower_dimensional(tri: pdl.Delaunay, kept: np.ndarray) -> None:
    """dimension < 2: no triangles; edges chain the vertices in their order along the line."""
    assert tri.simplices.shape == (0, 3) and tri.neighbors.shape == (0, 3)
    assert tri.simplices.dtype == np.int32 and tri.neighbors.dtype == np.int32
    assert tri.circumcenters.shape == (0, 2)
    chain = kept[np.lexsort((tri.points[kept, 1], tri.points[kept, 0]))]
    expected_edges = np.stack([chain[:-1], chain[1:]], axis=1)
    expected_edges.sort(axis=1)
    assert tri.edges.shape == (max(len(kept) - 1, 0), 2) and tri.edges.dtype == np.int32
    assert edge_set(tri.edges) == edge_set(expected_edges)
    np.testing.assert_array_equal(tri.hull_vertices, chain)
    np.testing.assert_array_equal(tri.convex_hull, tri.edges)


def assert_ccw_and_neighbors(tri: pdl.Delaunay) -> None:
    """Simplices counter-clockwise (exact); neighbours in range, symmetric, and sharing the edge
    they are across. Also for anything with ``points``, ``simplices`` and ``neighbors``."""
    p, s, nb = tri.points, tri.simplices, tri.neighbors
    assert s.dtype == np.int32 and nb.dtype == np.int32
    assert s.ndim == 2 and s.shape[1] == 3 and nb.shape == s.shape
    assert np.all(pdl.orient2d(p[s[:, 0]], p[s[:, 1]], p[s[:, 2]]) == 1), "a simplex is not CCW"
    assert np.all((nb >= -1) & (nb < len(s)))
    j, i, k, i2 = interior_edge_pairs(tri)
    assert np.all(i2 >= 0), "neighbour relation is not symmetric"
    # The shared edge runs a -> b in triangle j and b -> a in triangle k (both CCW).
    a, b = s[j, (i + 1) % 3], s[j, (i + 2) % 3]
    np.testing.assert_array_equal(s[k, (i2 + 1) % 3], b)
    np.testing.assert_array_equal(s[k, (i2 + 2) % 3], a)


def _assert_locally_delaunay(tri: pdl.Delaunay) -> None:
    """Every interior edge is locally Delaunay, which for a triangulation means globally."""
    inc, opposite = opposite_incircle(tri)
    bad = np.flatnonzero(inc > 0)
    assert len(bad) == 0, f"not Delaunay: vertex {opposite[bad[0]]} inside a neighbour's circle"


def _edge_keys(pairs: np.ndarray, n: int) -> np.ndarray:
    """Undirected edges as sorted int64 keys (numpy, so large triangulations stay quick)."""
    pairs = np.sort(pairs.astype(np.int64), axis=1)
    return np.sort(pairs[:, 0] * n + pairs[:, 1])


def _assert_edges(tri: pdl.Delaunay, n: int, h: int) -> None:
    e, s = tri.edges, tri.simplices
    assert e.dtype == np.int32 and e.ndim == 2 and e.shape[1] == 2
    assert np.all(e[:, 0] < e[:, 1])
    keys = _edge_keys(e, tri.npoints)
    assert np.all(np.diff(keys) > 0), "an edge is listed twice"
    from_triangles = np.concatenate([s[:, [0, 1]], s[:, [1, 2]], s[:, [2, 0]]])
    np.testing.assert_array_equal(keys, np.unique(_edge_keys(from_triangles, tri.npoints)))
    assert tri.nsimplex == 2 * n - 2 - h, "Euler: triangles != 2n - 2 - k"
    assert len(e) == 3 * n - 3 - h, "Euler: edges != 3n - 3 - k"


def _assert_hull(tri: pdl.Delaunay, kept: np.ndarray) -> None:
    p, s, nb = tri.points, tri.simplices, tri.neighbors
    loop = tri.hull_vertices
    assert loop.ndim == 1 and len(np.unique(loop)) == len(loop) >= 3
    assert loop[0] == loop.min()
    directed = set(zip(loop.tolist(), np.roll(loop, -1).tolist()))
    j, i = np.nonzero(nb == -1)
    boundary = set(zip(s[j, (i + 1) % 3].tolist(), s[j, (i + 2) % 3].tolist()))
    assert directed == boundary, "hull loop is not the boundary of the triangles"
    assert set(map(tuple, tri.convex_hull.tolist())) == directed
    # Convex and counter-clockwise, decided exactly: every vertex is on or left of every hull
    # edge, and the loop turns left somewhere.
    nxt = np.roll(loop, -1)
    block = max(1, 2_000_000 // len(kept))
    for start in range(0, len(loop), block):
        edges = slice(start, start + block)
        a, b = (np.repeat(p[ends[edges]], len(kept), axis=0) for ends in (loop, nxt))
        c = np.tile(p[kept], (len(a) // len(kept), 1))
        assert np.all(pdl.orient2d(a, b, c) >= 0), "a vertex lies outside the hull"
    assert np.any(pdl.orient2d(p[np.roll(loop, 1)], p[loop], p[nxt]) == 1)


def _assert_area_tiles_hull(tri: pdl.Delaunay) -> None:
    q = normalized(tri.points)
    t = q[tri.simplices]
    d1, d2 = t[:, 1] - t[:, 0], t[:, 2] - t[:, 0]
    areas = 0.5 * (d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0])
    hull_area = shoelace(q[tri.hull_vertices])
    assert np.isclose(areas.sum(), hull_area, rtol=1e-9, atol=1e-12)


def assert_valid_delaunay(tri: pdl.Delaunay) -> None:
    """Assert that ``tri`` is a correct Delaunay triangulation of ``tri.points``, whatever its
    dimension: duplicates kept once at their lowest index, CCW simplices, symmetric neighbours,
    every interior edge locally Delaunay (exact in-circle test), Euler's relations, hull loop
    and convex_hull consistent with the triangles, and triangle areas tiling the hull."""
    kept = _assert_vertices_and_duplicates(tri)
    if tri.dimension < 2:
        _assert_lower_dimensional(tri, kept)
        return
    assert_ccw_and_neighbors(tri)
    _assert_locally_delaunay(tri)
    np.testing.assert_array_equal(np.unique(tri.simplices), kept)
    h = len(tri.hull_vertices)
    assert np.count_nonzero(tri.neighbors == -1) == h
    _assert_edges(tri, len(kept), h)
    _assert_hull(tri, kept)
    _assert_area_tiles_hull(tri)


def assert_globally_delaunay(tri: pdl.Delaunay, chunk: int = 100_000) -> None:
    """Brute force: no vertex lies strictly inside any triangle's circumcircle (exact)."""
    p, s, v = tri.points, tri.simplices, tri.vertices
    tj, pk = np.divmod(np.arange(len(s) * len(v)), len(v))
    for start in range(0, len(tj), chunk):
        t, q = s[tj[start : start + chunk]], v[pk[start : start + chunk]]
        inc = pdl.incircle(p[t[:, 0]], p[t[:, 1]], p[t[:, 2]], p[q])
        assert np.all(inc <= 0), "a vertex lies inside a circumcircle"


def _pickled(tri: pdl.Delaunay) -> pdl.Delaunay:
    return pickle.loads(pickle.dumps(tri))


# The ways to duplicate a triangulation; each copy must be independent of the original.
CLONES: dict[str, Callable[[pdl.Delaunay], pdl.Delaunay]] = {
    "copy": copy.copy,
    "deepcopy": copy.deepcopy,
    "pickle": _pickled,
}


# -- inputs ------------------------------------------------------------------------------------


def grid(nx: int, ny: int | None = None) -> np.ndarray:
    """Integer grid points, x fastest."""
    gx, gy = np.meshgrid(np.arange(nx), np.arange(nx if ny is None else ny))
    return np.stack([gx.ravel(), gy.ravel()], axis=1).astype(np.float64)


def lattice_circle(r2: int = 5525) -> np.ndarray:
    """All integer points on the circle x^2 + y^2 = r2: exactly cocircular (5525 has 48)."""
    r = int(np.sqrt(r2))
    pts = [(x, y) for x in range(-r, r + 1) for y in range(-r, r + 1) if x * x + y * y == r2]
    return np.array(pts, dtype=np.float64)


DEGENERATE_CORPUS: dict[str, Callable[[], np.ndarray]] = {}


def _corpus_input(make: Callable[[], np.ndarray]) -> Callable[[], np.ndarray]:
    DEGENERATE_CORPUS[make.__name__] = make
    return make


def _rng() -> np.random.Generator:
    return np.random.default_rng(2024)


_LINE = np.arange(-25, 26, dtype=np.float64)


@_corpus_input
def grid_30x30() -> np.ndarray:
    return grid(30)


@_corpus_input
def grid_shuffled() -> np.ndarray:
    return _rng().permutation(grid(20))


@_corpus_input
def grid_with_duplicates() -> np.ndarray:
    g = grid(12)
    return np.concatenate([g, g[::-3], g[5:9]])


@_corpus_input
def random_with_duplicates() -> np.ndarray:
    r = _rng()
    return r.random((150, 2))[r.integers(0, 150, 400)]


@_corpus_input
def collinear() -> np.ndarray:
    return _rng().permutation(np.stack([_LINE, 3 * _LINE + 1], axis=1))


@_corpus_input
def collinear_vertical_with_duplicates() -> np.ndarray:
    y = _rng().random(20)
    return np.stack([np.zeros(40), np.concatenate([y, y[::-1]])], axis=1)


@_corpus_input
def collinear_plus_one() -> np.ndarray:
    return np.concatenate([np.stack([_LINE, _LINE], axis=1), [[0.0, 1.0]]])


@_corpus_input
def sliver_parabola() -> np.ndarray:
    return np.stack([_LINE, 1e-12 * _LINE**2], axis=1)


@_corpus_input
def sliver_ulp_line() -> np.ndarray:
    """Points on y = x moved off it by -1, 0 or +1 ulp."""
    t = np.linspace(0.25, 0.75, 40)
    return np.stack([t, t + np.spacing(t) * (np.arange(len(t)) % 3 - 1)], axis=1)


@_corpus_input
def offset_1e15() -> np.ndarray:
    """Random points on the 1/8 grid that doubles have near 1e15: near-degenerate everywhere."""
    return _rng().random((300, 2)) * 100 + 1e15


@_corpus_input
def offset_grid_1e15() -> np.ndarray:
    return grid(15) + 1e15


@_corpus_input
def tiny_1e_300() -> np.ndarray:
    return _rng().random((300, 2)) * 1e-300


@_corpus_input
def huge_1e200() -> np.ndarray:
    return _rng().random((300, 2)) * 1e200


@_corpus_input
def cluster_and_far_outlier() -> np.ndarray:
    return np.concatenate([_rng().random((50, 2)) * 1e-9, [[1e9, 1e9]]])


@_corpus_input
def circle_random() -> np.ndarray:
    t = _rng().uniform(0, 2 * np.pi, 100)
    return np.stack([np.cos(t), np.sin(t)], axis=1)


@_corpus_input
def circle_lattice() -> np.ndarray:
    return _rng().permutation(lattice_circle())


@_corpus_input
def circle_lattice_and_center() -> np.ndarray:
    return np.concatenate([lattice_circle(), [[0.0, 0.0]]])


@_corpus_input
def single_point() -> np.ndarray:
    return np.array([[0.5, -2.0]])


@_corpus_input
def single_point_repeated() -> np.ndarray:
    return np.repeat([[3.0, 4.0]], 5, axis=0)


@_corpus_input
def two_points() -> np.ndarray:
    return np.array([[0.0, 0.0], [1.0, 2.0]])


@_corpus_input
def three_points() -> np.ndarray:
    return np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]])


@_corpus_input
def empty() -> np.ndarray:
    return np.empty((0, 2))


@pytest.fixture(params=sorted(DEGENERATE_CORPUS), ids=str)
def degenerate_points(request: pytest.FixtureRequest) -> np.ndarray:
    """Each input of the fixed degenerate corpus, as an (n, 2) float64 array."""
    return DEGENERATE_CORPUS[request.param]()


@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(12345)


@pytest.fixture
def random_points(rng: np.random.Generator) -> np.ndarray:
    """Uniform random points in the unit square: general position with probability 1."""
    return rng.random((1000, 2))
