"""Shared checks and inputs for constrained Delaunay triangulations (ConstrainedDelaunay,
triangulate_polygon, refine), by the theory.

The checks use the library's exact predicates and rational arithmetic, never the arrays'
own claims: segments are walked as chains of constraint edges, emptiness of circumcircles is
decided with ``pdl.incircle``, visibility with exact segment tests over Fractions.

Input points exactly on a segment (``pdl.orient2d == 0`` and between its ends) must be on its
chain. Points the algorithm computed (crossings, midpoints) are doubles and cannot in general
lie exactly on a segment, and CGAL may route a crossing through a vertex a hair's breadth away
(1e-85 off, seen with Exact_predicates_tag); so a chain may pass through any vertex within
``NEAR`` (relative) of its segment.
"""

from __future__ import annotations

import subprocess
import sys
import textwrap
from collections import defaultdict
from fractions import Fraction
from types import SimpleNamespace
from typing import Any

import numpy as np
import triangle
from hypothesis import assume
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components

import pydelaunay as pdl
from conftest import (
    assert_ccw_and_neighbors,
    assert_globally_delaunay,
    edge_set,
    exact_orient,
    expected_dimension,
    interior_edge_pairs,
    lowest_equal_index,
    rational,
    shoelace,
)

#: Distance, relative to a segment's length, within which a vertex counts as lying on it:
#: computed crossings and midpoints are a few units in the last place off.
NEAR = 1e-12

# -- inputs ----------------------------------------------------------------------------------------


def ring_segments(start: int, k: int) -> np.ndarray:
    """Segments closing the ring of points start, ..., start + k - 1."""
    idx = np.arange(start, start + k)
    return np.stack([idx, np.roll(idx, -1)], axis=1)


def pslg(rings: list[np.ndarray], extra: np.ndarray | None = None) -> tuple[np.ndarray, ...]:
    """Points and segments of the rings (open, one after the other), then extra free points."""
    points = [np.asarray(r, dtype=np.float64) for r in rings]
    segments, start = [], 0
    for ring in points:
        segments.append(ring_segments(start, len(ring)))
        start += len(ring)
    if extra is not None:
        points.append(np.asarray(extra, dtype=np.float64).reshape(-1, 2))
    return np.concatenate(points), np.concatenate(segments)


def regular_polygon(k: int, radius: float = 1.0, center=(0.0, 0.0), phase: float = 0.0):
    """A counter-clockwise regular k-gon."""
    t = phase + 2 * np.pi * np.arange(k) / k
    return np.stack([center[0] + radius * np.cos(t), center[1] + radius * np.sin(t)], axis=1)


def square(lo: float, hi: float) -> np.ndarray:
    return np.array([[lo, lo], [hi, lo], [hi, hi], [lo, hi]], dtype=np.float64)


def star_with_hole(
    jitter: np.ndarray, radii: np.ndarray, hole_k: int, hole_scale: float, phase: float
) -> tuple[np.ndarray, np.ndarray]:
    """A star-shaped polygon around the origin (vertex i at angle 2 pi (i + 0.8 jitter_i) / n,
    radius radii_i) and a regular hole polygon around the origin, strictly inside it.

    Consecutive angles are less than 2 pi 1.8 / n <= pi apart (n >= 4), so the star contains the
    disk of radius min(radii) cos(gap / 2); the hole's circumradius is hole_scale (< 1) times that.
    """
    n = len(radii)
    theta = 2 * np.pi * (np.arange(n) + 0.8 * np.asarray(jitter)) / n
    outer = np.stack([radii * np.cos(theta), radii * np.sin(theta)], axis=1)
    gap = np.max(np.diff(np.append(theta, theta[0] + 2 * np.pi)))
    inner_radius = hole_scale * float(np.min(radii)) * np.cos(gap / 2)
    return outer, regular_polygon(hole_k, inner_radius, phase=phase)


def corner_angles(ring: np.ndarray) -> np.ndarray:
    """Interior angles (degrees) of a counter-clockwise ring, reflex ones above 180."""
    u = np.roll(ring, -1, axis=0) - ring
    v = np.roll(ring, 1, axis=0) - ring
    cross = u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0]
    return np.degrees(np.arctan2(cross, (u * v).sum(axis=1))) % 360


