"""The Voronoi diagram: agreement with scipy.spatial.Voronoi (Qhull), the theory (vertices
equidistant to their sites and no site closer, rays leaving the points), cocircular merging on
grids, collinear points, duplicates and the degenerate corpus."""

from __future__ import annotations

import gc

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

import pydelaunay as pdl
from conftest import edge_set, grid, lowest_equal_index, normalized, shoelace

scipy_spatial = pytest.importorskip("scipy.spatial")


# -- checks by the theory ----------------------------------------------------------------------


def _tolerance(vor: pdl.Voronoi) -> float:
    """Absolute slack for distances: rounding of circumcentres grows with the coordinates."""
    scale = float(np.abs(vor.points).max()) if len(vor.points) else 1.0
    return 1e-9 * max(scale, float(np.abs(vor.vertices).max(initial=0.0)))


def _region_ridges(region: list[int]) -> set[tuple[int, int]]:
    """The vertex pairs that the boundary of a region passes along, as sorted pairs."""
    if region and region[0] == -1:
        chain = region[1:]
        pairs = list(zip(chain, chain[1:]))
        pairs += [(-1, chain[0]), (-1, chain[-1])] if chain else []
    else:
        pairs = list(zip(region, region[1:] + region[:1])) if len(region) > 1 else []
    return {(min(a, b), max(a, b)) for a, b in pairs}


def assert_valid_voronoi(vor: pdl.Voronoi) -> None:
    """Shapes, ridges on Delaunay edges, vertices equidistant to their sites with none closer,
    regions bounded by their ridges, rays pointing away from the points."""
    tri, n = vor.delaunay, len(vor.points)
    rp, rv, rd = vor.ridge_points, vor.ridge_vertices, vor.ridge_directions
    assert rp.dtype == rv.dtype == vor.point_region.dtype == np.int32
    assert rp.shape == rv.shape == rd.shape == (len(rp), 2)
    assert vor.vertices.shape == (len(vor.vertices), 2)
    assert np.all((rv >= -1) & (rv < len(vor.vertices)))
    assert edge_set(rp) <= edge_set(tri.edges)
    kept = lowest_equal_index(vor.points) == np.arange(n)
    assert len(vor.regions) == int(kept.sum())
    np.testing.assert_array_equal(vor.point_region, vor.point_region[tri.vertex_of_point])
    assert len(set(vor.point_region[kept].tolist())) == int(kept.sum())

    tol = _tolerance(vor)
    p = vor.points
    # Each vertex: its ridges' sites are equidistant from it and no site is closer.
    for ridge in np.flatnonzero(rv[:, 0] >= 0):
        for v in rv[ridge]:
            d = np.hypot(*(p - vor.vertices[v]).T)
            assert abs(d[rp[ridge, 0]] - d[rp[ridge, 1]]) <= tol
            assert d[rp[ridge, 0]] <= d.min() + tol, "a site is closer to a Voronoi vertex"
    # Rays: unit, perpendicular to their sites, and far along them the two sites are nearest.
    ray = rv[:, 0] < 0
    assert np.all(np.isnan(rd[~ray]))
    np.testing.assert_allclose(np.hypot(rd[ray, 0], rd[ray, 1]), 1.0, rtol=1e-12)
    span = p[rp[ray, 1]] - p[rp[ray, 0]]
    dots = (span * rd[ray]).sum(axis=1) / np.hypot(span[:, 0], span[:, 1])
    np.testing.assert_allclose(dots, 0.0, atol=1e-9)
    # Regions are bounded by the ridges of their site.
    ridges_of: dict[int, set[tuple[int, int]]] = {}
    for (a, b), (u, w) in zip(rp.tolist(), rv.tolist()):
        for s in (a, b):
            ridges_of.setdefault(s, set()).add((min(u, w), max(u, w)))
    for s in np.flatnonzero(kept):
        region = vor.regions[vor.point_region[s]]
        if tri.dimension == 2:
            assert _region_ridges(region) <= ridges_of.get(int(s), set())
            assert len(set(region)) == len(region)
            if region[0] >= 0:
                # Regions of ulp slivers are flat to rounding: not clockwise is all one can ask.
                assert shoelace(normalized(vor.vertices[region])) >= -1e-12, "region not CCW"
        else:
            assert region == [-1]


def assert_rays_leave(vor: pdl.Voronoi) -> None:
    """Far out along each ray its two sites are the nearest ones (brute force)."""
    p, rp, rv = vor.points, vor.ridge_points, vor.ridge_vertices
    reach = 10.0 * float(np.ptp(p, axis=0).max())
    for ridge in np.flatnonzero((rv[:, 0] < 0) & (rv[:, 1] >= 0)):
        far = vor.vertices[rv[ridge, 1]] + reach * vor.ridge_directions[ridge]
        d = np.hypot(*(p - far).T)
        assert d[rp[ridge]].max() <= d.min() * (1 + 1e-9)


# -- agreement with scipy ----------------------------------------------------------------------


