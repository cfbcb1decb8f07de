"""Refinement beyond CGAL's guarantees returns a valid mesh: no crash, no exception; refinement
is the same at every scale, and its work is bounded by its budgets."""

from __future__ import annotations

import math
import subprocess
import sys
import warnings

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import pydelaunay as pdl

# Integer points with duplicates and five segments: CGAL 5.5's Delaunay_mesher_2 fails an
# assertion (Refine_edges.h, n == zone.fh) refining it to 30 degrees. Compiled out, that was
# a segmentation fault; kept in, refine() stops there and returns the mesh so far.
SCRIPT = """
import warnings
warnings.simplefilter("ignore")
import numpy as np, pydelaunay as pdl
points = np.array([[2, 2], [3, 5], [4, 3], [2, 2], [4, 0], [5, 1], [2, 5], [5, 5], [3, 0],
                   [2, 0], [1, 4], [5, 1]], dtype=float)
segments = [[8, 7], [7, 2], [11, 4], [6, 3], [9, 2]]
cdt = pdl.ConstrainedDelaunay(points, segments)
mesh = cdt.refine(30, max_points=3000)
p, s = mesh.points, mesh.simplices
valid = (pdl.orient2d(p[s[:, 0]], p[s[:, 1]], p[s[:, 2]]) > 0).all()
print("refined", mesh.npoints <= 3000 and valid and abs(mesh.areas.sum() - cdt.areas.sum()) < 1e-9)
print(cdt.refine(20).refinement_complete)
"""


def test_refinement_beyond_the_guarantee_returns_a_valid_mesh() -> None:
    result = subprocess.run(
        [sys.executable, "-X", "faulthandler", "-c", SCRIPT],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert result.returncode == 0, result.stderr[-2000:]
    first, second = result.stdout.split("\n")[:2]
    assert first == "refined True"
    assert second == "True"


# -- scale ----------------------------------------------------------------------------------------

# A square with a square hole and a diagonal segment: refined, every part of the pipeline runs.
HOLED = (
    np.array([[0, 0], [1, 0], [1, 1], [0, 1], [0.3, 0.3], [0.6, 0.3], [0.6, 0.6], [0.3, 0.6]]),
    np.array([[0, 1], [1, 2], [2, 3], [3, 0], [4, 5], [5, 6], [6, 7], [7, 4], [1, 5]]),
)


def holed(scale: float) -> pdl.ConstrainedDelaunay:
    return pdl.ConstrainedDelaunay(HOLED[0] * scale, HOLED[1], holes=[[0.45 * scale, 0.45 * scale]])


def edge_lengths(mesh: pdl.ConstrainedDelaunay) -> np.ndarray:
    """Every edge's length, computed without squares (no under- or overflow)."""
    p = mesh.points[mesh.simplices]
    return np.hypot(*(p - np.roll(p, 1, axis=1)).transpose(2, 0, 1)).ravel()


def assert_valid_mesh(mesh: pdl.ConstrainedDelaunay) -> None:
    p, s = mesh.points, mesh.simplices
    assert (pdl.orient2d(p[s[:, 0]], p[s[:, 1]], p[s[:, 2]]) > 0).all()


@pytest.mark.parametrize(
    ("bound", "k"),
    [(b, k) for b in ("max_edge", "min_angle") for k in (-1000, -600, -100, 100, 600, 1000)]
    + [("max_area", k) for k in (-500, -250, 250, 500)],  # (areas scale by 2**(2k))
)
def test_a_domain_scaled_by_a_power_of_two_gives_the_scaled_mesh(k: int, bound: str) -> None:
    kwargs = {"max_edge": {"max_edge": 0.05}, "max_area": {"max_area": 1e-3}}.get(bound, {})
    scaled = {key: math.ldexp(v, k * (2 if key == "max_area" else 1)) for key, v in kwargs.items()}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # 30 degrees warns, at every scale alike
        reference = holed(1.0).refine(30.0 if bound == "min_angle" else 20.0, **kwargs)
        mesh = holed(math.ldexp(1.0, k)).refine(30.0 if bound == "min_angle" else 20.0, **scaled)
    assert np.array_equal(mesh.points, np.ldexp(reference.points, k))
    assert np.array_equal(mesh.simplices, reference.simplices)
    assert np.array_equal(mesh.constraint_edges, reference.constraint_edges)
    assert mesh.refinement_complete == reference.refinement_complete
    assert np.array_equal(mesh.angles, reference.angles)


@pytest.mark.parametrize("scale", [1e-200, 1e-150, 1e-100, 1e100, 1e150, 1e200])
def test_bounds_hold_at_every_scale(scale: float) -> None:
    """Squared lengths of 1e-200 underflow and of 1e200 overflow: the bound must hold anyway."""
    reference = holed(1.0).refine(max_edge=0.05)
    mesh = holed(scale).refine(max_edge=0.05 * scale)
    assert mesh.refinement_complete
    assert_valid_mesh(mesh)
    assert edge_lengths(mesh).max() <= 0.05 * scale
    assert mesh.smallest_angle >= 20.0 - 1e-9
    assert abs(mesh.nsimplex - reference.nsimplex) <= 0.02 * reference.nsimplex
    # The areas themselves (1e-400, 1e400) are not doubles: the mesh scaled back to 1 covers the
    # same area as the reference.
    p = mesh.points[mesh.simplices] / scale
    d1, d2 = p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]
    total = 0.5 * (d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0]).sum()
    assert total == pytest.approx(reference.areas.sum(), rel=1e-9)


