"""Quality meshes up to Triangle's practical limit: with Triangle's off-centres, diametral
lenses, concentric shells and order, refinement to 25, 30 and 33 degrees terminates without a
warning on domains whose input corners are at least 60 degrees, meets the bound, stays a valid
constrained Delaunay triangulation (exact predicates), and makes at most 1.3 times the
triangles Triangle makes with ``-pq<angle>`` (and ``-a``) on the same input. Counts are
deterministic: comparing them is not timing. Near an input corner sharper than the bound
allows, the mesh there is best effort; elsewhere the bound holds."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest
import triangle
from hypothesis import given, settings
from hypothesis import strategies as st

import pydelaunay as pdl
from cdt_helpers import assert_valid_cdt, corner_angles, polygon_area, pslg, regular_polygon, square
from pydelaunay.constrained import GUARANTEED_MIN_ANGLE

#: Rounding in the angle computations (the criteria themselves are CGAL's, in doubles).
SLACK = 1e-9
#: The count target against Triangle's; meshes of a few dozen triangles differ by a handful
#: either way (the order of a few splits), so they get a few triangles more.
RATIO = 1.3
FEW = 50


def within_target(count: int, triangles: int) -> bool:
    return count <= max(RATIO * triangles, triangles + FEW)


def wavy_ring(n: int, radius: float, waves: int, seed: int) -> np.ndarray:
    """The benchmarks' wavy ring (bench_constrained.py): n vertices at sorted random angles,
    r = radius (1 + 0.1 sin(waves theta)), so edges of very different lengths."""
    theta = np.sort(np.random.default_rng(seed).random(n) * 2 * np.pi)
    r = radius * (1 + 0.1 * np.sin(waves * theta))
    return np.column_stack([r * np.cos(theta), r * np.sin(theta)])


def random_convex(seed: int, k: int) -> np.ndarray:
    """A convex k-gon on a random ellipse with every corner at least 60 degrees."""
    rng = np.random.default_rng(seed)
    while True:
        t = np.sort(rng.random(k) * 2 * np.pi)
        ring = np.column_stack([np.cos(t), np.sin(t)]) * rng.uniform(0.5, 2, size=2)
        if corner_angles(ring).min() >= 60:
            return ring


#: name -> (rings, hole seeds, max_area used with it). Every input corner is 60 degrees or more.
DOMAINS = {
    "square": ([square(0, 1)], None, 1e-3),
    "hexagon with a hexagonal hole": (
        [regular_polygon(6), regular_polygon(6, 0.5)],
        [[0.0, 0.0]],
        2e-3,
    ),
    "60 degree rhombus": (
        [np.array([[0, 0], [1, 0], [1.5, math.sqrt(3) / 2], [0.5, math.sqrt(3) / 2]])],
        None,
        1e-3,
    ),
    "L-shape": (
        [np.array([[0, 0], [2, 0], [2, 1], [1, 1], [1, 2], [0, 2]], dtype=float)],
        None,
        4e-3,
    ),
    "convex 7-gon": ([random_convex(0, 7)], None, 4e-3),
    "convex 8-gon": ([random_convex(1, 8)], None, 4e-3),
    "convex 9-gon": ([random_convex(2, 9)], None, 4e-3),
    "wavy polygon, 3000 points": (
        [wavy_ring(3000, 1.0, 7, 0), wavy_ring(100, 0.4, 5, 1)],
        [[0.0, 0.0]],
        1e-3,
    ),
}


def domain(name: str) -> tuple[np.ndarray, np.ndarray, list | None]:
    rings, holes, _ = DOMAINS[name]
    points, segments = pslg(rings)
    return points, segments, holes


def refined(
    points, segments, holes, min_angle: float, max_area: float | None
) -> pdl.ConstrainedDelaunay:
    """The refinement, failing on any warning (above the guarantee, the budget, a stall)."""
    cdt = pdl.ConstrainedDelaunay(points, segments, holes=holes, domain="enclosed")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        return cdt.refine(min_angle, max_area=max_area)


def triangle_count(points, segments, holes, min_angle: float, max_area: float | None) -> int:
    pslg_in = {"vertices": points, "segments": segments}
    if holes:
        pslg_in["holes"] = np.asarray(holes, dtype=float)
    switches = f"pq{min_angle:g}" + (f"a{max_area:.12f}" if max_area else "") + "Q"
    return len(triangle.triangulate(pslg_in, switches)["triangles"])


def test_the_guarantee_is_triangles_practical_limit() -> None:
    assert GUARANTEED_MIN_ANGLE == 33.0
    points, segments, _ = domain("square")
    cdt = pdl.ConstrainedDelaunay(points, segments)
    with pytest.warns(UserWarning, match=r"min_angle=33.5 is above 33.00 degrees"):
        cdt.refine(33.5, max_area=1e-3)


@pytest.mark.parametrize("sized", [False, True], ids=["min_angle alone", "with max_area"])
@pytest.mark.parametrize("min_angle", [20.0, 25.0, 30.0, 33.0])
@pytest.mark.parametrize("name", list(DOMAINS))
def test_quality_and_count_against_triangle(name: str, min_angle: float, sized: bool) -> None:
    points, segments, holes = domain(name)
    max_area = DOMAINS[name][2] if sized else None
    mesh = refined(points, segments, holes, min_angle, max_area)
    assert mesh.refinement_complete
    assert mesh.smallest_angle >= min_angle - SLACK
    if max_area is not None:
        assert mesh.areas.max() <= max_area * (1 + SLACK)
    rings = DOMAINS[name][0]
    assert mesh.areas.sum() == pytest.approx(polygon_area(rings[0], rings[1:]), rel=1e-12)
    if mesh.nsimplex <= 2000:  # the checks are quadratic in places
        assert_valid_cdt(mesh, points, segments, enclosed=True)
    assert within_target(
        mesh.nsimplex, triangle_count(points, segments, holes, min_angle, max_area)
    )


def test_a_large_wavy_polygon_at_33_degrees() -> None:
    """A 20,000-point boundary of short and long edges: CGAL's worst-first order made 4.6
    times Triangle's triangles on it; shortest edge first, as Triangle, about as many."""
    points, segments = pslg([wavy_ring(20_000, 1.0, 7, 2), wavy_ring(400, 0.4, 5, 3)])
    mesh = refined(points, segments, [[0.0, 0.0]], 33.0, None)
    assert mesh.refinement_complete and mesh.smallest_angle >= 33.0 - SLACK
    assert mesh.nsimplex <= RATIO * triangle_count(points, segments, [[0.0, 0.0]], 33.0, None)