def _match_vertices(ours: np.ndarray, theirs: np.ndarray) -> np.ndarray:
    """Index into ``theirs`` of the vertex at each of ``ours``; a bijection within 1e-9."""
    assert ours.shape == theirs.shape
    dist, index = scipy_spatial.cKDTree(theirs).query(ours)
    assert np.all(dist <= 1e-9 * (1 + np.abs(ours).max()))
    assert len(np.unique(index)) == len(ours), "two vertices matched one of scipy's"
    return np.asarray(index)


def _cyclic(seq: list[int]) -> tuple[int, ...]:
    """A canonical form of a cyclic sequence, either way round (Qhull's regions turn either
    way; ours are counter-clockwise, checked in assert_valid_voronoi)."""
    if not seq:
        return ()
    forms = []
    for s in (seq, seq[::-1]):
        k = s.index(min(s))
        forms.append(tuple(s[k:] + s[:k]))
    return min(forms)


def assert_matches_scipy(points: np.ndarray) -> None:
    ours, theirs = pdl.Voronoi(points), scipy_spatial.Voronoi(points)
    to_theirs = np.append(_match_vertices(ours.vertices, theirs.vertices), -1)
    assert edge_set(ours.ridge_points) == edge_set(theirs.ridge_points)
    theirs_by_pair = {
        tuple(sorted(pair)): frozenset(v)
        for pair, v in zip(theirs.ridge_points.tolist(), theirs.ridge_vertices)
    }
    for pair, v in zip(ours.ridge_points.tolist(), ours.ridge_vertices):
        assert frozenset(to_theirs[v].tolist()) == theirs_by_pair[tuple(sorted(pair))]
    for i in range(len(points)):
        region = to_theirs[ours.regions[ours.point_region[i]]].tolist()
        theirs_region = theirs.regions[theirs.point_region[i]]
        assert _cyclic(region) == _cyclic(theirs_region), f"region of point {i}"


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_matches_scipy_on_random_points(seed: int) -> None:
    assert_matches_scipy(np.random.default_rng(seed).random((300, 2)))


def test_matches_scipy_on_clustered_points() -> None:
    rng = np.random.default_rng(7)
    points = np.concatenate([rng.normal(0, 1, (200, 2)), rng.normal(20, 0.01, (50, 2))])
    assert_matches_scipy(points)


@pytest.mark.parametrize("shape", [(10, 10), (7, 4), (2, 9)])
def test_grid_counts_match_scipy_after_merging(shape: tuple[int, int]) -> None:
    points = np.indices(shape).reshape(2, -1).T.astype(np.float64)
    ours, theirs = pdl.Voronoi(points), scipy_spatial.Voronoi(points)
    nx, ny = shape
    # One vertex per grid square, one ridge per grid edge: the diagonals are gone.
    assert len(ours.vertices) == len(theirs.vertices) == (nx - 1) * (ny - 1)
    assert len(ours.ridge_points) == len(theirs.ridge_points) == nx * (ny - 1) + ny * (nx - 1)
    assert_matches_scipy(points)
    assert_valid_voronoi(ours)


def test_lattice_circle_is_one_vertex() -> None:
    from conftest import lattice_circle

    points = np.concatenate([lattice_circle(), [[0.0, 0.0]]])
    vor = pdl.Voronoi(lattice_circle())
    assert vor.vertices.shape == (1, 2)
    np.testing.assert_allclose(vor.vertices, [[0.0, 0.0]], atol=1e-12)
    assert vor.regions == [[-1, 0]] * len(lattice_circle())
    assert np.all(vor.ridge_vertices[:, 0] == -1)
    assert len(vor.ridge_points) == len(lattice_circle())
    assert_valid_voronoi(pdl.Voronoi(points))


# -- degenerate input --------------------------------------------------------------------------


def test_degenerate_corpus_is_valid(degenerate_points: np.ndarray) -> None:
    vor = pdl.Voronoi(degenerate_points)
    assert_valid_voronoi(vor)
    if vor.delaunay.dimension == 2 and np.abs(degenerate_points).max() < 1e10:
        assert_rays_leave(vor)


def test_collinear_points_have_parallel_lines() -> None:
    t = np.array([3.0, 0.0, 1.0, 2.0])
    vor = pdl.Voronoi(np.stack([t, 2 * t], axis=1))
    assert vor.vertices.shape == (0, 2)
    assert edge_set(vor.ridge_points) == {(1, 2), (2, 3), (0, 3)}
    np.testing.assert_array_equal(vor.ridge_vertices, -1)
    normal = np.array([-2.0, 1.0]) / np.sqrt(5.0)
    for d in vor.ridge_directions:
        assert np.allclose(d, normal) or np.allclose(d, -normal)
    assert vor.regions == [[-1]] * 4
    np.testing.assert_array_equal(vor.point_region, [0, 1, 2, 3])


@pytest.mark.parametrize(
    ("points", "nregions"), [(np.empty((0, 2)), 0), ([[1.0, 2.0]], 1), ([[1.0, 2.0]] * 3, 1)]
)
def test_fewer_than_two_distinct_points(points: object, nregions: int) -> None:
    vor = pdl.Voronoi(points)
    assert vor.vertices.shape == (0, 2)
    assert vor.ridge_points.shape == vor.ridge_vertices.shape == vor.ridge_directions.shape
    assert len(vor.ridge_points) == 0
    assert vor.regions == [[-1]] * nregions
    np.testing.assert_array_equal(vor.point_region, np.zeros(len(vor.points)))


