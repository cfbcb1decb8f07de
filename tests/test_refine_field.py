"""Graded refinement through the core: an area field (a background of triangles, each with its
own bound, as Triangle's -r -a) bounds every refined triangle by the background triangle that
holds its centroid, on top of the uniform bounds; seeded by a graded lattice, scale invariant,
refused beyond the point budget, checked at the boundary, and interruptible."""

from __future__ import annotations

import math
import re

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial import Delaunay

from cdt_helpers import pslg, run_isolated, square
from pydelaunay import _core
from signal_helpers import INTERRUPTED, interrupted, signals_handled_during

#: Rounding in numpy's areas and barycentric coordinates; the core's tests are exact.
SLACK = 1e-9


class Stop(Exception):
    pass


def background(n: int, lo: float = 0.0, hi: float = 1.0, seed: int = 0):
    """A Delaunay background over [lo, hi]^2: its corners and n random points inside."""
    rng = np.random.default_rng(seed)
    pts = np.concatenate([square(lo, hi), lo + (hi - lo) * rng.random((n, 2))])
    return pts, Delaunay(pts).simplices.astype(np.int32)


def graded(points: np.ndarray, triangles: np.ndarray, small: float, ratio: float) -> np.ndarray:
    """Bounds from `small` at x = 0 to `small * ratio` at x = 1, by the centroid's x."""
    x = points[triangles].mean(axis=1)[:, 0]
    return small * ratio ** np.clip(x, 0, 1)


def field(points, triangles, bounds, name: str | None = None) -> _core.AreaField:
    args = (np.ascontiguousarray(points, np.float64), np.ascontiguousarray(triangles, np.int32))
    bounds = np.ascontiguousarray(bounds, np.float64)
    return _core.AreaField(*args, bounds) if name is None else _core.AreaField(*args, bounds, name)


def refine(points, segments, area_field=None, progress=None, **bounds):
    """(result, mesh points, simplices) of the refined constrained triangulation."""
    options = _core.ConstrainedOptions()
    options.refine = True
    options.domain = bounds.pop("domain", _core.DomainRule.hull)
    if "holes" in bounds:
        options.holes = np.asarray(bounds.pop("holes"), dtype=np.float64)
    for name, value in bounds.items():
        setattr(options, name, value)
    options.area_field = area_field
    points = np.ascontiguousarray(points, np.float64)
    segments = np.ascontiguousarray(segments, np.int32).reshape(-1, 2)
    result = _core.triangulate_constrained(points, segments, options, None, progress)
    mesh = np.concatenate([points, result.arrays.added_points])
    return result, mesh, result.arrays.simplices


def areas(mesh: np.ndarray, simplices: np.ndarray) -> np.ndarray:
    a, b, c = (mesh[simplices[:, i]] for i in range(3))
    return 0.5 * np.abs((b - a)[:, 0] * (c - a)[:, 1] - (b - a)[:, 1] * (c - a)[:, 0])


def smallest_angle(mesh: np.ndarray, simplices: np.ndarray) -> float:
    corners = mesh[simplices]
    u = np.roll(corners, -1, axis=1) - corners
    v = np.roll(corners, 1, axis=1) - corners
    cross = u[..., 0] * v[..., 1] - u[..., 1] * v[..., 0]
    return float(np.degrees(np.arctan2(np.abs(cross), (u * v).sum(axis=-1))).min())


def centroids(mesh: np.ndarray, simplices: np.ndarray) -> np.ndarray:
    a, b, c = (mesh[simplices[:, i]] for i in range(3))
    return (a + b + c) / 3  # as CGAL::centroid rounds it


def barycentric(points: np.ndarray, triangles: np.ndarray, q: np.ndarray) -> np.ndarray:
    """(len(q), len(triangles), 3) barycentric coordinates of every query in every triangle."""
    a, b, c = (points[triangles[:, i]] for i in range(3))
    det = (b - a)[:, 0] * (c - a)[:, 1] - (b - a)[:, 1] * (c - a)[:, 0]
    d = q[:, None, :] - a[None]
    lb = (d[..., 0] * (c - a)[:, 1] - d[..., 1] * (c - a)[:, 0]) / det
    lc = ((b - a)[:, 0] * d[..., 1] - (b - a)[:, 1] * d[..., 0]) / det
    return np.stack([1 - lb - lc, lb, lc], axis=-1)


