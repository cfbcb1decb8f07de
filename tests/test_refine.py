"""ConstrainedDelaunay.refine: quality meshes meet their angle and size bounds, keep every
input segment as a chain, keep holes empty and the domain's area, respect the point budget,
and leave the triangulation they came from alone."""

from __future__ import annotations

import copy
import math
import pickle
import re
import warnings

import numpy as np
import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st

import pydelaunay as pdl
from cdt_helpers import (
    assert_constrained_delaunay_brute,
    assert_valid_cdt,
    corner_angles,
    edge_lengths,
    polygon_area,
    pslg,
    region_areas,
    regular_polygon,
    run_isolated,
    square,
    star_polygons,
)
from conftest import edge_set
from pydelaunay.constrained import GUARANTEED_MIN_ANGLE

#: Rounding in the angle and length computations; the bounds themselves are exact in CGAL.
SLACK = 1e-9


def annulus() -> tuple[np.ndarray, np.ndarray, pdl.ConstrainedDelaunay]:
    """A 4 x 4 square with a 2 x 2 square hole (seeded), all input angles 90 degrees."""
    points, segments = pslg([square(0, 4), square(1, 3)])
    return points, segments, pdl.ConstrainedDelaunay(points, segments, holes=[[2, 2]])


def assert_mesh(mesh: pdl.ConstrainedDelaunay, points, segments, area: float) -> None:
    """A refined mesh is still a valid constrained Delaunay triangulation of its domain, with
    every input segment a chain, and the same area."""
    assert_valid_cdt(mesh, points, segments, enclosed=True)
    assert mesh.areas.sum() == pytest.approx(area, rel=1e-12)


def assert_quality(mesh: pdl.ConstrainedDelaunay, min_angle: float, max_area=None, max_edge=None):
    assert mesh.refinement_complete
    assert mesh.smallest_angle >= min_angle - SLACK
    if max_area is not None:
        assert mesh.areas.max() <= max_area * (1 + SLACK)
    if max_edge is not None:  # every edge, boundary and constraint pieces included
        assert edge_lengths(mesh).max() <= max_edge * (1 + SLACK)


# -- bounds ------------------------------------------------------------------------------------


@pytest.mark.parametrize("min_angle", [5.0, 15.0, 20.0, GUARANTEED_MIN_ANGLE])
def test_angle_bound(min_angle: float) -> None:
    points, segments, cdt = annulus()
    mesh = cdt.refine(min_angle)
    assert_quality(mesh, min_angle)
    assert_mesh(mesh, points, segments, 12.0)


@pytest.mark.parametrize("max_area", [0.5, 0.05, 0.005])
def test_area_bound(max_area: float) -> None:
    points, segments, cdt = annulus()
    mesh = cdt.refine(20.0, max_area=max_area)
    assert_quality(mesh, 20.0, max_area=max_area)
    assert_mesh(mesh, points, segments, 12.0)
    assert mesh.nsimplex >= 12.0 / max_area


@pytest.mark.parametrize("max_edge", [1.0, 0.3, 0.07])
def test_edge_bound_applies_to_every_edge(max_edge: float) -> None:
    points, segments, cdt = annulus()
    mesh = cdt.refine(20.0, max_edge=max_edge)
    assert_quality(mesh, 20.0, max_edge=max_edge)
    assert_mesh(mesh, points, segments, 12.0)
    pieces = mesh.points[mesh.constraint_edges]
    assert np.hypot(*(pieces[:, 0] - pieces[:, 1]).T).max() <= max_edge * (1 + SLACK)


def test_area_and_edge_bounds_together() -> None:
    points, segments, cdt = annulus()
    mesh = cdt.refine(18.0, max_area=0.02, max_edge=0.5)
    assert_quality(mesh, 18.0, max_area=0.02, max_edge=0.5)
    assert_mesh(mesh, points, segments, 12.0)


def test_small_refinement_is_constrained_delaunay_by_brute_force() -> None:
    *_, cdt = annulus()
    mesh = cdt.refine(20.0, max_area=0.5)
    assert mesh.npoints < 150
    assert_constrained_delaunay_brute(mesh)


# -- what refinement keeps ---------------------------------------------------------------------


def test_holes_stay_empty_and_outside_points_stay_outside() -> None:
    points, segments = pslg([square(0, 4), square(1, 3)], [[2.0, 2.0], [2.5, 1.5]])
    with pytest.warns(UserWarning, match="2 input points lie outside the domain"):
        cdt = pdl.ConstrainedDelaunay(points, segments, holes=[[2, 2]])
    mesh = cdt.refine(20.0, max_area=0.05)
    np.testing.assert_array_equal(mesh.find_simplex([[2.0, 2.0], [1.1, 2.9], [2.9, 1.1]]), -1)
    np.testing.assert_array_equal(mesh.points_outside_domain, [8, 9])
    assert_mesh(mesh, points, segments, 12.0)