def test_two_points_one_line() -> None:
    vor = pdl.Voronoi([[0.0, 0.0], [2.0, 0.0]])
    assert vor.ridge_points.tolist() == [[0, 1]]
    assert vor.ridge_vertices.tolist() == [[-1, -1]]
    assert np.allclose(np.abs(vor.ridge_directions), [[0.0, 1.0]])


def test_duplicates_share_the_region_of_the_first() -> None:
    rng = np.random.default_rng(3)
    unique = rng.random((60, 2))
    points = np.concatenate([unique, unique[[5, 9, 5]]])
    vor, ref = pdl.Voronoi(points), pdl.Voronoi(unique)
    np.testing.assert_array_equal(vor.point_region[60:], vor.point_region[[5, 9, 5]])
    np.testing.assert_array_equal(vor.vertices, ref.vertices)
    assert edge_set(vor.ridge_points) == edge_set(ref.ridge_points)
    assert vor.regions == ref.regions
    assert_valid_voronoi(vor)


# -- construction from a triangulation ---------------------------------------------------------


def test_reuses_a_given_triangulation() -> None:
    tri = pdl.Delaunay(np.random.default_rng(4).random((50, 2)))
    for vor in (pdl.Voronoi(tri), tri.voronoi()):
        assert vor.delaunay is tri
        assert vor.points is tri.points
    np.testing.assert_array_equal(
        tri.voronoi().vertices, pdl.Voronoi(np.array(tri.points)).vertices
    )


def test_vertices_are_circumcentres_of_the_triangles() -> None:
    tri = pdl.Delaunay(np.random.default_rng(5).random((80, 2)))
    vor = tri.voronoi()
    assert len(vor.vertices) == tri.nsimplex  # general position: no merging
    assert set(map(tuple, vor.vertices.tolist())) == set(map(tuple, tri.circumcenters.tolist()))
    bounded = [r for r in vor.regions if r[0] >= 0]
    assert bounded and all(shoelace(vor.vertices[r]) > 0 for r in bounded)


def test_arrays_are_read_only() -> None:
    vor = pdl.Voronoi(grid(4))
    for name in ("vertices", "ridge_points", "ridge_vertices", "ridge_directions", "point_region"):
        with pytest.raises(ValueError, match="read-only"):
            getattr(vor, name)[0] = 0


@pytest.mark.parametrize(
    ("points", "message"),
    [
        ([[0, 0], [1, np.nan]], "points has a non-finite coordinate (nan) at row 1"),
        ([[0, 0, 0]], "points must have shape (n, 2), got shape (1, 3)"),
        ([[0, 0], [1]], "points must be a real-valued array of shape (n, 2)"),
        ([["a", "b"]], "points must be a real-valued array"),
    ],
)
def test_bad_points(points: object, message: str) -> None:
    with pytest.raises(ValueError) as info:
        pdl.Voronoi(points)
    assert message in str(info.value)


# -- hypothesis ---------------------------------------------------------------------------------


@settings(max_examples=40, deadline=None)
@given(arrays(np.float64, st.tuples(st.integers(0, 40), st.just(2)), elements=st.integers(-6, 6)))
def test_small_integer_points_are_valid(points: np.ndarray) -> None:
    """Integer points in a small box: grids, collinear runs, duplicates, cocircular quads."""
    vor = pdl.Voronoi(points)
    assert_valid_voronoi(vor)
    if vor.delaunay.dimension == 2:
        assert_rays_leave(vor)


@settings(max_examples=25, deadline=None)
@given(st.integers(0, 2**32 - 1), st.integers(3, 120))
def test_random_points_match_scipy(seed: int, n: int) -> None:
    assert_matches_scipy(np.random.default_rng(seed).random((n, 2)))


# -- pictures ----------------------------------------------------------------------------------


def test_plot_draws_every_ridge() -> None:
    matplotlib = pytest.importorskip("matplotlib")
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    for points in (np.random.default_rng(6).random((30, 2)), [[0, 0], [1, 1], [2, 2]]):
        vor = pdl.Voronoi(points)
        ax = vor.plot(show_vertices=True)
        (lines,) = ax.collections
        assert len(lines.get_segments()) == len(vor.ridge_points)
        assert np.all(np.isfinite(np.asarray(lines.get_segments())))
        plt.close(ax.figure)


@pytest.mark.parametrize("enabled", [True, False])
def test_regions_leave_the_garbage_collector_as_it_was(enabled: bool) -> None:
    # Building the lists pauses the collector; it must come back as it was.
    vor = pdl.Voronoi(np.random.default_rng(5).random((200, 2)))
    was = gc.isenabled()
    try:
        (gc.enable if enabled else gc.disable)()
        assert len(vor.regions) == 200
        assert gc.isenabled() == enabled
    finally:
        (gc.enable if was else gc.disable)()