def test_a_tiny_area_bound_at_a_tiny_scale_is_met() -> None:
    """A unit square scaled by 1e-150 (areas 1e-300, ordinary doubles) with max_area=1e-302."""
    mesh = pdl.ConstrainedDelaunay(HOLED[0][:4] * 1e-150, HOLED[1][:4]).refine(max_area=1e-302)
    assert mesh.refinement_complete
    assert_valid_mesh(mesh)
    assert mesh.areas.max() <= 1e-302
    assert mesh.areas.sum() == pytest.approx(1e-300, rel=1e-9)


@settings(max_examples=60, deadline=None)
@given(
    # Coordinates 0 or at least 1e-3 in size: scaled by up to 2**-1000 they stay normal doubles.
    corners=st.lists(
        st.one_of(st.just(0.0), st.floats(1e-3, 1), st.floats(-1, -1e-3)), min_size=6, max_size=6
    ),
    k=st.integers(-1000, 1020),
    decimal=st.sampled_from([1e-200, 1e-100, 1e100, 1e200]),
)
def test_angles_are_the_same_at_every_scale(corners: list[float], k: int, decimal: float) -> None:
    p = np.array(corners).reshape(3, 2)
    d1, d2 = p[1] - p[0], p[2] - p[0]
    if abs(d1[0] * d2[1] - d1[1] * d2[0]) < 1e-6:
        return
    tri = pdl.ConstrainedDelaunay(p)
    exact = pdl.ConstrainedDelaunay(np.ldexp(p, k))
    assert np.array_equal(np.sort(exact.angles), np.sort(tri.angles))  # powers of two: exact
    near = pdl.ConstrainedDelaunay(p * decimal)
    np.testing.assert_allclose(np.sort(near.angles), np.sort(tri.angles), rtol=1e-9, atol=1e-9)
    assert near.smallest_angle == pytest.approx(tri.smallest_angle, rel=1e-9)


# -- budgets --------------------------------------------------------------------------------------

TRIANGLE = (np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]]), [[0, 1], [1, 2], [2, 0]])


@pytest.mark.parametrize(
    ("kwargs", "named"),
    [
        ({"max_area": 1e-12}, "max_area=1e-12"),
        ({"max_edge": 1e-170}, "max_edge=1e-170"),  # its square underflows
        ({"max_area": 1e-6, "max_edge": 1e-8}, "max_edge=1e-08"),  # the binding one is named
    ],
)
def test_bounds_beyond_the_default_budget_are_refused_up_front(kwargs, named: str) -> None:
    cdt = pdl.ConstrainedDelaunay(*TRIANGLE)
    with pytest.raises(ValueError, match=f"{named} asks for about .* points.*max_points"):
        cdt.refine(**kwargs)


@pytest.mark.parametrize("kwargs", [{"max_area": 1e-12}, {"max_edge": 1e-170}])
def test_a_budget_below_the_bounds_stops_there_with_a_mesh_of_the_whole_domain(kwargs) -> None:
    cdt = pdl.ConstrainedDelaunay(*TRIANGLE)
    with pytest.warns(UserWarning, match="point budget"):
        mesh = cdt.refine(max_points=20_000, **kwargs)
    assert mesh.npoints == 20_000
    assert not mesh.refinement_complete
    assert_valid_mesh(mesh)
    assert mesh.areas.sum() == pytest.approx(0.5, rel=1e-12)
    # Spread over the domain (the lattice), not piled up where the mesher started.
    assert mesh.areas.max() < 20 * 0.5 / mesh.nsimplex


