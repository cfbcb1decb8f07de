"""Voronoi cells clipped to a box or a polygon with holes: each cell is its site's region
intersected with the clip region (against a brute-force half-plane construction in shapely),
the cells tile the region, and every point of a cell is nearest to its site."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

import pydelaunay as pdl
from conftest import grid, lowest_equal_index, normalized, shoelace

shapely = pytest.importorskip("shapely")

# A non-convex domain (a notch in the top) with a square hole.
NOTCHED = shapely.Polygon(
    [(0, 0), (10, 0), (10, 10), (6, 10), (5, 4), (4, 10), (0, 10)],
    [[(1, 1), (3, 1), (3, 3), (1, 3)]],
)


def halfplane_cell(points: np.ndarray, i: int, bounds: tuple[float, ...]) -> object:
    """Site i's Voronoi region within a box, by intersecting the half-planes against every
    other distinct site: no triangulation involved."""
    xmin, ymin, xmax, ymax = bounds
    cell = shapely.box(xmin, ymin, xmax, ymax)
    reach = 4 * max(xmax - xmin, ymax - ymin, float(np.ptp(points, axis=0).max(initial=0)))
    p = points[i]
    for q in np.unique(points[(points != p).any(axis=1)], axis=0):
        n = (q - p) / np.hypot(*(q - p))
        t = np.array([-n[1], n[0]])
        m = (p + q) / 2
        side = [m + reach * t, m - reach * t, m - reach * t - reach * n, m + reach * t - reach * n]
        cell = cell.intersection(shapely.Polygon(side))
    return cell


def assert_cells_are_regions(points: np.ndarray, cells: pdl.VoronoiCells, domain: object) -> None:
    """Each cell equals the brute-force region intersected with the domain (a shapely
    geometry), later duplicates are empty, and the geometries are valid."""
    geoms = cells.to_shapely()
    assert len(geoms) == len(points) == len(cells)
    assert all(shapely.is_valid(geoms))
    first = lowest_equal_index(points) == np.arange(len(points))
    xmin, ymin, xmax, ymax = domain.bounds  # type: ignore[attr-defined]
    bounds = (xmin - 1, ymin - 1, xmax + 1, ymax + 1)
    tol = 1e-9 * domain.area  # type: ignore[attr-defined]
    for i in range(len(points)):
        if not first[i]:
            assert geoms[i].is_empty and cells.areas[i] == 0
            continue
        expected = halfplane_cell(points, i, bounds).intersection(domain)
        assert geoms[i].symmetric_difference(expected).area <= tol, f"cell {i}"
        assert cells.areas[i] == pytest.approx(expected.area, abs=tol)


def assert_tiles(cells: pdl.VoronoiCells, area: float) -> None:
    assert cells.areas.sum() == pytest.approx(area, rel=1e-12, abs=1e-12)
    assert np.all(cells.areas >= -1e-12 * area)


def assert_layout(cells: pdl.VoronoiCells) -> None:
    """Offsets nest; exteriors run counter-clockwise and holes clockwise."""
    np.testing.assert_array_equal(
        cells.offsets, cells.ring_offsets[cells.part_offsets[cells.cell_offsets]]
    )
    for name in ("offsets", "ring_offsets", "part_offsets", "cell_offsets"):
        assert getattr(cells, name).dtype == np.int32
        assert np.all(np.diff(getattr(cells, name)) >= 0)
    exterior = np.zeros(len(cells.ring_offsets) - 1, dtype=bool)
    exterior[cells.part_offsets[:-1]] = True
    for k, is_exterior in enumerate(exterior):
        ring = cells.coords[cells.ring_offsets[k] : cells.ring_offsets[k + 1]]
        assert len(ring) >= 3
        assert (shoelace(normalized(ring)) > 0) == is_exterior, f"ring {k} turns the wrong way"


def assert_nearest_site(points: np.ndarray, cells: pdl.VoronoiCells, domain: object) -> None:
    """Random points of the domain lie in exactly one cell, whose site is nearest to them."""
    rng = np.random.default_rng(11)
    xmin, ymin, xmax, ymax = domain.bounds  # type: ignore[attr-defined]
    samples = rng.uniform([xmin, ymin], [xmax, ymax], (3000, 2))
    samples = samples[shapely.contains_xy(domain, samples[:, 0], samples[:, 1])]
    geoms = cells.to_shapely()
    inside = np.stack([shapely.contains_xy(g, samples[:, 0], samples[:, 1]) for g in geoms])
    assert np.all(inside.sum(axis=0) <= 1), "cells overlap"
    covered = inside.any(axis=0)
    assert covered.mean() > 0.99  # the rest lie on cell boundaries (to rounding)
    owner = np.argmax(inside, axis=0)[covered]
    d = np.hypot(*(samples[covered, None, :] - points[None, :, :]).transpose(2, 0, 1))
    assert np.all(d[np.arange(len(owner)), owner] <= d.min(axis=1) + 1e-9)


# -- boxes ------------------------------------------------------------------------------------


@pytest.mark.parametrize("box", [(0, 0, 1, 1), (0.2, -0.5, 0.7, 0.6), (-3, -3, 5, 4)])
def test_box_cells_are_clipped_regions(box: tuple[float, ...]) -> None:
    points = np.random.default_rng(1).random((40, 2))
    cells = pdl.Voronoi(points).cells(clip=box)
    domain = shapely.box(*box)
    assert_cells_are_regions(points, cells, domain)
    assert_tiles(cells, domain.area)
    assert_layout(cells)
    assert all(g.geom_type == "Polygon" for g in cells.to_shapely() if not g.is_empty)


def test_box_cells_of_a_grid_are_unit_squares() -> None:
    cells = pdl.Voronoi(grid(6)).cells(clip=(-0.5, -0.5, 5.5, 5.5))
    np.testing.assert_allclose(cells.areas, 1.0, rtol=1e-12)
    assert_layout(cells)


def test_collinear_cells_are_strips() -> None:
    points = np.array([[2.0, 0.0], [0.0, 0.0], [1.0, 0.0]])
    cells = pdl.Voronoi(points).cells(clip=(-1, -1, 3, 1))
    np.testing.assert_allclose(cells.areas, [3.0, 3.0, 2.0])
    assert_cells_are_regions(points, cells, shapely.box(-1, -1, 3, 1))


def test_one_point_gets_the_whole_region() -> None:
    cells = pdl.Voronoi([[5.0, 5.0]]).cells(clip=(0, 0, 2, 3))
    assert cells.areas.tolist() == [6.0]
    cells = pdl.Voronoi([[0.5, 0.5]]).cells(clip=NOTCHED)
    assert cells.areas[0] == pytest.approx(NOTCHED.area)
    assert cells.to_shapely()[0].symmetric_difference(NOTCHED).area < 1e-12


def test_no_points_no_cells() -> None:
    cells = pdl.Voronoi(np.empty((0, 2))).cells(clip=(0, 0, 1, 1))
    assert len(cells) == 0 and cells.areas.shape == (0,) and cells.coords.shape == (0, 2)
    assert len(cells.to_shapely()) == 0


def test_later_duplicates_get_empty_cells() -> None:
    points = np.array([[0.2, 0.2], [0.8, 0.3], [0.2, 0.2], [0.5, 0.9], [0.8, 0.3]])
    cells = pdl.Voronoi(points).cells(clip=(0, 0, 1, 1))
    assert cells.areas[2] == cells.areas[4] == 0
    assert np.all(cells.areas[[0, 1, 3]] > 0)
    assert_tiles(cells, 1.0)
    geoms = cells.to_shapely()
    assert geoms[2].is_empty and geoms[2].geom_type == "MultiPolygon"


def test_degenerate_corpus_tiles_its_box(degenerate_points: np.ndarray) -> None:
    if len(degenerate_points) == 0:
        return
    lo, hi = degenerate_points.min(axis=0), degenerate_points.max(axis=0)
    pad = np.maximum(0.25 * (hi - lo), np.maximum(np.abs(lo), 1.0) * 1e-6)
    box = (*(lo - pad), *(hi + pad))
    cells = pdl.Voronoi(degenerate_points).cells(clip=box)
    with np.errstate(over="ignore"):  # expected for the 1e200 inputs, handled below
        area = float(np.prod(hi - lo + 2 * pad))
    if not np.isfinite(area) or area < 1e-280:
        # Areas of 1e200-sized boxes overflow and of 1e-300-sized ones underflow; the
        # cells' shapes are still checked through their layout.
        assert_layout(cells)
        return
    assert cells.areas.sum() == pytest.approx(area, rel=1e-6)
    first = lowest_equal_index(degenerate_points) == np.arange(len(degenerate_points))
    assert np.all(cells.areas[~first] == 0)


# -- polygons ---------------------------------------------------------------------------------


def test_polygon_with_hole_cells_are_clipped_regions() -> None:
    rng = np.random.default_rng(2)
    points = rng.uniform(-1, 11, (60, 2))  # some outside the domain
    cells = pdl.Voronoi(points).cells(clip=NOTCHED)
    assert_cells_are_regions(points, cells, NOTCHED)
    assert_tiles(cells, NOTCHED.area)
    assert_layout(cells)
    assert_nearest_site(points, cells, NOTCHED)


def test_rings_and_shapely_give_the_same_cells() -> None:
    points = np.random.default_rng(3).uniform(0, 10, (50, 2))
    vor = pdl.Voronoi(points)
    exterior = np.asarray(NOTCHED.exterior.coords)
    hole = np.asarray(NOTCHED.interiors[0].coords)[::-1]  # either orientation
    by_rings = vor.cells(clip=[exterior, hole])
    by_shapely = vor.cells(clip=NOTCHED)
    np.testing.assert_allclose(by_rings.areas, by_shapely.areas, atol=1e-12)
    without_hole = vor.cells(clip=exterior[:-1])
    assert without_hole.areas.sum() == pytest.approx(shapely.Polygon(exterior).area)


def test_multipolygon_domain() -> None:
    domain = shapely.MultiPolygon(
        [
            shapely.box(0, 0, 4, 4).difference(shapely.box(1, 1, 2, 2)),
            shapely.Polygon([(6, 0), (9, 1), (7, 5)]),
        ]
    )
    points = np.random.default_rng(4).uniform(-1, 10, (50, 2))
    cells = pdl.Voronoi(points).cells(clip=domain)
    assert_cells_are_regions(points, cells, domain)
    assert_tiles(cells, domain.area)
    assert_layout(cells)


def test_a_cell_split_in_two_parts() -> None:
    # A U: the site between the arms sees both arms and not the bottom.
    u = shapely.Polygon([(0, 0), (5, 0), (5, 5), (4, 5), (4, 1), (1, 1), (1, 5), (0, 5)])
    points = np.array([[2.5, 4.0], [2.5, -1.0]])
    cells = pdl.Voronoi(points).cells(clip=u)
    assert np.diff(cells.cell_offsets).tolist() == [2, 1]
    geoms = cells.to_shapely()
    assert geoms[0].geom_type == "MultiPolygon" and len(geoms[0].geoms) == 2
    assert_cells_are_regions(points, cells, u)
    assert_tiles(cells, u.area)
    assert_layout(cells)


def test_a_cell_with_a_hole() -> None:
    domain = shapely.box(0, 0, 10, 10).difference(shapely.box(4, 4, 5, 5))
    points = np.array([[4.5, 4.5], [9.0, 9.0], [1.0, 8.0]])
    cells = pdl.Voronoi(points).cells(clip=domain)
    (polygon,) = cells.to_shapely()[:1]
    assert polygon.geom_type == "Polygon" and len(polygon.interiors) == 1
    assert_cells_are_regions(points, cells, domain)
    assert_layout(cells)


def test_domain_edges_along_bisectors() -> None:
    # Sites at half-integers: every domain edge lies on a bisector or through a vertex.
    points = grid(6) + 0.5
    domain = shapely.box(0, 0, 6, 6).difference(shapely.box(2, 2, 4, 4))
    cells = pdl.Voronoi(points).cells(clip=domain)
    expected = np.ones((6, 6))
    expected[2:4, 2:4] = 0
    np.testing.assert_allclose(cells.areas.reshape(6, 6), expected.T.ravel().reshape(6, 6))
    assert_cells_are_regions(points, cells, domain)


def test_grid_sites_on_the_domain_boundary() -> None:
    points = grid(7)
    cells = pdl.Voronoi(points).cells(clip=NOTCHED)
    assert_tiles(cells, NOTCHED.area)
    assert_cells_are_regions(points, cells, NOTCHED)


# Sites and domains on one integer lattice: Voronoi edges run along domain edges and through
# domain vertices, so a cell can come out with zero-area spikes, pinched at a point, or with a
# hole touching its exterior; these cases (and two with sites at thirds) failed once.
HOLES = shapely.Polygon(
    [(-5, -5), (5, -5), (5, 5), (-5, 5)],
    [
        [(-3, -3), (-3, -1), (-1, -1), (-1, -3)],
        [(1, 1), (1, 3), (3, 2)],
        [(0, -4), (2, -2), (4, -4)],
    ],
)
TWO_PARTS = shapely.MultiPolygon(
    [
        shapely.Polygon([(-5, -5), (0, -5), (0, 0), (-5, 0)], [[(-4, -4), (-1, -4), (-1, -1)]]),
        shapely.Polygon([(1, 1), (5, 1), (3, 5)]),
    ]
)


def sites(text: str) -> np.ndarray:
    """Points written "x y, x y, ...": rows of float64."""
    return np.array([pair.split() for pair in text.split(",")], dtype=np.float64)


LATTICE_CASES = {
    # A spike along y = 1: the hole's side runs along a Voronoi edge.
    "spike": (
        sites(
            "-3 -3, -4 5, 2 -2, 2 3, 5 -2, 3 3, 5 3, 5 2, 4 -5, -5 2, -1 -3, 4 0, -5 0, -4 2, "
            "5 2, 5 -5, 4 -5, 4 -1, -1 5, 2 -1"
        ),
        NOTCHED,
    ),
    # A ring pinched at the hole's corner (1, 1).
    "pinched": (
        sites(
            "5 1, 0 -3, 2 2, 0 -5, -3 -3, 4 4, -5 0, 2 5, -4 5, -1 -1, 0 4, -3 5, -5 4, 2 0, "
            "0 5, 2 0, -1 -3, 2 -2"
        ),
        NOTCHED,
    ),
    # A chain that leaves the cell at one of its corners.
    "leaves at a corner": (
        sites(
            "3 2, 5 -1, 4 -1, 1 5, 4 5, -2 4, -1 1, 5 -4, -4 4, 2 -1, -2 -5, 0 0, 3 4, -3 2, "
            "1 -1, 4 -3, -1 -2, -4 -1, 2 4, -5 5, -1 1, 4 3, -3 -4, -4 0"
        ),
        NOTCHED,
    ),
    # A domain vertex on a cell side that rounding moved a little.
    "vertex beside a side": (
        sites("5 1, -5 5, 4 5, 5 -4, 1 -4, 1 4, 3 5, -2 3, -2 1, 4 5"),
        NOTCHED,
    ),
    # A domain vertex at a cell corner.
    "vertex at a corner": (
        sites("1 0, 1 -4, -2 1, -5 -4, -4 0, 5 -2, -1 -4, -3 2"),
        shapely.affinity.translate(NOTCHED, -5, -5),
    ),
    # A domain edge along a cell side, from a domain vertex on it.
    "edge along a side": (
        sites(
            "0 4, 3 4, 3 -5, 1 -4, -4 5, 4 2, -1 -3, 1 -4, 4 5, 5 -3, 5 -1, -4 -4, -4 4, "
            "-1 -4, -2 -4, 2 -1, 2 3, -3 -4, 4 -4, 5 0, -5 5"
        ),
        TWO_PARTS,
    ),
    # A cell corner a few ulps from a domain vertex.
    "corner beside a vertex": (
        sites(
            "-2 3, 3 -4, 3 -5, 0 5, -4 -1, -3 4, 4 -1, -2 -3, -1 -1, -4 -1, 3 2, -3 4, -3 4, "
            "0 -1, 5 -1, 0 4, -4 4, -4 -2, 1 3, 4 4, -4 -3"
        ),
        HOLES,
    ),
    # One cell, the whole domain: the centroid of its corners is a domain vertex.
    "centroid on the boundary": (sites("2 -3"), TWO_PARTS),
    # Sites at thirds, rounded: a domain edge touching a cell at the notch's tip left a piece
    # as long as rounding inside it, and the cell came out empty.
    "edge touching a side": (
        sites("-5 -5, -5 -4, -3 -3, -2 -3, -1 -3, 0 -2, 1 -5, 5 3, 5 5") / 3,
        shapely.affinity.translate(NOTCHED, -5, -5),
    ),
    # Sites at thirds: two chains meet at a domain vertex on a cell side, their ends rounded
    # from the edge's coordinates, larger than the cell's.
    "chains meeting at a vertex": (sites("3 2, 3 4, 4 5, 2 2, -5 1") / 3, TWO_PARTS),
    # Cocircular triangles give one Voronoi vertex twice, a few ulps apart: the box cell must
    # not turn back there.
    "repeated corner": (
        sites("1 0, 5 -3, 5 1, -3 2, -5 -3, 4 -1, -5 1, -4 -4, 0 4, 4 -1, 4 0, -2 -2, -2 0"),
        shapely.box(-6, -6, 6, 6),
    ),
}


@pytest.mark.parametrize("case", LATTICE_CASES)
def test_lattice_cells_are_valid_regions(case: str) -> None:
    points, domain = LATTICE_CASES[case]
    clip = domain.bounds if case == "repeated corner" else domain
    cells = pdl.Voronoi(points).cells(clip=clip)
    assert_cells_are_regions(points, cells, domain)
    assert_tiles(cells, domain.area)
    assert_layout(cells)


def test_pinched_cell_is_two_parts() -> None:
    points, domain = LATTICE_CASES["pinched"]
    cells = pdl.Voronoi(points).cells(clip=domain)
    cell = cells.to_shapely()[2]  # the site (2, 2), beside the hole
    assert cell.geom_type == "MultiPolygon" and shapely.is_valid(cell)
    # The parts meet at the hole's corners and nowhere else.
    parts = list(cell.geoms)
    for i, a in enumerate(parts):
        for b in parts[i + 1 :]:
            assert a.intersection(b).area == 0


def test_spike_is_dropped() -> None:
    points, domain = LATTICE_CASES["spike"]
    cells = pdl.Voronoi(points).cells(clip=domain)
    cell = cells.to_shapely()[3]  # the site (2, 3)
    assert shapely.is_valid(cell) and cell.geom_type == "Polygon"
    # The ring no longer runs out along the hole's side y = 1 to x = 2.25 and back.
    assert [2.25, 1.0] not in cells.polygon(3).tolist()
    assert len(cells.polygon(3)) == 6


# -- errors -----------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("clip", "message"),
    [
        ((0, 0, 1), "clip must be a box"),
        ((1, 0, 0, 1), "clip must have xmin < xmax and ymin < ymax"),
        ((0, 1, 1, 1), "clip must have xmin < xmax and ymin < ymax"),
        ((0, 0, np.nan, 1), "clip has a non-finite bound"),
        ((-np.inf, 0, 0, 1), "clip has a non-finite bound"),
        ((0, 0, 1, np.inf), "clip has a non-finite bound"),
        (
            [[0, 0], [1, 0], [np.nan, 1]],
            "clip is not a valid polygon: exterior has a non-finite coordinate (nan) at row 2",
        ),
        (
            [[0, 0], [1, 0], [0, 0]],
            "clip is not a valid polygon: exterior must have at least 3 distinct points",
        ),
        ("square", "clip must be a box"),
        ([], "clip must be a box"),
    ],
)
def test_bad_clip(clip: object, message: str) -> None:
    vor = pdl.Voronoi(grid(3))
    with pytest.raises(ValueError) as info:
        vor.cells(clip=clip)
    assert message in str(info.value)


def test_self_intersecting_clip() -> None:
    vor = pdl.Voronoi(grid(3))
    bowtie = [[0, 0], [2, 2], [2, 0], [0, 2]]
    with pytest.raises(pdl.IntersectingConstraintsError, match="clip must not intersect itself"):
        vor.cells(clip=bowtie)
    crossing_hole = [[[0, 0], [4, 0], [4, 4], [0, 4]], [[1, 1], [5, 1], [5, 2], [1, 2]]]
    with pytest.raises(ValueError, match="clip must not intersect itself"):
        vor.cells(clip=crossing_hole)


def test_non_polygon_shapely_clip() -> None:
    with pytest.raises(ValueError, match=r"clip must be a box .*not a shapely LineString"):
        pdl.Voronoi(grid(3)).cells(clip=shapely.LineString([(0, 0), (1, 1)]))


def test_a_corner_computed_twice_does_not_cut_the_cell() -> None:
    # Found by hypothesis: with the duplicates, the cell of (2, 3) has one Voronoi vertex
    # computed from two cocircular triangles, 10 ulps apart. As a side of the convex cell that
    # sliver pointed anywhere, cut away every domain edge, and the cell was kept whole; now
    # tidy_convex drops the corner where the ring does not turn strictly left.
    domain = shapely.affinity.translate(shapely.affinity.scale(NOTCHED, 1.1, 1.1), -5.9137, -6.0419)
    points = np.array(
        [[-3, 5], [5, -3], [0, 5], [-4, 5], [5, 5], [2, 3], [5, 5], [5, 5], [5, 5]], dtype=float
    )
    cells = pdl.Voronoi(points).cells(clip=domain)
    assert_tiles(cells, domain.area)
    assert_cells_are_regions(points, cells, domain)


# -- hypothesis -------------------------------------------------------------------------------

small_points = arrays(
    np.float64, st.tuples(st.integers(1, 30), st.just(2)), elements=st.integers(-5, 5)
)


@settings(max_examples=40, deadline=None)
@given(
    small_points,
    st.tuples(st.integers(-8, 0), st.integers(-8, 0), st.integers(1, 8), st.integers(1, 8)),
)
def test_box_cells_tile_the_box(points: np.ndarray, box: tuple[int, ...]) -> None:
    cells = pdl.Voronoi(points).cells(clip=box)
    assert_tiles(cells, float((box[2] - box[0]) * (box[3] - box[1])))
    assert_layout(cells)


@settings(max_examples=30, deadline=None)
@given(small_points)
def test_polygon_cells_tile_the_polygon(points: np.ndarray) -> None:
    # Off the integer lattice: the domain's corners are rounded, the sites are not.
    domain = shapely.affinity.translate(shapely.affinity.scale(NOTCHED, 1.1, 1.1), -5.9137, -6.0419)
    cells = pdl.Voronoi(points).cells(clip=domain)
    assert_tiles(cells, domain.area)
    assert_layout(cells)
    assert all(shapely.is_valid(cells.to_shapely()))


@settings(max_examples=40, deadline=None)
@given(small_points, st.sampled_from([(0, 0), (-5, -5), (-3, -7)]))
def test_lattice_polygon_cells_are_regions(points: np.ndarray, shift: tuple[int, int]) -> None:
    # On the integer lattice, sites and domain alike: Voronoi edges along domain edges and
    # through domain vertices. Every cell is valid and is its region within the domain.
    domain = shapely.affinity.translate(NOTCHED, *shift)
    cells = pdl.Voronoi(points).cells(clip=domain)
    assert_cells_are_regions(points, cells, domain)
    assert_tiles(cells, domain.area)
    assert_layout(cells)


@settings(max_examples=40, deadline=None)
@given(
    small_points,
    st.tuples(st.integers(-6, 0), st.integers(-6, 0), st.integers(1, 6), st.integers(1, 6)),
)
def test_lattice_box_cells_are_regions(points: np.ndarray, box: tuple[int, ...]) -> None:
    cells = pdl.Voronoi(points).cells(clip=box)
    domain = shapely.box(*box)
    assert_cells_are_regions(points, cells, domain)
    assert_tiles(cells, domain.area)
    assert_layout(cells)


@settings(max_examples=15, deadline=None)
@given(st.integers(0, 2**32 - 1))
def test_random_polygon_cells_are_regions(seed: int) -> None:
    points = np.random.default_rng(seed).uniform(-1, 11, (25, 2))
    cells = pdl.Voronoi(points).cells(clip=NOTCHED)
    assert_cells_are_regions(points, cells, NOTCHED)


# -- pictures ---------------------------------------------------------------------------------


def test_plot_fills_every_nonempty_cell() -> None:
    matplotlib = pytest.importorskip("matplotlib")
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    points = np.random.default_rng(5).uniform(-1, 11, (30, 2))
    cells = pdl.Voronoi(points).cells(clip=NOTCHED)
    ax = cells.plot()
    (collection,) = ax.collections
    assert len(collection.get_paths()) == int(np.count_nonzero(np.diff(cells.cell_offsets)))
    plt.close(ax.figure)


def test_large_input_split_across_threads() -> None:
    """Large enough (and odd) for the core to split the work across threads: the slices join
    in input order."""
    spatial = pytest.importorskip("scipy.spatial")
    points = np.random.default_rng(9).random((200_001, 2))
    vor = pdl.Voronoi(points)
    assert len(vor.vertices) == vor.delaunay.nsimplex
    assert len(vor.ridge_points) == len(vor.delaunay.edges)
    cells = vor.cells(clip=(0, 0, 1, 1))
    assert_tiles(cells, 1.0)
    assert np.all(cells.areas > 0)
    # The centroid of a convex cell's corners lies inside it, so its nearest site is its own.
    counts = np.diff(cells.offsets)
    centroids = np.add.reduceat(cells.coords, cells.offsets[:-1], axis=0) / counts[:, None]
    _, nearest = spatial.cKDTree(points).query(centroids)
    np.testing.assert_array_equal(nearest, np.arange(len(points)))
