"""Crossing constraints are snap rounded: the arrangement is exact before it is triangulated.

Each input point and each proper crossing rounded to the nearest doubles is a hot pixel, whose
cell is the box of the points that round to it. Checked exactly (Fractions), on random soups,
integer grids and near-parallel segments: every chain vertex's cell meets the chain's segment
(each piece lies on its segment to within a cell), every input point exactly on a segment is a
vertex of its chain, every crossing that is a double is a vertex of both chains, every added
point is a rounded crossing, and no two constraint pieces cross.
"""

from __future__ import annotations

import math
from fractions import Fraction
from itertools import combinations

import numpy as np
from hypothesis import Phase, assume, given, settings
from hypothesis import strategies as st

import pydelaunay as pdl
from cdt_helpers import assert_valid_cdt, expected_dimension, segment_chain, segment_soups
from conftest import exact_orient, rational

Pt = tuple[Fraction, Fraction]


def cell(h: np.ndarray) -> tuple[Fraction, Fraction, Fraction, Fraction]:
    """(x lo, x hi, y lo, y hi): the closed box of the points that round to the double point h."""
    x, y = float(h[0]), float(h[1])
    return (
        (rational(math.nextafter(x, -math.inf)) + rational(x)) / 2,
        (rational(x) + rational(math.nextafter(x, math.inf))) / 2,
        (rational(math.nextafter(y, -math.inf)) + rational(y)) / 2,
        (rational(y) + rational(math.nextafter(y, math.inf))) / 2,
    )


def meets_cell(a: np.ndarray, b: np.ndarray, h: np.ndarray) -> bool:
    """Whether the closed segment ab meets the cell of h (exact): the boxes overlap and the
    cell's corners are not all strictly on one side of the line ab."""
    x0, x1, y0, y1 = cell(h)
    ax, ay, bx, by = (rational(v) for v in (*a, *b))
    if max(ax, bx) < x0 or min(ax, bx) > x1 or max(ay, by) < y0 or min(ay, by) > y1:
        return False
    sides = {exact_orient(a, b, (x, y)) for x in (x0, x1) for y in (y0, y1)}
    return sides != {1} and sides != {-1}


def crossing(a, b, c, d) -> Pt | None:
    """The exact point where ab and cd cross properly (interiors, at one point), else None."""
    if exact_orient(a, b, c) * exact_orient(a, b, d) >= 0:
        return None
    if exact_orient(c, d, a) * exact_orient(c, d, b) >= 0:
        return None
    ax, ay, bx, by, cx, cy, dx, dy = (rational(v) for v in (*a, *b, *c, *d))
    t = ((cx - ax) * (dy - cy) - (cy - ay) * (dx - cx)) / (
        (bx - ax) * (dy - cy) - (by - ay) * (dx - cx)
    )
    return ax + t * (bx - ax), ay + t * (by - ay)


def nearest(q: Fraction) -> float:
    """The double nearest to q, ties to even (Fraction's float() rounds correctly)."""
    return float(q)


def assert_snap_rounded(points: np.ndarray, segments: np.ndarray) -> pdl.ConstrainedDelaunay:
    cdt = pdl.ConstrainedDelaunay(points, segments)
    # Everything but the chain walk of cdt_helpers, whose tolerance (NEAR) cannot tell apart
    # near-parallel chains that share pieces a few ulps apart: the chains are checked exactly
    # below, and each piece's source is a segment whose cells it joins.
    assert_valid_cdt(cdt, points)
    p = cdt.points
    for (u, v), s in zip(cdt.constraint_edges.tolist(), cdt.constraint_source.tolist()):
        a, b = points[segments[s, 0]], points[segments[s, 1]]
        assert meets_cell(a, b, p[u]) and meets_cell(a, b, p[v]), f"piece {u, v} is off segment {s}"
    n = len(points)
    crossings = {}
    for s, t in combinations(range(len(segments)), 2):
        x = crossing(*(points[e] for e in (*segments[s], *segments[t])))
        if x is not None:
            crossings[(s, t)] = x
    rounded = {(nearest(x), nearest(y)) for x, y in crossings.values()}
    # Every added point is a rounded crossing.
    for k in range(n, cdt.npoints):
        assert (float(p[k, 0]), float(p[k, 1])) in rounded, f"added point {k} {p[k]} is no crossing"
    kept = np.flatnonzero(cdt.vertex_of_point == np.arange(n))
    chains = []
    for s, seg in enumerate(segments):
        a, b = points[seg[0]], points[seg[1]]
        rows = segment_chain(cdt, seg)
        through = set(cdt.constraint_edges[rows].ravel().tolist())
        chains.append(through)
        # Each piece within a cell of its segment.
        for v in through:
            assert meets_cell(a, b, p[v]), f"segment {s}: vertex {v} {p[v]} is off it"
        # Input points exactly on the segment are on its chain.
        for i in kept:
            if exact_orient(a, b, points[i]) == 0 and all(
                min(a[k], b[k]) <= points[i][k] <= max(a[k], b[k]) for k in range(2)
            ):
                assert i in through, f"segment {s} skips input point {i} on it"
    # A crossing that is a double is a vertex of both chains.
    where = {(float(x), float(y)): v for v, (x, y) in enumerate(p.tolist())}
    for (s, t), (x, y) in crossings.items():
        if rational(float(x)) == x and rational(float(y)) == y:
            v = where[(float(x), float(y))]
            assert v in chains[s] and v in chains[t], f"exact crossing of {s} and {t} not on both"
    # No two pieces cross.
    edges = cdt.constraint_edges.tolist()
    for (u, v), (w, z) in combinations(edges, 2):
        if len({u, v, w, z}) == 4:
            assert crossing(p[u], p[v], p[w], p[z]) is None, f"pieces {u, v} and {w, z} cross"
    return cdt