def test_regions_are_kept() -> None:
    # A square cut by both diagonals and a ring around an island: 4 + 1 regions.
    points, segments = pslg([square(0, 6), regular_polygon(6, 1.0, (3.0, 1.5))])
    segments = np.concatenate([segments, [[0, 2], [1, 3]]])
    cdt = pdl.ConstrainedDelaunay(points, segments)
    mesh = cdt.refine(20.0, max_area=0.1)
    assert len(np.unique(mesh.region)) == len(np.unique(cdt.region)) == 5
    np.testing.assert_allclose(region_areas(mesh), region_areas(cdt), rtol=1e-12)
    assert_valid_cdt(mesh, points, segments)


def test_crossing_segments_stay_chains_through_their_crossing() -> None:
    points = np.concatenate([square(0, 4), [[0.0, 1.0], [4.0, 2.5]]])
    segments = np.concatenate([pslg([square(0, 4)])[1], [[0, 2], [4, 5]]])
    cdt = pdl.ConstrainedDelaunay(points, segments)
    assert cdt.npoints == 7
    mesh = cdt.refine(20.0, max_edge=0.4)
    np.testing.assert_array_equal(mesh.points[:7], cdt.points)  # the crossing is kept
    assert_mesh(mesh, points, segments, 16.0)
    assert_quality(mesh, 20.0, max_edge=0.4)


def test_nesting_domain_with_an_island() -> None:
    rings = [regular_polygon(12, 3.0), regular_polygon(8, 2.0), regular_polygon(5, 1.0)]
    # As segments: triangulate_polygon takes no hole inside a hole (not a valid polygon).
    cdt = pdl.ConstrainedDelaunay(*pslg(rings), domain="nesting")
    mesh = cdt.refine(20.0, max_area=0.05)
    area = polygon_area(rings[0], rings[1:2]) + polygon_area(rings[2])
    assert_mesh(mesh, *pslg(rings), area)
    assert mesh.find_simplex([0.0, 0.0]) >= 0 and mesh.find_simplex([1.5, 0.0]) == -1


def test_refine_leaves_the_original_alone() -> None:
    _, _, cdt = annulus()
    before = {
        name: getattr(cdt, name).copy()
        for name in ("points", "simplices", "neighbors", "constraint_edges", "region")
    }
    mesh = cdt.refine(20.0, max_area=0.05)
    assert mesh is not cdt and mesh.npoints > cdt.npoints
    for name, value in before.items():
        np.testing.assert_array_equal(getattr(cdt, name), value, err_msg=name)
    np.testing.assert_array_equal(
        cdt.find_simplex(cdt.points[cdt.simplices].mean(axis=1)), np.arange(cdt.nsimplex)
    )


def test_refine_a_refined_mesh() -> None:
    points, segments, cdt = annulus()
    coarse = cdt.refine(15.0, max_area=0.5)
    fine = coarse.refine(20.0, max_area=0.05)
    assert_quality(fine, 20.0, max_area=0.05)
    assert_mesh(fine, points, segments, 12.0)
    np.testing.assert_array_equal(fine.points[: coarse.npoints], coarse.points)


def test_refine_keeps_a_hull_domain_that_segments_do_not_enclose() -> None:
    """The default domain is the convex hull, whatever the segments enclose: refining it must
    mesh the hull, not drop every triangle reachable from outside."""
    rng = np.random.default_rng(2)
    points = rng.random((30, 2))
    for segments in (None, [[0, 1]]):
        cdt = pdl.ConstrainedDelaunay(points, segments)
        mesh = cdt.refine(20.0)
        assert mesh.nsimplex > 0
        assert mesh.areas.sum() == pytest.approx(cdt.areas.sum(), rel=1e-12)


def test_lloyd_keeps_the_domain_and_the_segments() -> None:
    points, segments, cdt = annulus()
    plain = cdt.refine(20.0, max_area=0.05)
    smooth = cdt.refine(20.0, max_area=0.05, lloyd_iterations=5)
    assert_mesh(smooth, points, segments, 12.0)
    assert smooth.find_simplex([2.0, 2.0]) == -1
    # Lloyd moved the free vertices and only those: the constraint pieces are the same.
    assert smooth.npoints == plain.npoints
    assert edge_set(smooth.constraint_edges) == edge_set(plain.constraint_edges)
    fixed = np.unique(plain.constraint_edges)
    np.testing.assert_array_equal(smooth.points[fixed], plain.points[fixed])
    assert not np.array_equal(smooth.points, plain.points)