def wedge(theta: float) -> list[list[float]]:
    return [[0.0, 0.0], [1.0, 0.0], [math.cos(theta), math.sin(theta)]]


def strip(width: float, length: float = 1.0) -> list[list[float]]:
    return [[0.0, 0.0], [length, 0.0], [length, width], [0.0, width]]


@pytest.mark.parametrize(
    ("polygon", "named"),
    [
        (strip(1.0, 1e9), r"constrained edges 1 apart over a stretch of 1e\+09"),
        (
            [[0, 0], [4, 0], [4, 4], [-1e200, 4]],
            r"an angle of 2.29e-198 degrees at \(-1e\+200, 4.0\)",
        ),
    ],
)
def test_angles_that_ask_for_more_than_the_default_budget_are_refused_up_front(
    polygon, named: str
) -> None:
    # Between constrained edges at an angle theta a mesh to min_angle needs about
    # 2 min_angle / theta points (radians), across a strip about 2.3 min_angle length / width.
    # (Input corners below one degree take a few points per shell, where the doubles resolve
    # the wedge's far end: this one's is 4 wide at 1e200, below their resolution.)
    cdt = pdl.triangulate_polygon(polygon)
    with pytest.raises(ValueError, match=f"min_angle=20.0 asks for about .* points.*{named}"):
        cdt.refine(20.0)
    with pytest.warns(UserWarning, match="point budget"):
        mesh = cdt.refine(20.0, max_points=2_000)
    assert mesh.npoints == 2_000
    assert_valid_mesh(mesh)


@pytest.mark.parametrize("min_angle", [5.0, 20.0])
@pytest.mark.parametrize(
    "polygon",
    [wedge(2e-2), wedge(3e-2), strip(1e-2), strip(1e-4), strip(1e-3, 10.0)],
    ids=["wedge 2e-2", "wedge 3e-2", "strip 1e-2", "strip 1e-4", "strip 1e-3 x 10"],
)
def test_the_estimate_of_what_angles_ask_for_is_no_more_than_the_mesh(
    polygon, min_angle: float
) -> None:
    # (Wedges above one degree: below, Miller, Pav and Walkington's rule ends them in a few
    # dozen points, as test_refine_quality.py's test_a_corner_below_a_degree_... tests.)
    # A lower bound, so that refusing by it never refuses a mesh the budget holds: before any
    # point is added, the progress reports' total is the estimate (on top of the input, 4 or 3
    # points and as many segments).
    reports: list[tuple[int, int]] = []
    cdt = pdl.triangulate_polygon(polygon)
    mesh = cdt.refine(min_angle, progress=lambda done, total: reports.append((done, total)))
    assert mesh.refinement_complete
    added = mesh.npoints - cdt.npoints
    estimate = max(total for done, total in reports if done == 2 * cdt.npoints) - 2 * cdt.npoints
    assert 0.25 * added < estimate <= added


def test_steps_that_add_no_point_stop_refinement() -> None:
    """A point 1e-17 from an edge cannot be split away from; the mesher's steps there add no
    point. They are bounded by the points added: refinement stops long before the budget."""
    cdt = pdl.ConstrainedDelaunay(
        [[0, 0], [1, 0], [0, 1], [0.5, 1e-17]], [[0, 1], [1, 2], [2, 0]], domain="enclosed"
    )
    with pytest.warns(UserWarning, match="added no point"):
        mesh = cdt.refine(20.0, max_points=100_000)
    assert mesh.npoints < 5_000
    assert not mesh.refinement_complete
    assert_valid_mesh(mesh)
    assert mesh.areas.sum() == pytest.approx(cdt.areas.sum(), rel=1e-12)


def test_the_polygon_batch_takes_a_point_budget() -> None:
    square = [[0, 0], [1, 0], [1, 1], [0, 1]]
    batch = pdl.triangulate_many_polygons([square] * 3, max_area=1e-4, max_points=300)
    assert [m.npoints for m in batch] == [300] * 3
    assert not batch.refinement_complete.any()
    with pytest.raises(ValueError, match=r"polygons\[0\]: max_area=1e-12 asks for about"):
        pdl.triangulate_many_polygons([square], max_area=1e-12)
    batch = pdl.triangulate_many_polygons([square], max_area=1e-12, max_points=1000)
    assert batch[0].npoints == 1000 and not batch.refinement_complete[0]
    with pytest.raises(ValueError, match="max_points bounds refinement"):
        pdl.triangulate_many_polygons([square], max_points=1000)