def assert_field_met(mesh, simplices, points, triangles, bounds, max_area=math.inf) -> int:
    """Every refined triangle meets max_area and the bound of the background triangle holding its
    centroid: strictly inside one (beyond rounding), its bound; near edges, at least the largest
    bound of those it is near (the core takes the smallest of those that hold it exactly).
    Returns how many triangles were checked strictly inside a bounded background triangle."""
    area = areas(mesh, simplices)
    assert area.max() <= max_area * (1 + SLACK)
    bounds = np.where(np.asarray(bounds) > 0, bounds, np.inf)  # NaN compares False: no bound
    lam = barycentric(points, triangles, centroids(mesh, simplices))
    inside, near = (lam > 1e-9).all(axis=-1), (lam > -1e-9).all(axis=-1)
    strict = np.where(inside, bounds[None, :], np.inf).min(axis=1)
    assert (area <= strict * (1 + SLACK)).all()
    loose = np.where(near, bounds[None, :], -np.inf).max(axis=1)
    bounded = np.isfinite(loose)
    assert (area[bounded] <= loose[bounded] * (1 + SLACK)).all()
    return int(np.isfinite(strict).sum())


UNIT = pslg([square(0, 1)])


def test_every_triangle_meets_the_bound_of_its_background_triangle():
    pts, tris = background(30)
    bounds = graded(pts, tris, 2e-4, 20)
    result, mesh, simplices = refine(*UNIT, field(pts, tris, bounds))
    assert result.refinement_complete
    assert assert_field_met(mesh, simplices, pts, tris, bounds) > 0.95 * len(simplices)
    assert smallest_angle(mesh, simplices) >= 20 - 1e-9


def test_field_and_max_area_both_bind():
    pts, tris = background(20)
    bounds = graded(pts, tris, 1e-4, 50)
    result, mesh, simplices = refine(*UNIT, field(pts, tris, bounds), max_area=1e-3)
    assert result.refinement_complete
    assert_field_met(mesh, simplices, pts, tris, bounds, max_area=1e-3)
    assert areas(mesh, simplices).max() > 1e-4  # the field's large bounds let triangles grow


def test_a_field_of_one_bound_is_max_area():
    pts, tris = background(25)
    b = 3e-4
    _, mesh, simplices = refine(*UNIT, field(pts, tris, np.full(len(tris), b)))
    _, _, usimplices = refine(*UNIT, max_area=b)
    assert areas(mesh, simplices).max() <= b * (1 + SLACK)
    # Same bound met with about the same number of triangles (the lattices differ only by
    # where the background's edges cut them).
    assert 0.8 < len(simplices) / len(usimplices) < 1.35


def test_graded_sizes_grade():
    pts, tris = background(40)
    small, ratio = 5e-5, 100.0
    bounds = graded(pts, tris, small, ratio)
    _, mesh, simplices = refine(*UNIT, field(pts, tris, bounds))
    area, x = areas(mesh, simplices), centroids(mesh, simplices)[:, 0]
    left, right = area[x < 0.2].mean(), area[x > 0.8].mean()
    assert right / left > 0.25 * ratio**0.6  # the bounds' ratio between the strips' middles
    # About a lattice's number of triangles: no fewer than the bounds allow, and not many more.
    needed = (areas(pts, tris) / bounds).sum()
    assert needed <= len(simplices) <= 3 * needed


def test_a_background_of_slivers():
    # A fan from one corner to 200 points along the far sides: long thin triangles whose boxes
    # overlap (a domain's own triangulation, with a bound per region, looks like this).
    t = np.linspace(0, 1, 101)
    rim = np.concatenate([np.stack([np.ones(101), t], 1), np.stack([t[::-1], np.ones(101)], 1)[1:]])
    pts = np.concatenate([[[0.0, 0.0]], rim])
    tris = np.array([[0, i, i + 1] for i in range(1, len(pts) - 1)], dtype=np.int32)
    bounds = 1e-4 * 4.0 ** (np.arange(len(tris)) % 2)
    result, mesh, simplices = refine(*UNIT, field(pts, tris, bounds))
    assert result.refinement_complete
    assert_field_met(mesh, simplices, pts, tris, bounds)
    needed = (areas(pts, tris) / bounds).sum()
    assert needed <= len(simplices) <= 3 * needed


def test_nan_and_nonpositive_bounds_bound_nothing():
    pts, tris = background(30)
    bounds = graded(pts, tris, 2e-4, 10)
    unbounded = np.arange(len(tris)) % 3 == 0
    holes = bounds.copy()
    holes[unbounded] = np.array([np.nan, 0.0, -1.0])[np.arange(unbounded.sum()) % 3]
    _, mesh, simplices = refine(*UNIT, field(pts, tris, holes))
    _, kept_mesh, kept_simplices = refine(*UNIT, field(pts, tris[~unbounded], bounds[~unbounded]))
    np.testing.assert_array_equal(
        mesh, kept_mesh
    )  # the same mesh: those triangles count for nothing
    np.testing.assert_array_equal(simplices, kept_simplices)
    assert_field_met(mesh, simplices, pts, tris, holes)
    # No bound anywhere is refinement by angle alone.
    _, none_mesh, none_simplices = refine(*UNIT, field(pts, tris, np.full(len(tris), np.nan)))
    _, plain_mesh, plain_simplices = refine(*UNIT)
    np.testing.assert_array_equal(none_mesh, plain_mesh)
    np.testing.assert_array_equal(none_simplices, plain_simplices)