def test_lloyd_moves_only_the_points_the_refinement_added() -> None:
    # CGAL's lloyd_optimize_mesh_2 moved input points too, and a moved one left the mesh: its
    # row in points was no triangle's vertex, and not among points_outside_domain either.
    square = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], dtype=float)
    points = np.concatenate([square, np.random.default_rng(3).random((30, 2)) * 0.9 + 0.05])
    cdt = pdl.ConstrainedDelaunay(points, [[0, 1], [1, 2], [2, 3], [3, 0]])
    plain = cdt.refine(20.0, max_area=0.002)
    smooth = cdt.refine(20.0, max_area=0.002, lloyd_iterations=5)
    np.testing.assert_array_equal(smooth.points[: len(points)], points)
    np.testing.assert_array_equal(np.unique(smooth.simplices), np.arange(smooth.npoints))
    assert smooth.npoints == plain.npoints
    moved = np.linalg.norm(smooth.points - plain.points, axis=1) > 0
    assert moved[len(points) :].mean() > 0.5
    assert smooth.areas.sum() == pytest.approx(1.0, rel=1e-12)


def test_pickle_and_copy_of_a_refined_mesh() -> None:
    points, segments, cdt = annulus()
    mesh = cdt.refine(20.0, max_area=0.1)
    for clone in (pickle.loads(pickle.dumps(mesh)), copy.copy(mesh), copy.deepcopy(mesh)):
        np.testing.assert_array_equal(clone.points, mesh.points)
        assert clone.nsimplex == mesh.nsimplex and clone.refinement_complete
        assert clone.areas.sum() == pytest.approx(12.0)
        assert_valid_cdt(clone, points, segments, enclosed=True)
        again = clone.refine(20.0, max_area=0.05)
        assert_quality(again, 20.0, max_area=0.05)


def test_collinear_input_has_nothing_to_refine() -> None:
    with pytest.warns(UserWarning):
        cdt = pdl.ConstrainedDelaunay([[0, 0], [1, 0], [2, 0]], [[0, 2]])
    mesh = cdt.refine(20.0, max_area=0.1)
    assert mesh.nsimplex == 0 and mesh.npoints == 3 and mesh.refinement_complete


# -- beyond the guarantee, and the point budget ------------------------------------------------


def test_guaranteed_min_angle() -> None:
    # Triangle's practical limit with off-centres (CGAL's proof for circumcentres: 20.7).
    assert GUARANTEED_MIN_ANGLE == 33.0
    assert GUARANTEED_MIN_ANGLE > math.degrees(math.asin(1 / (2 * math.sqrt(2))))
    _, _, cdt = annulus()
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        cdt.refine(GUARANTEED_MIN_ANGLE)


def test_above_the_guarantee_warns_and_stops_at_the_budget() -> None:
    _, _, cdt = annulus()
    with pytest.warns(UserWarning) as record:
        mesh = cdt.refine(50.0, max_points=300)
    messages = [str(w.message) for w in record]
    assert any(re.match(r"min_angle=50.0 is above 33.00 degrees", m) for m in messages)
    assert any("refinement stopped at the point budget (300)" in m for m in messages)
    assert not mesh.refinement_complete
    assert cdt.npoints < mesh.npoints <= 300
    assert mesh.areas.sum() == pytest.approx(12.0)


def test_above_the_guarantee_can_still_complete() -> None:
    _, _, cdt = annulus()
    with pytest.warns(UserWarning, match="above 33.00 degrees"):
        mesh = cdt.refine(34.0)
    assert_quality(mesh, 34.0)


def test_budget_below_the_current_size() -> None:
    _, _, cdt = annulus()
    with pytest.warns(UserWarning, match=r"point budget \(3\)"):
        mesh = cdt.refine(20.0, max_points=3)
    assert not mesh.refinement_complete and mesh.npoints == cdt.npoints


@pytest.mark.parametrize("bound", [{"max_area": 1e-3}, {"max_edge": 0.05}])
def test_budget_holds_with_size_bounds(bound) -> None:
    _, _, cdt = annulus()
    with pytest.warns(UserWarning, match=r"point budget \(200\)"):
        mesh = cdt.refine(20.0, max_points=200, **bound)
    assert not mesh.refinement_complete
    assert mesh.npoints <= 200