@settings(max_examples=40, deadline=None)
@given(
    st.integers(0, 2**32 - 1),
    st.integers(4, 12),
    st.floats(20.0, GUARANTEED_MIN_ANGLE),
    st.sampled_from([None, 3e-3, 2e-2]),
)
def test_convex_polygons_with_corners_of_60_degrees_or_more(
    seed: int, k: int, min_angle: float, max_area: float | None
) -> None:
    ring = random_convex(seed, k)
    points, segments = pslg([ring])
    mesh = refined(points, segments, None, min_angle, max_area)
    assert mesh.refinement_complete
    assert mesh.smallest_angle >= min_angle - SLACK
    assert mesh.areas.sum() == pytest.approx(polygon_area(ring), rel=1e-12)
    assert_valid_cdt(mesh, points, segments, enclosed=True)


@pytest.mark.parametrize("corner", [1e-9, 0.01, 0.1, 0.9])
@pytest.mark.parametrize("min_angle", [20.0, 30.0, GUARANTEED_MIN_ANGLE])
def test_a_corner_below_a_degree_ends_refinement_with_the_default_budget(
    corner: float, min_angle: float
) -> None:
    """The isosceles wedge with an apex below one degree: the faces between the concentric
    shells on its two sides keep the apex's angle whatever is done, and Miller, Pav and
    Walkington's rule (Triangle's) leaves them unsplit. Refinement ends complete, without a
    warning, with the default point budget and a few thousand points at most (splitting them
    ran to any budget), and the mesh is a valid mesh of the wedge, with the apex's angle."""
    t = math.radians(corner)
    ring = np.array([[0.0, 0.0], [1.0, 0.0], [math.cos(t), math.sin(t)]])
    cdt = pdl.triangulate_polygon(ring)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        mesh = cdt.refine(min_angle)
    assert mesh.refinement_complete
    assert mesh.npoints <= 5000
    assert mesh.areas.sum() == pytest.approx(polygon_area(ring), rel=1e-9)
    assert mesh.smallest_angle >= 0.999 * corner
    assert_valid_cdt(mesh, ring, pslg([ring])[1], enclosed=True)


@pytest.mark.parametrize("corner", [5.0, 10.0, 15.0])
@pytest.mark.parametrize("max_area", [None, 2e-3])
def test_a_sharp_corner_is_best_effort_and_the_rest_meets_the_bound(
    corner: float, max_area
) -> None:
    """An input corner of 10 degrees cannot be refined to 30: the triangles at that corner keep
    its angle (as Triangle's), refinement still terminates, and every triangle that does not
    touch the corner's vertex meets 30 degrees."""
    t = math.radians(corner)
    ring = np.array([[0, 0], [2, 0], [2, 1], [1.5 * math.cos(t), 1.5 * math.sin(t)]])
    cdt = pdl.triangulate_polygon(ring)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        mesh = cdt.refine(30.0, max_area=max_area, max_points=200_000)
    assert mesh.refinement_complete
    apex = np.flatnonzero((mesh.points == 0).all(axis=1))
    assert len(apex) == 1
    away = ~(mesh.simplices == apex[0]).any(axis=1)
    assert mesh.angles[away].min() >= 30.0 - SLACK
    assert mesh.smallest_angle >= corner - 1e-6
    assert_valid_cdt(mesh, ring, pslg([ring])[1], enclosed=True)


def test_a_scaled_domain_has_the_scaled_mesh_up_to_rounding() -> None:
    """Triangle's shells and queues count powers of two: here of the domain's extent, so that
    a domain scaled by any factor (not only a power of two) has about the same mesh."""
    points, segments, _ = domain("hexagon with a hexagonal hole")
    counts = [
        refined(points * s, segments, [[0.0, 0.0]], 30.0, 2e-3 * s * s).nsimplex
        for s in (1.0, 3.0, 1e-7, 1e9)
    ]
    assert max(counts) - min(counts) <= 0.03 * min(counts)