@st.composite
def near_parallel_soups(draw: st.DrawFn) -> tuple[np.ndarray, np.ndarray]:
    """Segments across the unit square whose ends differ by a few ulps of a common line: their
    crossings are at shallow angles and round far from where they are."""
    k = draw(st.integers(2, 6))
    base = draw(st.floats(0.1, 0.9))
    slope = draw(st.floats(-0.5, 0.5))
    ends = []
    for _ in range(k):
        e1, e2 = draw(st.integers(-6, 6)), draw(st.integers(-6, 6))
        y0 = base + e1 * 2.0**-50
        y1 = base + slope + e2 * 2.0**-50
        ends += [[0.0, y0], [1.0, y1]]
    extra = draw(st.lists(st.tuples(st.floats(0, 1), st.floats(-0.5, 1.5)), min_size=1, max_size=3))
    points = np.array(ends + [list(e) for e in extra], dtype=np.float64)
    assume(expected_dimension(points) == 2)
    segments = np.arange(2 * k).reshape(-1, 2)
    if extra and draw(st.booleans()):  # one segment to a free point, across the others
        segments = np.vstack([segments, [[0, 2 * k]]])
    return points, segments


# No shrinking: a failure is worth reading as it was drawn.
@settings(max_examples=150, deadline=None, phases=[Phase.explicit, Phase.reuse, Phase.generate])
@given(st.one_of(segment_soups(grid=False), segment_soups(grid=True), near_parallel_soups()))
def test_crossing_soups_are_snap_rounded(soup) -> None:
    assert_snap_rounded(*soup)


def test_a_chain_stays_on_its_segment() -> None:
    """Three segments crossing near a horizontal one: each crossing rounds, and the horizontal
    chain goes through all its crossings, none off the segment."""
    points = np.array(
        [[8, 6], [4, 6], [5, 1], [7, 9], [9, 2], [3, 8], [6.2, 0], [6.9, 10]], dtype=np.float64
    )
    segments = np.array([[0, 1], [2, 3], [4, 5], [6, 7]])
    cdt = assert_snap_rounded(points, segments)
    chain = set(cdt.constraint_edges[segment_chain(cdt, segments[0])].ravel().tolist())
    assert len(chain) == 2 + 3  # its ends and its three crossings
    assert np.all(cdt.points[sorted(chain)][:, 1] == 6.0)


def test_an_input_point_on_a_segment_joins_its_chain_next_to_crossings() -> None:
    """(0, 0)-(3, 3) passes exactly through the input point (1, 1) and crosses two segments near
    it: the point is a vertex of the chain, between the crossings' vertices."""
    points = np.array(
        [[0, 0], [3, 3], [1, 1], [0.9, 1.2], [1.3, 0.7], [1.1, 0.8], [0.6, 1.5]], dtype=np.float64
    )
    segments = np.array([[0, 1], [3, 4], [5, 6]])
    cdt = assert_snap_rounded(points, segments)
    assert 2 in set(cdt.constraint_edges[segment_chain(cdt, segments[0])].ravel().tolist())


def test_many_crossings_at_one_rounded_point_share_it() -> None:
    """Segments through (1/3, 1/3), which is no double: all their crossings round to the same
    or neighbouring doubles, and the chains meet only at shared vertices."""
    third = 1 / 3
    k = 6
    angles = np.linspace(0, np.pi, k, endpoint=False) + 0.1
    ends = np.concatenate(
        [
            third + np.stack([np.cos(angles), np.sin(angles)], 1),
            third - np.stack([np.cos(angles), np.sin(angles)], 1),
        ]
    )
    segments = np.stack([np.arange(k), np.arange(k) + k], axis=1)
    cdt = assert_snap_rounded(ends, segments)
    assert cdt.npoints <= 2 * k + k * (k - 1) // 2


def test_segments_among_the_subnormal_doubles_are_snap_rounded() -> None:
    # The fuzz harness's find: the crossing grid's cells were 0 wide (halved subnormals round
    # to 0), and listing each segment's cells ran out of memory.
    from cdt_helpers import run_isolated

    done = run_isolated(
        """
        import resource
        resource.setrlimit(resource.RLIMIT_AS, (2 << 30, 2 << 30))
        t = 5e-324
        ring = [[t, t], [0, t], [t, t], [0, 0], [0, t], [t, 0]]
        segments = [[k, (k + 1) % 6] for k in range(6)]
        cdt = pdl.ConstrainedDelaunay(ring, segments, domain="nesting")
        print(cdt.npoints, len(cdt.constraint_edges))
        try:
            pdl.Voronoi([[0, 0], [1, 0], [0, 1]]).cells(ring)
        except pdl.IntersectingConstraintsError as exc:
            print("refused:", exc)
        """,
        timeout=60,
    )
    assert done.returncode == 0, done.stderr[-2000:]
    assert done.stdout.split("\n")[0] == "6 5"
    assert "refused: clip must not intersect itself" in done.stdout