# -- argument errors ---------------------------------------------------------------------------


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"min_angle": 0}, r"min_angle must be in \(0, 60\) degrees, got 0"),
        ({"min_angle": 60}, r"min_angle must be in \(0, 60\) degrees, got 60"),
        ({"min_angle": -5.0}, r"min_angle must be in \(0, 60\) degrees, got -5.0"),
        ({"min_angle": math.nan}, r"min_angle must be in \(0, 60\) degrees, got nan"),
        ({"max_area": -1.0}, r"max_area must be a positive finite number, got -1.0"),
        ({"max_area": 0.0}, r"max_area must be a positive finite number, got 0.0"),
        ({"max_area": math.inf}, r"max_area must be a positive finite number, got inf"),
        ({"max_area": math.nan}, r"max_area must be a positive finite number, got nan"),
        ({"max_edge": -0.5}, r"max_edge must be a positive finite number, got -0.5"),
        ({"max_edge": math.inf}, r"max_edge must be a positive finite number, got inf"),
        ({"lloyd_iterations": -1}, r"lloyd_iterations must be >= 0, got -1"),
        ({"max_points": -1}, r"max_points must be"),
    ],
    ids=lambda v: str(v) if isinstance(v, dict) else "",
)
def test_refine_argument_errors(kwargs, message: str) -> None:
    _, _, cdt = annulus()
    with pytest.raises(ValueError, match=rf"^{message}"):
        cdt.refine(**kwargs)


# -- crashes and hangs, each in a fresh interpreter --------------------------------------------


def test_refine_after_gabriel_conforming_does_not_crash() -> None:
    """Four integer points, two segments: refine() of the Gabriel-conforming triangulation
    wrote out of bounds (star_hole in CGAL's mesher) and killed the interpreter."""
    result = run_isolated(
        "cdt = pdl.ConstrainedDelaunay([[1, 1], [0, 2], [4, 0], [5, 1]], [[3, 1], [3, 2]],"
        " conforming='gabriel')\n"
        "mesh = cdt.refine()\n"
        "print(mesh.npoints)"
    )
    assert result.returncode == 0, result.stderr[-2000:]


def test_refine_stops_at_the_budget_near_a_degenerate_point() -> None:
    """A point 1e-17 from a boundary edge: the mesher can never split there, so only the point
    budget can stop it, and it must."""
    result = run_isolated(
        "cdt = pdl.ConstrainedDelaunay([[0, 0], [1, 0], [0, 1], [0.5, 1e-17]],"
        " [[0, 1], [1, 2], [2, 0]], domain='enclosed')\n"
        "mesh = cdt.refine(20.0, max_points=10_000)\n"
        "assert mesh.npoints <= 10_000"
    )
    assert result.returncode == 0, result.stderr[-2000:]


@pytest.mark.parametrize("height", [1e-200, 1e-308], ids=["1e-200", "subnormal"])
def test_refine_a_sliver_with_a_tiny_angle(height: float) -> None:
    """A right triangle 1 long and 1e-200 high: its angle of 1e-200 radians cannot be refined
    away. refine() must return a valid mesh of the same domain, refinement_complete False,
    with a warning: CGAL's mesher failing an assertion on it (the steps before the failure,
    replayed), or the steps that added no point and the faces whose split point (its
    circumcentre, at a height of 1e-308 a subnormal the doubles cannot place) fell outside
    the domain, left unsplit. (At 1e-308 such a point was inserted: the mesh covered an area
    of 0.98 for a domain of 5e-309.)"""
    result = run_isolated(
        f"cdt = pdl.triangulate_polygon([[0.0, 0.0], [1.0, 0.0], [1.0, {height!r}]])\n"
        "import warnings\n"
        "with warnings.catch_warnings(record=True) as caught:\n"
        "    warnings.simplefilter('always')\n"
        "    mesh = cdt.refine(20.0, max_points=1000)\n"
        "assert any(\"CGAL's mesher failed\" in str(w.message) or 'added no point' in"
        " str(w.message) for w in caught), caught\n"
        "assert not mesh.refinement_complete\n"
        "assert cdt.npoints < mesh.npoints <= 1000\n"
        "assert abs(mesh.areas.sum() - cdt.areas.sum()) <= 1e-12 * cdt.areas.sum()\n"
        "p, s = mesh.points, mesh.simplices\n"
        "assert (pdl.orient2d(p[s[:, 0]], p[s[:, 1]], p[s[:, 2]]) > 0).all()\n"
        "assert set(range(3)) <= set(s.ravel().tolist())\n"
        f"assert (p.min(axis=0) >= 0).all() and (p.max(axis=0) <= [1.0, {height!r}]).all()\n"
    )
    assert result.returncode == 0, result.stderr[-2000:]