def triangle_reference(points: np.ndarray, segments: np.ndarray, holes: Any = None) -> dict:
    """Triangle's constrained Delaunay triangulation of the PSLG (switch -p), with 'triangles'
    always present."""
    pslg_in: dict[str, Any] = {"vertices": points}
    if len(segments):  # the triangle package fails on an empty segment array
        pslg_in["segments"] = segments
    if holes is not None and len(holes):
        pslg_in["holes"] = np.asarray(holes, dtype=np.float64)
    out = triangle.triangulate(pslg_in, "p")
    out.setdefault("triangles", np.empty((0, 3), dtype=np.int32))
    return out


def triangle_can_take(points: np.ndarray) -> bool:
    """Whether Triangle's predicates are exact on these coordinates: they underflow on tiny
    ones (with 1e-89 and 1e-309 it keeps a triangle that no segment encloses)."""
    nonzero = np.abs(points[points != 0])
    return bool(np.all(nonzero >= 1e-100))


def triangle_area(points: np.ndarray, simplices: np.ndarray) -> float:
    t = np.asarray(points)[np.asarray(simplices)]
    d1, d2 = t[:, 1] - t[:, 0], t[:, 2] - t[:, 0]
    return float(np.abs(d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0]).sum() / 2)


def polygon_area(exterior: np.ndarray, holes: list[np.ndarray] = ()) -> float:
    """Shoelace area of a polygon minus its holes (any orientation)."""
    return abs(shoelace(np.asarray(exterior))) - sum(abs(shoelace(np.asarray(h))) for h in holes)