@pytest.mark.parametrize(
    "where",
    [
        (np.empty((0, 2)), np.empty((0, 3), np.int32), np.empty(0)),
        (square(2, 3), np.array([[0, 1, 2], [0, 2, 3]], np.int32), np.array([1e-5, 1e-5])),
    ],
    ids=["empty", "beside the domain"],
)
def test_a_field_that_holds_no_triangle_bounds_nothing(where):
    _, mesh, simplices = refine(*UNIT, field(*where), max_area=1e-2)
    _, plain_mesh, plain_simplices = refine(*UNIT, max_area=1e-2)
    np.testing.assert_array_equal(mesh, plain_mesh)
    np.testing.assert_array_equal(simplices, plain_simplices)


def test_a_field_over_part_of_the_domain():
    # The background covers the left half only: the right half has max_area alone.
    pts = np.array([[-1, -1], [0.5, -1], [0.5, 2], [-1, 2]], dtype=np.float64)
    tris = np.array([[0, 1, 2], [0, 2, 3]], dtype=np.int32)
    bounds = np.array([1e-4, 2e-4])
    _, mesh, simplices = refine(*UNIT, field(pts, tris, bounds), max_area=2e-3)
    assert_field_met(mesh, simplices, pts, tris, bounds, max_area=2e-3)
    area, x = areas(mesh, simplices), centroids(mesh, simplices)[:, 0]
    assert area[x > 0.6].max() > 2e-4


def test_field_with_holes_and_constrained_edges():
    points, segments = pslg([square(0, 4), square(1, 3)])
    # A free constrained edge across the ring's bottom.
    points = np.concatenate([points, [[0.5, 0.2], [3.5, 0.7]]])
    segments = np.concatenate([segments, [[8, 9]]]).astype(np.int32)
    pts, tris = background(30, lo=-0.5, hi=4.5, seed=1)
    bounds = graded(pts / 4, tris, 4e-3, 30)
    result, mesh, simplices = refine(
        points, segments, field(pts, tris, bounds), domain=_core.DomainRule.enclosed, holes=[[2, 2]]
    )
    assert result.refinement_complete
    assert_field_met(mesh, simplices, pts, tris, bounds)
    assert areas(mesh, simplices).sum() == pytest.approx(12, rel=1e-12)  # the hole stays empty
    inside_hole = (np.abs(centroids(mesh, simplices) - 2) < 1).all(axis=1)
    assert not inside_hole.any()
    edges = {
        tuple(sorted(e)) for t in simplices for e in ((t[0], t[1]), (t[1], t[2]), (t[2], t[0]))
    }
    # The constrained edge is a chain of mesh edges from one end to the other.
    (dx, dy), rel = mesh[9] - mesh[8], mesh - mesh[8]
    on = np.flatnonzero(np.abs(dx * rel[:, 1] - dy * rel[:, 0]) < 1e-12)
    chain = sorted(on, key=lambda i: mesh[i][0])
    assert chain[0] == 8 and chain[-1] == 9
    assert all(tuple(sorted(p)) in edges for p in zip(chain, chain[1:], strict=False))


def test_graded_mesh_is_scale_invariant():
    pts, tris = background(15)
    bounds = graded(pts, tris, 5e-4, 10)
    _, mesh, simplices = refine(*UNIT, field(pts, tris, bounds), max_area=4e-3)
    scale = 2.0**40
    _, big, big_simplices = refine(
        UNIT[0] * scale,
        UNIT[1],
        field(pts * scale, tris, bounds * scale**2),
        max_area=4e-3 * scale**2,
    )
    np.testing.assert_array_equal(big, mesh * scale)
    np.testing.assert_array_equal(big_simplices, simplices)