def test_the_meshers_assertions_are_compiled_in() -> None:
    """An obtuse sliver 1e-300 high fails Refine_edges.h's n == zone.fh at 10 degrees, thrown as
    CGAL's assertion (CGAL::Failure_exception) because refine.cpp compiles Mesh_2's assertions
    in (mesher_assertions.hpp): without them, the mesher would go on on a broken
    triangulation. Both the class and the batch report it. (The face base's own check,
    Face::index's v == V[2], in every build, is cpp/tests/test_core.cpp's.) With a point
    budget: without one, the sliver's angle is refused up front, as asking for too many points."""
    result = run_isolated(
        "sliver = [[0.0, 0.0], [1.0, 0.0], [2.0, 1e-300]]\n"
        "cdt = pdl.triangulate_polygon(sliver)\n"
        "import warnings\n"
        "with warnings.catch_warnings(record=True) as caught:\n"
        "    warnings.simplefilter('always')\n"
        "    mesh = cdt.refine(10.0, max_points=1000)\n"
        "    batch = pdl.triangulate_many_polygons([sliver], min_angle=10.0, max_points=1000)\n"
        "messages = [str(w.message) for w in caught]\n"
        'assert any("CGAL ERROR: assertion violation" in m and "n == zone.fh" in m'
        " for m in messages), messages\n"
        'assert any("in polygons [0]" in m for m in messages), messages\n'
        "assert not mesh.refinement_complete and not batch.refinement_complete[0]\n"
        "assert abs(mesh.areas.sum() - cdt.areas.sum()) <= 1e-12 * cdt.areas.sum()\n"
    )
    assert result.returncode == 0, result.stderr[-2000:]


def test_the_meshers_own_assertions_are_compiled_in() -> None:
    """Mesh_2's own templates keep CGAL's assertions (mesher_assertions.hpp, in refine.cpp only):
    refining these integer points and crossing segments to 30 degrees fails Refine_edges.h's
    n == zone.fh, which refine() reports and survives."""
    result = run_isolated(
        "import warnings\n"
        "points = [[4, 0], [5, 1], [3, 2], [0, 2], [2, 1], [2, 0], [3, 5], [2, 2]]\n"
        "cdt = pdl.ConstrainedDelaunay(points, [[7, 1], [1, 2], [7, 4], [0, 3], [7, 0]])\n"
        "with warnings.catch_warnings(record=True) as caught:\n"
        "    warnings.simplefilter('always')\n"
        "    mesh = cdt.refine(30, max_points=3000)\n"
        "messages = [str(w.message) for w in caught]\n"
        'assert any("CGAL ERROR: assertion violation" in m and "n == zone.fh" in m'
        ' and "Mesh_2/Refine_edges.h" in m for m in messages), messages\n'
        "assert not mesh.refinement_complete and mesh.npoints <= 3000\n"
    )
    assert result.returncode == 0, result.stderr[-2000:]


# -- property tests ----------------------------------------------------------------------------


@settings(max_examples=60, deadline=None)
@given(
    star_polygons(),
    st.floats(1.0, GUARANTEED_MIN_ANGLE),
    st.floats(0.003, 0.1),
    st.integers(0, 2),
)
def test_random_polygons_with_holes(rings, min_angle: float, max_area: float, lloyd: int) -> None:
    outer, hole = rings
    cdt = pdl.triangulate_polygon(outer, [hole])
    mesh = cdt.refine(min_angle, max_area=max_area, lloyd_iterations=lloyd)
    points, segments = pslg([outer, hole])
    assert_mesh(mesh, points, segments, polygon_area(outer, [hole]))
    assert mesh.find_simplex([0.0, 0.0]) == -1
    assert mesh.refinement_complete
    if lloyd == 0:
        assert mesh.areas.max() <= max_area * (1 + SLACK)
        # CGAL's guarantee assumes no angle below 60 degrees between constraints that meet,
        # on either side: its mesher leaves skinny triangles near a sharper corner, a hole's
        # corners among them (the domain sees them at 300 degrees, the mesher at 60).
        corners = np.concatenate([corner_angles(outer), corner_angles(hole)])
        if np.minimum(corners, 360 - corners).min() >= 60:
            assert mesh.smallest_angle >= min_angle - SLACK
    xi = np.random.default_rng(0).uniform(-1, 1, (200, 2))
    polygon = shapely.Polygon(outer, [hole])
    np.testing.assert_array_equal(mesh.find_simplex(xi) >= 0, shapely.contains_xy(polygon, *xi.T))