def run_isolated(code: str, timeout: float = 20.0) -> subprocess.CompletedProcess:
    """Run ``code`` (numpy as np and pydelaunay as pdl imported, warnings silenced) in a fresh
    interpreter, so that a crash or a hang fails one test instead of ending the whole run. The
    timeout only tells a hang from an answer (the inputs take milliseconds); a hang comes back
    with returncode None."""
    prelude = "import warnings\nwarnings.simplefilter('ignore')\nimport numpy as np\n"
    prelude += "import pydelaunay as pdl\n"
    command = [sys.executable, "-X", "faulthandler", "-c", prelude + textwrap.dedent(code)]
    try:
        return subprocess.run(command, capture_output=True, text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        return subprocess.CompletedProcess(command, None, "", f"no answer after {timeout} s")


# -- hypothesis strategies -------------------------------------------------------------------------


@st.composite
def star_polygons(draw: st.DrawFn) -> tuple[np.ndarray, np.ndarray]:
    """A random star-shaped polygon and a small regular hole around its centre."""
    n = draw(st.integers(4, 14))
    jitter = draw(arrays(np.float64, n, elements=st.floats(0, 1)))
    radii = draw(arrays(np.float64, n, elements=st.floats(0.2, 1)))
    return star_with_hole(
        jitter, radii, draw(st.integers(3, 6)), draw(st.floats(0.1, 0.9)), draw(st.floats(0, 6))
    )


@st.composite
def segment_soups(draw: st.DrawFn, grid: bool) -> tuple[np.ndarray, np.ndarray]:
    """A few points (floats, or small integers for collinear overlaps and exact crossings) and
    segments between them, any of which may cross."""
    n = draw(st.integers(3, 12))
    if grid:
        points = draw(arrays(np.int64, (n, 2), elements=st.integers(0, 5))).astype(np.float64)
    else:
        points = draw(arrays(np.float64, (n, 2), elements=st.floats(0, 1)))
    pairs = draw(st.lists(st.tuples(st.integers(0, n - 1), st.integers(0, n - 1)), max_size=8))
    segments = np.array([p for p in pairs if np.any(points[p[0]] != points[p[1]])], dtype=np.int64)
    # Collinear inputs have a test of their own (test_constrained.py).
    assume(expected_dimension(points) == 2)
    return points, segments.reshape(-1, 2)


# -- exact geometry --------------------------------------------------------------------------------


def on_segment(a: np.ndarray, b: np.ndarray, p: np.ndarray) -> np.ndarray:
    """Whether each point p lies on the closed segment ab, exactly: collinear (pdl.orient2d)
    and inside the segment's bounding box (float comparisons are exact)."""
    p = np.atleast_2d(p)
    lo, hi = np.minimum(a, b), np.maximum(a, b)
    inside = np.all((p >= lo) & (p <= hi), axis=1)
    return inside & (np.asarray(pdl.orient2d(a, b, p)) == 0)


def blocks(p: Any, q: Any, c: Any, d: Any) -> bool:
    """Whether the constraint cd hides q from the vertex p (exact, coordinates floats or
    Fractions): it crosses the segment pq, or one of its ends other than p lies on it. Passing
    through a constraint's end counts as blocked, so a violation found is a real one."""
    o1, o2 = exact_orient(c, d, p), exact_orient(c, d, q)
    o3, o4 = exact_orient(p, q, c), exact_orient(p, q, d)
    if o1 * o2 < 0 and o3 * o4 < 0:
        return True
    pq = [tuple(map(rational, p)), tuple(map(rational, q))]
    for end, o in ((c, o3), (d, o4)):
        e = tuple(map(rational, end))
        if (
            o == 0
            and e != pq[0]
            and all(min(u, v) <= w <= max(u, v) for u, v, w in zip(pq[0], pq[1], e))
        ):
            return True
    return False


def has_proper_crossing(points: np.ndarray, segments: np.ndarray) -> bool:
    """Whether two segments cross at a point interior to both that is no input point (exact):
    only then must a crossing point be computed."""
    segments = np.asarray(segments).reshape(-1, 2)
    s, t = np.triu_indices(len(segments), k=1)
    a, b = points[segments[s, 0]], points[segments[s, 1]]
    c, d = points[segments[t, 0]], points[segments[t, 1]]
    o1, o2 = pdl.orient2d(a, b, c), pdl.orient2d(a, b, d)
    o3, o4 = pdl.orient2d(c, d, a), pdl.orient2d(c, d, b)
    return bool(np.any((o1 * o2 < 0) & (o3 * o4 < 0))) if len(s) else False


def exact_interior_samples(a: Any, b: Any, c: Any) -> list[tuple[Fraction, Fraction]]:
    """Rational points strictly inside the triangle abc: its centroid and one near each corner."""
    corners = [tuple(map(rational, v)) for v in (a, b, c)]
    samples = []
    for w in ((1, 1, 1), (4, 1, 1), (1, 4, 1), (1, 1, 4)):
        total = sum(w)
        samples.append(
            tuple(
                sum(Fraction(wi, total) * v[axis] for wi, v in zip(w, corners)) for axis in (0, 1)
            )
        )
    return samples


# -- arrays ----------------------------------------------------------------------------------------


def opposite_edges(cdt: pdl.ConstrainedDelaunay) -> np.ndarray:
    """(m, 3, 2): the ends of the edge opposite each corner, as in is_constrained."""
    s = cdt.simplices
    return np.stack([np.stack([s[:, (i + 1) % 3], s[:, (i + 2) % 3]], axis=1) for i in range(3)], 1)


def all_edges(cdt: pdl.ConstrainedDelaunay) -> np.ndarray:
    """Every edge of every domain triangle, (3 m, 2), once per triangle side."""
    return opposite_edges(cdt).reshape(-1, 2)


def edge_lengths(cdt: pdl.ConstrainedDelaunay) -> np.ndarray:
    e = all_edges(cdt)
    d = cdt.points[e[:, 0]] - cdt.points[e[:, 1]]
    return np.hypot(d[:, 0], d[:, 1])


def vertex_rows(cdt: pdl.ConstrainedDelaunay) -> np.ndarray:
    """The points that are vertices of the triangulation: kept input points, then every added
    point."""
    n = len(cdt.vertex_of_point)
    kept = np.flatnonzero(cdt.vertex_of_point == np.arange(n))
    return np.concatenate([kept, np.arange(n, cdt.npoints)]).astype(np.int64)


def pieces(cdt: pdl.ConstrainedDelaunay) -> dict[tuple[int, int], int]:
    """Constraint pieces and their sources, in no particular row order."""
    return dict(zip(map(tuple, cdt.constraint_edges.tolist()), cdt.constraint_source.tolist()))


# -- checks ----------------------------------------------------------------------------------------


def assert_arrays(cdt: pdl.ConstrainedDelaunay, points: np.ndarray) -> None:
    """Types, shapes and read-only flags; input points first and unchanged; duplicates."""
    m, c, n = cdt.nsimplex, len(cdt.constraint_edges), len(points)
    expected = {
        "points": (np.float64, (cdt.npoints, 2)),
        "simplices": (np.int32, (m, 3)),
        "neighbors": (np.int32, (m, 3)),
        "is_constrained": (np.bool_, (m, 3)),
        "constraint_edges": (np.int32, (c, 2)),
        "constraint_source": (np.int32, (c,)),
        "region": (np.int32, (m,)),
        "vertex_of_point": (np.int32, (n,)),
        "points_outside_domain": (np.int32, (len(cdt.points_outside_domain),)),
    }
    for name, (dtype, shape) in expected.items():
        a = getattr(cdt, name)
        assert a.dtype == dtype and a.shape == shape, f"{name}: {a.dtype} {a.shape}"
        assert not a.flags.writeable, f"{name} is writeable"
    np.testing.assert_array_equal(cdt.points[:n], points)
    np.testing.assert_array_equal(cdt.vertex_of_point, lowest_equal_index(points))
    assert np.all((cdt.simplices >= 0) & (cdt.simplices < cdt.npoints))
    # Triangles use kept input points only; every added point is a vertex of a triangle or of
    # a constraint.
    used = np.unique(cdt.simplices)
    used_input = used[used < n]
    np.testing.assert_array_equal(cdt.vertex_of_point[used_input], used_input)
    ce = cdt.constraint_edges
    added = np.arange(n, cdt.npoints)
    assert np.all(np.isin(added, np.concatenate([used, ce.ravel()]))), "an added point is unused"
    assert np.all(ce[:, 0] < ce[:, 1]), "constraint_edges not lower index first"
    assert len(edge_set(ce)) == c, "a constraint edge is listed twice"
    kept = np.flatnonzero(cdt.vertex_of_point == np.arange(n))
    outside = np.setdiff1d(kept, used)
    np.testing.assert_array_equal(cdt.points_outside_domain, outside)


def assert_constraint_flags(cdt: pdl.ConstrainedDelaunay) -> None:
    """is_constrained agrees with constraint_edges for the edges of domain triangles, and with
    itself across neighbours."""
    edges = all_edges(cdt)
    flags = cdt.is_constrained.reshape(-1)
    constraint = edge_set(cdt.constraint_edges)
    in_domain = edge_set(edges)
    assert edge_set(edges[flags]) == constraint & in_domain
    assert not (edge_set(edges[~flags]) & constraint), "a constraint edge is not flagged"
    j, i, k, i2 = interior_edge_pairs(cdt)
    np.testing.assert_array_equal(cdt.is_constrained[j, i], cdt.is_constrained[k, i2])


def assert_boundary_constrained(cdt: pdl.ConstrainedDelaunay) -> None:
    """Every edge on the domain's boundary (no neighbour) is a constraint: for domains that
    segments enclose ("enclosed", "nesting", holes)."""
    assert np.all(cdt.is_constrained[cdt.neighbors == -1]), "an open edge on the boundary"


def assert_locally_constrained_delaunay(cdt: pdl.ConstrainedDelaunay) -> None:
    """For every interior edge of the domain that is not a constraint, the neighbour's opposite
    vertex is not strictly inside the triangle's circumcircle (exact)."""
    j, i, k, i2 = interior_edge_pairs(cdt)
    free = ~cdt.is_constrained[j, i]
    j, k, i2 = j[free], k[free], i2[free]
    p, s = cdt.points, cdt.simplices
    inc = pdl.incircle(p[s[j, 0]], p[s[j, 1]], p[s[j, 2]], p[s[k, i2]])
    bad = np.flatnonzero(inc > 0)
    assert len(bad) == 0, f"triangle {j[bad[0]]} not constrained-Delaunay across a free edge"


def is_unique_cdt(cdt: pdl.ConstrainedDelaunay) -> bool:
    """No free interior edge is cocircular with its triangles: the CDT is unique."""
    j, i, k, i2 = interior_edge_pairs(cdt)
    free = ~cdt.is_constrained[j, i]
    j, k, i2 = j[free], k[free], i2[free]
    p, s = cdt.points, cdt.simplices
    return bool(np.all(pdl.incircle(p[s[j, 0]], p[s[j, 1]], p[s[j, 2]], p[s[k, i2]]) < 0))


def assert_constrained_delaunay_brute(cdt: pdl.ConstrainedDelaunay) -> None:
    """Brute force: no vertex visible from inside a domain triangle lies strictly inside its
    circumcircle. Visibility is decided exactly from rational points inside the triangle, with
    every constraint edge as a wall."""
    p, s, v = cdt.points, cdt.simplices, vertex_rows(cdt)
    tj, vk = np.divmod(np.arange(len(s) * len(v)), len(v))
    q = v[vk]
    inside = pdl.incircle(p[s[tj, 0]], p[s[tj, 1]], p[s[tj, 2]], p[q]) > 0
    walls = [(p[a], p[b]) for a, b in cdt.constraint_edges]
    for t, w in zip(tj[inside], q[inside]):
        for sample in exact_interior_samples(*p[s[t]]):
            if not any(blocks(p[w], sample, c, d) for c, d in walls):
                raise AssertionError(
                    f"vertex {w} is visible from triangle {t} and inside its circle"
                )


def assert_conforming_delaunay(cdt: pdl.ConstrainedDelaunay) -> None:
    """No vertex at all lies strictly inside a domain triangle's circumcircle (exact)."""
    assert_globally_delaunay(
        SimpleNamespace(points=cdt.points, simplices=cdt.simplices, vertices=vertex_rows(cdt))
    )


def assert_conforming_gabriel(cdt: pdl.ConstrainedDelaunay) -> None:
    """No vertex lies strictly inside the diametral circle of a constraint edge (exact:
    (p - a) . (p - b) < 0 means strictly inside)."""
    pts = [tuple(map(rational, q)) for q in cdt.points[vertex_rows(cdt)]]
    for a, b in cdt.constraint_edges:
        (ax, ay), (bx, by) = (tuple(map(rational, cdt.points[e])) for e in (a, b))
        for x, y in pts:
            assert (x - ax) * (x - bx) + (y - ay) * (y - by) >= 0, f"edge {a}-{b} encroached"


def segment_chain(cdt: pdl.ConstrainedDelaunay, segment: np.ndarray) -> list[int]:
    """Rows of constraint_edges that chain the input segment from one end to the other, walked
    from the first end: each step goes to a new vertex within NEAR of the segment (in units of
    its length), strictly nearer the other end where there is one; the nearest to the
    segment's line where there is a choice (two crossings a hair apart), then the nearest
    along it. Decided exactly."""
    p = cdt.points
    start, end = (int(cdt.vertex_of_point[e]) for e in segment)
    adjacent: dict[int, list[tuple[int, int]]] = defaultdict(list)
    for row, (u, w) in enumerate(cdt.constraint_edges.tolist()):
        adjacent[u].append((w, row))
        adjacent[w].append((u, row))
    (ax, ay), (bx, by) = (tuple(map(rational, p[v])) for v in (start, end))
    dx, dy = bx - ax, by - ay
    length2 = dx * dx + dy * dy

    def place(w: int) -> tuple[Fraction, Fraction]:
        """(squared distance from the line, distance along it), both in units of |ab|."""
        x, y = (rational(c) - o for c, o in zip(p[w], (ax, ay)))
        cross = dx * y - dy * x
        return cross * cross / (length2 * length2), (dx * x + dy * y) / length2

    def steps(v: int, t: Fraction, seen: set[int]) -> list[tuple[Fraction, int, int]]:
        """(distance along, vertex, row) of the steps from v, the preferred one last."""
        near = [(*place(w), w, row) for w, row in adjacent[v] if w not in seen]
        near = [step for step in near if step[0] <= NEAR**2 and step[1] <= 1 + NEAR]
        # Forward if possible; else a step aside within NEAR (a crossing routed through a
        # vertex a hair off the segment, level with the current one).
        forward = [step for step in near if step[1] > t]
        ranked = sorted(forward or [step for step in near if step[1] >= t - NEAR])
        return [(max(along, Fraction(0)), w, row) for _, along, w, row in reversed(ranked)]

    # Depth first, backtracking: a vertex a hair off the segment can be a dead end where a
    # crossing's vertex beside it is not.
    chain: list[int] = []
    path, seen = [start], {start}
    pending = [steps(start, Fraction(0), seen)]
    while path[-1] != end:
        if not pending[-1]:
            assert len(path) > 1, (
                f"segment {segment.tolist()}: no chain of constraints joins its ends"
            )
            seen.discard(path.pop())
            pending.pop()
            chain.pop()
            continue
        along, w, row = pending[-1].pop()
        path.append(w)
        seen.add(w)
        chain.append(row)
        pending.append(steps(w, along, seen))
    return chain


def assert_segments_are_chains(cdt: pdl.ConstrainedDelaunay, points, segments) -> None:
    """Every input segment is a chain of constraint edges through the points on it (input
    points exactly on the segment are on the chain); constraint_source is the lowest segment
    each piece lies on, or NO_INDEX for the hull edges a refined hull domain constrains, which
    lie on no segment and on the domain's boundary."""
    segments = np.asarray(segments, dtype=np.int64).reshape(-1, 2)
    n = len(points)
    lowest = np.full(len(cdt.constraint_edges), len(segments))
    kept = np.flatnonzero(cdt.vertex_of_point == np.arange(n))
    for s, seg in enumerate(segments):
        chain = segment_chain(cdt, seg)
        lowest[chain] = np.minimum(lowest[chain], s)
        through = set(cdt.constraint_edges[chain].ravel().tolist())
        if max(through) < n:
            # A chain of input points only is straight: it passes every input point on the
            # segment. (Through a computed crossing it is bent by rounding, and may pass a
            # point on the segment on the wrong side.)
            a, b = (cdt.points[cdt.vertex_of_point[e]] for e in seg)
            on = set(kept[on_segment(a, b, cdt.points[kept])].tolist())
            assert on <= through, f"segment {s} skips input points {sorted(on - through)} on it"
    lowest[lowest == len(segments)] = pdl.NO_INDEX
    np.testing.assert_array_equal(cdt.constraint_source, lowest, err_msg="constraint_source")
    hull = cdt.constraint_edges[lowest == pdl.NO_INDEX]
    open_edges = opposite_edges(cdt)[cdt.neighbors == -1]
    assert edge_set(hull) <= edge_set(open_edges), "a constraint edge lies on no input segment"


def assert_regions(cdt: pdl.ConstrainedDelaunay) -> None:
    """region labels the connected components across free (unconstrained) edges, numbered by
    first appearance in row order."""
    m = cdt.nsimplex
    j, i, k, _ = interior_edge_pairs(cdt)
    free = ~cdt.is_constrained[j, i]
    graph = coo_matrix((np.ones(free.sum()), (j[free], k[free])), shape=(m, m))
    count, labels = connected_components(graph, directed=False) if m else (0, np.empty(0))
    assert len(np.unique(cdt.region)) == count
    assert len(set(zip(labels.tolist(), cdt.region.tolist()))) == count
    _, first = np.unique(cdt.region, return_index=True)
    assert np.all(np.diff(first) > 0), "regions not numbered in row order"


def assert_valid_cdt(
    cdt: pdl.ConstrainedDelaunay, points, segments=None, *, enclosed: bool = False
) -> None:
    """All of the above that holds for any ConstrainedDelaunay (and refined meshes):
    ``enclosed`` for domains whose boundary segments must close (not "hull")."""
    points = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    assert_arrays(cdt, points)
    if cdt.nsimplex:
        assert_ccw_and_neighbors(cdt)
    assert_constraint_flags(cdt)
    assert_locally_constrained_delaunay(cdt)
    if segments is not None and len(segments):
        assert_segments_are_chains(cdt, points, segments)
    assert_regions(cdt)
    if enclosed:
        assert_boundary_constrained(cdt)


def region_areas(cdt: pdl.ConstrainedDelaunay) -> np.ndarray:
    """Total area of each region, sorted."""
    return np.sort(np.bincount(cdt.region, weights=cdt.areas))


# -- comparing meshes ------------------------------------------------------------------------------

CDT_ARRAYS = (
    "points",
    "simplices",
    "neighbors",
    "is_constrained",
    "constraint_edges",
    "constraint_source",
    "region",
    "vertex_of_point",
    "points_outside_domain",
    "areas",
)


def assert_same_arrays(a: Any, b: Any, names: tuple[str, ...]) -> None:
    for name in names:
        x, y = np.asarray(getattr(a, name)), np.asarray(getattr(b, name))
        assert x.dtype == y.dtype and x.shape == y.shape, name
        np.testing.assert_array_equal(x, y, err_msg=name)


def assert_same_cdt(a: pdl.ConstrainedDelaunay, b: pdl.ConstrainedDelaunay) -> None:
    assert_same_arrays(a, b, CDT_ARRAYS)
    assert a.refinement_complete == b.refinement_complete