def test_a_field_beyond_the_budget_is_refused_up_front():
    pts, tris = background(10)
    tiny = np.full(len(tris), 1e-9)
    with pytest.raises(
        ValueError, match=r"^triangle_max_area asks for about \d\.\de\+0[89] points, more"
    ):
        refine(*UNIT, field(pts, tris, tiny))
    with pytest.raises(ValueError, match=r"^size asks for about \d\.\de\+0[89] points"):
        refine(*UNIT, field(pts, tris, tiny, name="size"))
    # The field's part beyond the domain counts for nothing: no refusal.
    far = np.array([[-1e3, -1e3], [1e3, -1e3], [0, 1e3]], dtype=np.float64)
    result, mesh, simplices = refine(*UNIT, field(far, np.array([[0, 1, 2]]), [1e-4]))
    assert result.refinement_complete
    assert areas(mesh, simplices).max() <= 1e-4 * (1 + SLACK)
    # With a budget, refinement goes up to it.
    result, mesh, _ = refine(*UNIT, field(pts, tris, tiny), max_points=5000)
    assert not result.refinement_complete
    assert len(mesh) <= 5000


def test_progress_rises_to_the_estimate_and_a_raise_stops_it():
    pts, tris = background(20)
    bounds = graded(pts, tris, 2e-5, 10)
    calls: list[tuple[int, int]] = []
    _, mesh, _ = refine(*UNIT, field(pts, tris, bounds), progress=lambda d, t: calls.append((d, t)))
    assert len(calls) > 3
    done = [d for d, _ in calls]
    assert done == sorted(done)
    final = len(mesh) + 4  # points and segments of the input count too
    refining = [t for d, t in calls if t > 8]  # past the build's 4 points and 4 segments
    assert refining
    assert all(0.5 * final <= t <= 2 * final for t in refining)  # the estimate, from the start
    assert calls[-1][0] <= calls[-1][1]

    def stop(done: int, total: int) -> None:
        if done > 0.3 * total:
            raise Stop

    with pytest.raises(Stop):
        refine(*UNIT, field(pts, tris, bounds), progress=stop)


# A graded field over the unit square, refined to about 6e5 triangles in a child process.
SIGNAL_SETUP = """
from scipy.spatial import Delaunay
from pydelaunay import _core
g = np.linspace(0, 1, 17)
bg = np.array([(x, y) for y in g for x in g])
tris = Delaunay(bg).simplices.astype(np.int32)
bounds = 5e-7 * 30.0 ** bg[tris].mean(axis=1)[:, 0]
options = _core.ConstrainedOptions()
options.refine = True
options.area_field = _core.AreaField(bg, tris, bounds)
square = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], dtype=float)
ring = np.array([[0, 1], [1, 2], [2, 3], [3, 0]], dtype=np.int32)
same = np.array_equal
def call():
    return _core.triangulate_constrained(square, ring, options, None, None, True).arrays.simplices
"""


def test_signals_are_handled_while_a_field_refines():
    assert signals_handled_during(SIGNAL_SETUP) >= 5


def test_ctrl_c_stops_a_field_refinement():
    assert interrupted(SIGNAL_SETUP, delay=0.3) == INTERRUPTED


def test_area_field_round_trips_through_the_options():
    pts, tris = background(5)
    bounds = graded(pts, tris, 1e-3, 2)
    options = _core.ConstrainedOptions()
    assert options.area_field is None
    options.area_field = field(pts, tris, bounds, name="size")
    got = options.area_field
    assert got is not None and got.name == "size"
    np.testing.assert_array_equal(got.points, pts)
    np.testing.assert_array_equal(got.triangles, tris)
    np.testing.assert_array_equal(got.max_area, bounds)
    options.area_field = None
    assert options.area_field is None
    assert got.points.shape == pts.shape  # a copy: still there


GOOD = (square(0, 1), np.array([[0, 1, 2], [0, 2, 3]], dtype=np.int32), np.array([1e-3, 2e-3]))


@pytest.mark.parametrize(
    ("which", "value", "message"),
    [
        (0, np.zeros((4, 3)), "AreaField points must have shape (n, 2)"),
        (
            0,
            np.array([[0, 0], [1, 0], [1, np.inf], [0, 1]], dtype=np.float64),
            "not finite in row 2",
        ),
        (
            0,
            np.array([[0, 0], [1, 0], [1, 1], [np.nan, 1]], dtype=np.float64),
            "not finite in row 3",
        ),
        (1, np.array([[0, 1, 2, 3]], dtype=np.int32), "AreaField triangles must have shape (m, 3)"),
        (1, np.array([[0, 1, 2], [0, 2, 4]], dtype=np.int32), "index out of range in row 1"),
        (1, np.array([[0, 1, 2], [-1, 2, 3]], dtype=np.int32), "index out of range in row 1"),
        (2, np.array([1e-3]), "AreaField max_area must have shape (m,)"),
        (2, np.array([[1e-3, 2e-3]]), "AreaField max_area must have shape (m,)"),
    ],
)
def test_a_bad_field_is_a_value_error_naming_it(which, value, message):
    args = list(GOOD)
    args[which] = value
    with pytest.raises(ValueError, match=re.escape(message)):
        _core.AreaField(*args)


def test_unconverted_arrays_are_a_type_error():
    with pytest.raises(TypeError):
        _core.AreaField(GOOD[0].astype(np.float32), GOOD[1], GOOD[2])
    with pytest.raises(TypeError):
        _core.AreaField(GOOD[0], GOOD[1].astype(np.int64), GOOD[2])


def test_degenerate_and_overlapping_background_triangles():
    # A clockwise triangle, one of no area, and two overlapping: the smallest bound holds.
    pts = np.array([[0, 0], [1, 0], [1, 1], [0, 1], [0.5, 0.5], [2, 2]], dtype=np.float64)
    tris = np.array([[0, 2, 1], [0, 4, 5], [0, 1, 3], [1, 2, 3]], dtype=np.int32)
    bounds = np.array([4e-4, 1e-6, 1e-3, 2e-4])
    _, mesh, simplices = refine(*UNIT, field(pts, tris, bounds))
    keep = [0, 2, 3]  # the collinear one bounds nothing
    assert_field_met(mesh, simplices, pts, tris[keep], bounds[keep])


@settings(max_examples=15, deadline=None)
@given(
    n=st.integers(0, 30),
    seed=st.integers(0, 2**16),
    small=st.floats(1e-4, 1e-3),
    ratio=st.floats(1, 30),
    angle=st.sampled_from([0.0, 20.0, 28.0]),
)
def test_random_fields_are_met(n, seed, small, ratio, angle):
    pts, tris = background(n, lo=-0.2, hi=1.2, seed=seed)
    rng = np.random.default_rng(seed)
    bounds = small * ratio ** rng.random(len(tris))
    result, mesh, simplices = refine(*UNIT, field(pts, tris, bounds), min_angle=angle)
    assert result.refinement_complete
    assert_field_met(mesh, simplices, pts, tris, bounds)
    if angle:
        assert smallest_angle(mesh, simplices) >= angle - 1e-9


def test_a_size_above_the_guarantee_stops_at_the_point_budget() -> None:
    """refine(40, size=...) (the fuzz harness's find): the background mesh was refined at 40
    degrees with no point budget, and never finished. It is refined at most at
    GUARANTEED_MIN_ANGLE, under the call's max_points; the mesh stops at the budget."""
    result = run_isolated(
        "import warnings\n"
        "import numpy as np\n"
        "cdt = pdl.ConstrainedDelaunay(np.random.default_rng(0).random((10, 2)),"
        " [[0, 1], [2, 3], [4, 5]])\n"
        "with warnings.catch_warnings(record=True) as caught:\n"
        "    warnings.simplefilter('always')\n"
        "    mesh = cdt.refine(40.0, size=lambda xy: np.abs(xy[:, 0]) + 1e-3, max_points=210)\n"
        "assert mesh.npoints <= 210 and not mesh.refinement_complete\n"
        "assert abs(mesh.areas.sum() - cdt.areas.sum()) <= 1e-12 * cdt.areas.sum()\n"
        "assert any('above 33' in str(w.message) for w in caught), caught\n"
    )
    assert result.returncode == 0, result.stderr[-2000:]


def test_a_graded_lattice_skips_its_slivers() -> None:
    """A hull of ten random points under a size of |x| + 1e-3 at 20 degrees: the background
    mesh's long slivers with small bounds had rows by the billion in the lattice, and the
    refinement ran for minutes (the fuzz harness's find). Now the mesher fills them, and the
    mesh is complete and within the sizes."""
    result = run_isolated(
        "import numpy as np\n"
        "cdt = pdl.ConstrainedDelaunay(np.random.default_rng(0).random((10, 2)),"
        " [[0, 1], [2, 3], [4, 5]])\n"
        "size = lambda xy: np.abs(xy[:, 0]) + 1e-3\n"
        "mesh = cdt.refine(20.0, size=size, max_points=210)\n"
        "assert mesh.npoints <= 210\n"
        "assert abs(mesh.areas.sum() - cdt.areas.sum()) <= 1e-12 * cdt.areas.sum()\n"
        "if mesh.refinement_complete:\n"
        "    c = mesh.points[mesh.simplices].mean(axis=1)\n"
        "    assert (mesh.areas <= np.sqrt(3) / 4 * size(c) ** 2 * (1 + 1e-9)).all()\n"
    )
    assert result.returncode == 0, result.stderr[-2000:]
