"""Markers, attributes, regions, provenance, boundary facets, quality and second-order meshes
(pydelaunay.mesh_data), checked by their definitions and against Triangle."""

from __future__ import annotations

import copy
import pickle
import warnings

import numpy as np
import pytest
import triangle
from hypothesis import given, settings
from hypothesis import strategies as st
from matplotlib.tri import Triangulation
from scipy.interpolate import LinearNDInterpolator

import pydelaunay as pdl
from cdt_helpers import pslg, regular_polygon, segment_soups, square, star_polygons
from pydelaunay import NO_INDEX, PointKind

# An L-shaped plate with a square hole, markers 1..6 on its outer sides and 7 on the hole.
L_OUTER = np.array([[0, 0], [2, 0], [2, 1], [1, 1], [1, 2], [0, 2]], dtype=float)
L_HOLE = square(0.3, 0.6)


def l_plate() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    points, segments = pslg([L_OUTER, L_HOLE])
    markers = np.array([1, 2, 3, 4, 5, 6, 7, 7, 7, 7], dtype=np.int32)
    return points, segments, markers


def l_mesh(**refine: float) -> pdl.ConstrainedDelaunay:
    points, segments, markers = l_plate()
    cdt = pdl.ConstrainedDelaunay(
        points,
        segments,
        holes=[[0.45, 0.45]],
        segment_markers=markers,
        point_attributes=points[:, 0] + 2 * points[:, 1],
    )
    return cdt.refine(**refine) if refine else cdt


def on_which_segment(points: np.ndarray, segments: np.ndarray, p: np.ndarray) -> np.ndarray:
    """For each p, the lowest input segment within 1e-12 (relative) of it, or -1."""
    a, b = points[segments[:, 0]], points[segments[:, 1]]
    d = b - a
    t = np.einsum("qsk,sk->qs", p[:, None, :] - a[None], d) / np.einsum("sk,sk->s", d, d)
    closest = a[None] + np.clip(t, 0, 1)[..., None] * d[None]
    dist = np.linalg.norm(p[:, None, :] - closest, axis=2)
    near = dist <= 1e-12 * np.linalg.norm(d, axis=1)[None]
    return np.where(near.any(axis=1), near.argmax(axis=1), -1)


def edge_marker_map(edges: np.ndarray, markers: np.ndarray) -> dict[tuple[int, int], int]:
    """{(lower, higher): marker} of undirected edges."""
    return dict(zip(map(tuple, np.sort(edges, axis=1).tolist()), np.ravel(markers).tolist()))


# -- markers ------------------------------------------------------------------------------------


def test_markers_agree_with_triangle_on_a_plate_with_a_hole() -> None:
    points, segments, markers = l_plate()
    cdt = pdl.ConstrainedDelaunay(points, segments, holes=[[0.45, 0.45]], segment_markers=markers)
    ref = triangle.triangulate(
        dict(vertices=points, segments=segments, segment_markers=markers, holes=[[0.45, 0.45]]),
        "pe",
    )
    # No Steiner points: the same points in the same rows.
    np.testing.assert_array_equal(ref["vertices"], cdt.points)
    np.testing.assert_array_equal(ref["vertex_markers"].ravel(), cdt.point_markers)
    assert edge_marker_map(cdt.edges, cdt.edge_markers) == edge_marker_map(
        ref["edges"], ref["edge_markers"]
    )
    # Triangle's output segments are our boundary edges, with the same markers.
    facets = cdt.boundary_edges
    assert edge_marker_map(facets.edges, facets.markers) == edge_marker_map(
        ref["segments"], ref["segment_markers"]
    )


def test_refined_markers_agree_with_triangle_segment_by_segment() -> None:
    """After refinement the Steiner points differ; what must agree is the rule: every point and
    edge on input segment s carries its marker, boundary-only edges 1, inside 0."""
    points, segments, markers = l_plate()
    mesh = l_mesh(min_angle=20, max_area=0.01)
    ref = triangle.triangulate(
        dict(vertices=points, segments=segments, segment_markers=markers, holes=[[0.45, 0.45]]),
        "pq20a0.01e",
    )
    for pts, edges, edge_markers, point_markers in (
        (mesh.points, mesh.edges, mesh.edge_markers, mesh.point_markers),
        (ref["vertices"], ref["edges"], ref["edge_markers"].ravel(), ref["vertex_markers"].ravel()),
    ):
        seg = on_which_segment(points, segments, 0.5 * (pts[edges[:, 0]] + pts[edges[:, 1]]))
        expected = np.where(seg >= 0, markers[seg], 0)
        np.testing.assert_array_equal(edge_markers, expected)
        # Points on one segment (not corners, where two meet) carry its marker.
        seg = on_which_segment(points, segments, pts)
        single = (seg >= 0) & (np.arange(len(pts)) >= len(points))
        np.testing.assert_array_equal(point_markers[single], markers[seg[single]])
        assert (point_markers[seg < 0] == 0).all()
    # The boundary edges are Triangle's output segments up to where the Steiner points went:
    # the same total length on each input segment, and the same markers.
    facets = mesh.boundary_edges
    for pts, edges, edge_markers in (
        (mesh.points, facets.edges, facets.markers),
        (ref["vertices"], ref["segments"], ref["segment_markers"].ravel()),
    ):
        seg = on_which_segment(points, segments, 0.5 * (pts[edges[:, 0]] + pts[edges[:, 1]]))
        assert (seg >= 0).all()
        np.testing.assert_array_equal(edge_markers, markers[seg])
        length = np.linalg.norm(pts[edges[:, 0]] - pts[edges[:, 1]], axis=1)
        np.testing.assert_allclose(
            np.bincount(seg, weights=length, minlength=len(segments)),
            np.linalg.norm(points[segments[:, 0]] - points[segments[:, 1]], axis=1),
            rtol=1e-12,
        )


def test_a_hull_domain_marks_its_boundary_one_as_triangle_does() -> None:
    rng = np.random.default_rng(3)
    points = rng.random((40, 2))
    cdt = pdl.ConstrainedDelaunay(points)
    ref = triangle.triangulate(dict(vertices=points), "e")
    np.testing.assert_array_equal(ref["vertex_markers"].ravel(), cdt.point_markers)
    assert edge_marker_map(cdt.edges, cdt.edge_markers) == edge_marker_map(
        ref["edges"], ref["edge_markers"]
    )


def test_an_input_points_own_marker_wins_and_corners_take_the_lowest_segments() -> None:
    points = square(0, 1)
    segments = [[0, 1], [1, 2], [2, 3], [3, 0]]
    cdt = pdl.ConstrainedDelaunay(
        points, segments, vertex_markers=[9, 0, 0, 0], segment_markers=[2, 5, 3, 4]
    )
    # Corner 0 keeps 9; 1 is on segments 0 and 1 (markers 2, 5); 2 on 1 and 2; 3 on 2 and 3.
    assert cdt.point_markers.tolist() == [9, 2, 5, 3]


def test_the_constraint_source_trap_is_gone() -> None:
    """Refining a hull domain constrains its hull edges: they lie on no input segment. Indexing
    the segment markers with constraint_source used to read the last marker there (-1)."""
    rng = np.random.default_rng(0)
    points = np.concatenate([square(0, 1), rng.random((20, 2)) * 0.5 + 0.25])
    segment_markers = np.array([5, 6])
    mesh = pdl.ConstrainedDelaunay(
        points, [[4, 5], [6, 7]], segment_markers=segment_markers
    ).refine(max_area=0.01)
    hull = mesh.constraint_source == NO_INDEX
    assert hull.any()
    with pytest.raises(IndexError):
        segment_markers[mesh.constraint_source]
    # What to use instead: edge markers give the hull edges Triangle's 1.
    at = {tuple(e): m for e, m in zip(mesh.edges.tolist(), mesh.edge_markers.tolist())}
    assert {at[tuple(e)] for e in mesh.constraint_edges[hull].tolist()} == {1}
    inner = ~hull
    assert [at[tuple(e)] for e in mesh.constraint_edges[inner].tolist()] == segment_markers[
        mesh.constraint_source[inner]
    ].tolist()
    assert (mesh.point_segment[mesh.point_kind == PointKind.HULL] == NO_INDEX).all()


def test_ring_markers_of_a_polygon() -> None:
    shapely = pytest.importorskip("shapely")
    polygon = shapely.Polygon(L_OUTER, [L_HOLE])
    by_default = pdl.triangulate_polygon(polygon).refine(max_area=0.02)
    given_ = pdl.triangulate_polygon(polygon, ring_markers=[10, 20]).refine(max_area=0.02)
    for mesh, (outer, hole) in ((by_default, (1, 2)), (given_, (10, 20))):
        facets = mesh.boundary_edges
        mid = 0.5 * (mesh.points[facets.edges[:, 0]] + mesh.points[facets.edges[:, 1]])
        in_hole = (mid >= 0.3 - 1e-12).all(axis=1) & (mid <= 0.6 + 1e-12).all(axis=1)
        assert set(facets.markers[in_hole].tolist()) == {hole}
        assert set(facets.markers[~in_hole].tolist()) == {outer}
    with pytest.raises(ValueError, match=r"ring_markers must have shape \(2,\)"):
        pdl.triangulate_polygon(polygon, ring_markers=[1, 2, 3])


# -- provenance and attributes ------------------------------------------------------------------


def test_a_crossing_is_reported_with_its_lowest_segment_and_parameter() -> None:
    points = [[0, 0], [4, 0], [4, 4], [0, 4]]
    cdt = pdl.ConstrainedDelaunay(points, [[0, 2], [1, 3]], point_attributes=[0, 1, 2, 3])
    assert cdt.point_kind.tolist() == [PointKind.INPUT] * 4 + [PointKind.CROSSING]
    assert cdt.point_segment[4] == 0 and cdt.point_parameter[4] == 0.5
    assert (cdt.point_segment[:4] == NO_INDEX).all() and np.isnan(cdt.point_parameter[:4]).all()
    # Along segment 0, halfway from attribute 0 to 2.
    assert cdt.point_attributes[4, 0] == 1.0


@settings(max_examples=20, deadline=None)
@given(star_polygons())
def test_added_points_on_segments_lie_on_them_and_carry_their_marker(polygon) -> None:
    outer, hole = polygon
    points, segments = pslg([outer, hole])
    markers = np.arange(10, 10 + len(segments))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # sharp star corners: refinement near them is best effort
        mesh = pdl.ConstrainedDelaunay(
            points, segments, holes=[[0.0, 0.0]], segment_markers=markers
        ).refine(max_area=0.05, max_points=20_000)
    on = np.flatnonzero(mesh.point_kind == PointKind.SEGMENT)
    seg = mesh.point_segment[on]
    a, b = points[segments[seg, 0]], points[segments[seg, 1]]
    t = mesh.point_parameter[on]
    assert ((t > 0) & (t < 1)).all()
    p = mesh.points[on]
    scale = np.linalg.norm(b - a, axis=1)
    assert (np.linalg.norm(a + t[:, None] * (b - a) - p, axis=1) <= 1e-12 * scale).all()
    # Where doubles can hold the point exactly (a midpoint of an axis-parallel segment), orient2d
    # says it is on the segment.
    exact = pdl.orient2d(a, b, p) == 0
    axis = (a[:, 0] == b[:, 0]) | (a[:, 1] == b[:, 1])
    assert exact[axis].all()
    np.testing.assert_array_equal(mesh.point_markers[on], markers[seg])
    assert (mesh.point_markers[mesh.point_kind == PointKind.INTERIOR] == 0).all()
    # Every constraint piece lies on the segment its source names.
    src = mesh.constraint_source
    mid = mesh.points[mesh.constraint_edges].mean(axis=1)
    np.testing.assert_array_equal(on_which_segment(points, segments, mid), src)


def test_added_points_interpolate_a_linear_field_exactly() -> None:
    rng = np.random.default_rng(1)
    points = np.concatenate([square(0, 1), rng.random((30, 2))])
    field = np.stack([3 * points[:, 0] - points[:, 1] + 2, points[:, 1]], axis=1)
    segments = [[0, 1], [1, 2], [2, 3], [3, 0], [4, 5]]
    mesh = pdl.ConstrainedDelaunay(points, segments, point_attributes=field).refine(max_area=0.002)
    assert mesh.npoints > 3 * len(points)
    p = mesh.points
    expected = np.stack([3 * p[:, 0] - p[:, 1] + 2, p[:, 1]], axis=1)
    np.testing.assert_allclose(mesh.point_attributes, expected, rtol=0, atol=1e-12)


def test_attributes_of_added_points_are_the_input_triangulations_interpolation() -> None:
    rng = np.random.default_rng(2)
    points = rng.random((60, 2))
    values = np.sin(5 * points[:, 0]) * np.cos(3 * points[:, 1])
    mesh = pdl.ConstrainedDelaunay(points, point_attributes=values).refine(max_area=0.003)
    # No segments, general position: the input triangulation is scipy's Delaunay.
    expected = LinearNDInterpolator(points, values)(mesh.points)
    inside = np.isfinite(expected)
    assert inside.mean() > 0.9
    np.testing.assert_allclose(mesh.point_attributes[inside, 0], expected[inside], atol=1e-12)
    np.testing.assert_array_equal(mesh.point_attributes[: len(points), 0], values)


def test_point_kinds_partition_the_points() -> None:
    mesh = l_mesh(min_angle=20, max_area=0.01)
    kind = mesh.point_kind
    assert (kind[: len(l_plate()[0])] == PointKind.INPUT).all()
    assert set(np.unique(kind).tolist()) == {PointKind.INPUT, PointKind.SEGMENT, PointKind.INTERIOR}
    free = kind == PointKind.INTERIOR
    # An interior point is on no constraint piece.
    assert not np.isin(np.flatnonzero(free), mesh.constraint_edges).any()


# -- boundary facets -------------------------------------------------------------------------------


def test_boundary_edges_are_the_domain_boundary_and_the_constraint_pieces() -> None:
    points, segments, markers = l_plate()
    extra = np.array([[1.5, 0.2], [1.5, 0.8], [0.2, 1.5], [0.8, 1.5]])
    inner = np.array([[10, 11], [12, 13]]) + 0
    all_points = np.concatenate([points, extra])
    all_segments = np.concatenate([segments, inner])
    mesh = pdl.ConstrainedDelaunay(
        all_points,
        all_segments,
        holes=[[0.45, 0.45]],
        segment_markers=np.concatenate([markers, [40, 41]]),
    ).refine(max_area=0.01)
    facets = mesh.boundary_edges
    simplices, neighbors = mesh.simplices, mesh.neighbors
    pieces = {tuple(e) for e in mesh.constraint_edges.tolist()}
    boundary = set()
    for t, i in zip(*np.nonzero(neighbors == -1)):
        boundary.add(tuple(sorted((simplices[t, (i + 1) % 3], simplices[t, (i + 2) % 3]))))
    assert {tuple(sorted(e)) for e in facets.edges.tolist()} == pieces | boundary
    # Each runs with its first triangle on the left.
    t0 = facets.triangles[:, 0]
    apex = simplices[t0, facets.sides[:, 0]]
    left = pdl.orient2d(
        mesh.points[facets.edges[:, 0]], mesh.points[facets.edges[:, 1]], mesh.points[apex]
    )
    assert (left > 0).all()
    assert len(facets) == len(pieces | boundary)
    for f in range(len(facets)):
        for col in (0, 1):
            t, side = facets.triangles[f, col], facets.sides[f, col]
            if t == NO_INDEX:
                assert col == 1 and facets.on_boundary[f]
                continue
            corners = set(simplices[t].tolist()) - {simplices[t, side]}
            assert corners == set(facets.edges[f].tolist())
    assert set(facets.markers[~facets.on_boundary].tolist()) == {40, 41}
    assert set(facets.source[~facets.on_boundary].tolist()) == {10, 11}
    assert facets.on_boundary.sum() == len(boundary)


# -- the core's one pass against a straightforward reference ------------------------------------


def reference_edges(mesh: pdl.ConstrainedDelaunay) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Every edge once, lower index first, in the order of the triangle side that owns it (the
    lower row's, or the only one's), from CGAL's own neighbours (face_arrays): the edges, their
    owners as (row, side), and each side's edge (side i is opposite corner i)."""
    simplices, neighbors = mesh.simplices, mesh._face_arrays().neighbors
    m = len(simplices)
    t, i = np.divmod(np.arange(3 * m), 3)
    other = neighbors.reshape(-1).astype(np.int64)
    owns = (other < 0) | (other > t)
    a, b = simplices[t, (i + 1) % 3], simplices[t, (i + 2) % 3]
    edges = np.stack([np.minimum(a, b), np.maximum(a, b)], axis=1)[owns]
    edge_of_side = np.full(3 * m, -1)
    edge_of_side[owns] = np.arange(owns.sum())
    across = np.flatnonzero(~owns)  # the side across, in the lower row, has the edge
    j = np.argmax(neighbors[other[across]] == t[across, None], axis=1)
    edge_of_side[across] = edge_of_side[3 * other[across] + j]
    return edges, np.stack([t[owns], i[owns]], axis=1), edge_of_side.reshape(m, 3)


def reference_mesh_data(mesh: pdl.ConstrainedDelaunay) -> dict[str, np.ndarray]:
    """Edge sources and markers, point markers, kinds and segments, boundary facets by their
    definitions (the module's docstring), in Python loops over the triangulation's own
    neighbours and constrained flags (CGAL's, from face_arrays) and the constraint pieces."""
    faces = mesh._face_arrays()
    simplices, neighbors = mesh.simplices, faces.neighbors
    constrained = faces.is_constrained.view(bool)
    marks = mesh._whole()._marks
    n0, n = len(marks.points), mesh.npoints
    piece_source = {
        tuple(e): int(s)
        for e, s in zip(mesh.constraint_edges.tolist(), mesh._raw_constraint_source().tolist())
    }
    at_point: list[set[int]] = [set() for _ in range(n)]
    for (a, b), s in piece_source.items():
        at_point[a].add(s)
        at_point[b].add(s)
    edge_source, edge_markers, boundary = [], [], np.zeros(n, dtype=bool)
    facets: dict[str, list] = {"ends": [], "triangles": [], "sides": [], "edge": []}
    for e, (t, i) in enumerate(reference_edges(mesh)[1].tolist()):
        a, b = int(simplices[t, (i + 1) % 3]), int(simplices[t, (i + 2) % 3])
        on_boundary = neighbors[t, i] < 0
        assert constrained[t, i] == ((min(a, b), max(a, b)) in piece_source)
        source = piece_source[min(a, b), max(a, b)] if constrained[t, i] else NO_INDEX
        edge_source.append(source)
        marker = int(marks.segment_markers[source]) if source >= 0 else 0
        edge_markers.append(1 if marker == 0 and on_boundary else marker)
        if on_boundary:
            boundary[[a, b]] = True
        if on_boundary or constrained[t, i]:
            other = int(neighbors[t, i])
            facets["edge"].append(e)
            facets["ends"].append([a, b])
            facets["triangles"].append([t, other if other >= 0 else NO_INDEX])
            side = list(neighbors[other]).index(t) if other >= 0 else NO_INDEX
            facets["sides"].append([i, side])
    point_markers, kinds, point_segment = [], [], []
    for v in range(n):
        marker = int(marks.vertex_markers[v]) if v < n0 else 0
        marked = sorted(s for s in at_point[v] if s >= 0 and marks.segment_markers[s] != 0)
        if marker == 0 and marked:
            marker = int(marks.segment_markers[marked[0]])
        point_markers.append(1 if marker == 0 and boundary[v] else marker)
        segments = sorted(s for s in at_point[v] if s >= 0)
        if v < n0:
            kind = PointKind.INPUT
        elif at_point[v] == {-1}:
            kind = PointKind.HULL
        elif len(segments) >= 2:
            kind = PointKind.CROSSING
        elif len(segments) == 1:  # on one segment (and maybe a hull piece)
            kind = PointKind.SEGMENT
        else:  # on no piece
            kind = PointKind.INTERIOR
        kinds.append(kind)
        on = kind in (PointKind.SEGMENT, PointKind.CROSSING)
        point_segment.append(segments[0] if on else NO_INDEX)
    return {
        "edge_source": np.array(edge_source, dtype=np.int32),
        "edge_markers": np.array(edge_markers, dtype=np.int32),
        "point_markers": np.array(point_markers, dtype=np.int32),
        "point_kind": np.array(kinds, dtype=np.int8),
        "point_segment": np.array(point_segment, dtype=np.int32),
        **{f"facet_{k}": np.array(v, dtype=np.int32) for k, v in facets.items()},
    }


def check_against_reference(mesh: pdl.ConstrainedDelaunay) -> None:
    ref = reference_mesh_data(mesh)
    data = pdl.mesh_data.core_data(mesh)
    # The edge table is the one CGAL's neighbours give, row for row.
    edges, owner, edge_of_side = reference_edges(mesh)
    np.testing.assert_array_equal(data.edges, edges)
    np.testing.assert_array_equal(mesh._edge_table().sides, edge_of_side)
    np.testing.assert_array_equal(data.edge_sides[:, 0], 3 * owner[:, 0] + owner[:, 1])
    np.testing.assert_array_equal(mesh.edges, edges)
    np.testing.assert_array_equal(data.edge_source, ref["edge_source"])
    np.testing.assert_array_equal(mesh.edge_markers, ref["edge_markers"])
    np.testing.assert_array_equal(mesh.point_markers, ref["point_markers"])
    np.testing.assert_array_equal(mesh.point_kind, ref["point_kind"])
    np.testing.assert_array_equal(mesh.point_segment, ref["point_segment"])
    facets = mesh.boundary_edges
    np.testing.assert_array_equal(data.facet_edge, ref["facet_edge"])
    np.testing.assert_array_equal(facets.edges, ref["facet_ends"].reshape(-1, 2))
    np.testing.assert_array_equal(facets.triangles, ref["facet_triangles"].reshape(-1, 2))
    np.testing.assert_array_equal(facets.sides, ref["facet_sides"].reshape(-1, 2))
    np.testing.assert_array_equal(facets.on_boundary, facets.triangles[:, 1] == NO_INDEX)
    np.testing.assert_array_equal(facets.markers, ref["edge_markers"][ref["facet_edge"]])
    source = ref["edge_source"][ref["facet_edge"]]
    np.testing.assert_array_equal(facets.source, np.where(source < 0, NO_INDEX, source))


def random_markers(data: st.DataObject, n: int) -> np.ndarray:
    return np.array(data.draw(st.lists(st.integers(-2, 3), min_size=n, max_size=n)), dtype=np.int32)


@settings(max_examples=60, deadline=None)
@given(segment_soups(grid=True), st.sampled_from(["hull", "enclosed", "nesting"]), st.data())
def test_the_core_pass_agrees_with_the_reference_on_crossing_segments(soup, domain, data) -> None:
    points, segments = soup
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # points outside an enclosed domain
        cdt = pdl.ConstrainedDelaunay(
            points,
            segments,
            domain=domain,
            vertex_markers=random_markers(data, len(points)),
            segment_markers=random_markers(data, len(segments)),
        )
    check_against_reference(cdt)


@settings(max_examples=30, deadline=None)
@given(segment_soups(grid=False), st.booleans(), st.data())
def test_the_core_pass_agrees_with_the_reference_on_refined_meshes(soup, gabriel, data) -> None:
    points, segments = soup
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # budgets and angles near the guarantee
        cdt = pdl.ConstrainedDelaunay(
            points,
            segments,
            conforming="gabriel" if gabriel else None,
            vertex_markers=random_markers(data, len(points)),
            segment_markers=random_markers(data, len(segments)),
        )
        check_against_reference(cdt)
        # A hull domain: refinement constrains hull edges it splits (HULL points).
        mesh = cdt.refine(min_angle=25, max_area=0.01, max_points=2_000)
    check_against_reference(mesh)


def test_the_core_pass_agrees_with_the_reference_where_refinement_splits_the_hull() -> None:
    points = np.random.default_rng(3).random((40, 2))
    cdt = pdl.ConstrainedDelaunay(points, [[0, 1], [2, 3]], vertex_markers=np.arange(40) % 4)
    mesh = cdt.refine(min_angle=25, max_area=0.002)
    assert (mesh.point_kind == PointKind.HULL).any()
    check_against_reference(mesh)


@settings(max_examples=10, deadline=None)
@given(star_polygons())
def test_the_core_pass_agrees_with_the_reference_on_a_refined_polygon_with_a_hole(polygon) -> None:
    outer, hole = polygon
    points, segments = pslg([outer, hole])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # sharp star corners: refinement near them is best effort
        cdt = pdl.ConstrainedDelaunay(
            points, segments, holes=[[0.0, 0.0]], segment_markers=np.arange(len(segments)) % 3
        )
        check_against_reference(cdt)
        check_against_reference(cdt.refine(max_area=0.05, max_points=5_000))


@pytest.mark.parametrize("spokes", [33, 400])
def test_the_core_pass_agrees_with_the_reference_at_a_vertex_of_many_triangles(spokes) -> None:
    """A hub: every triangle of a ring around one point has a side at it, more than the
    core pairs by scanning (32): those sides are sorted instead. The linked lists this replaced
    took time quadratic in the hub's degree."""
    t = np.linspace(0, 2 * np.pi, spokes, endpoint=False)
    points = np.vstack([[0.0, 0.0], np.column_stack([np.cos(t), np.sin(t)])])
    ring = np.arange(1, spokes + 1)
    segments = np.column_stack([ring, np.roll(ring, -1)])
    cdt = pdl.ConstrainedDelaunay(
        points, np.vstack([segments, [[0, 1]]]), segment_markers=np.arange(spokes + 1) % 3
    )
    assert cdt.nsimplex == spokes and np.all(np.sum(cdt.simplices == 0, axis=1) == 1)
    check_against_reference(cdt)


def test_the_core_pass_agrees_with_the_reference_on_a_batch_polygon() -> None:
    polygons = [L_OUTER, (L_OUTER, [L_HOLE]), regular_polygon(7)]
    batch = pdl.triangulate_many_polygons(polygons, max_area=0.02, ring_markers=[[3], [4, 9], [2]])
    for k in range(len(polygons)):
        check_against_reference(batch[k])


def core_args(mesh: pdl.ConstrainedDelaunay) -> list:
    """The arguments of ``_core.mesh_data`` for ``mesh``, as core_data gives them."""
    return [
        mesh.simplices,
        mesh.neighbors,
        mesh.npoints,
        mesh.constraint_edges,
        mesh._raw_constraint_source(),
        mesh._marks.vertex_markers,
        mesh._marks.segment_markers,
    ]


def test_the_core_pass_refuses_indices_out_of_range() -> None:
    mesh = l_mesh()
    data = pdl.mesh_data
    marks = mesh._marks
    args = core_args(mesh)
    out_of_range = np.full(mesh.simplices.shape, mesh.npoints, dtype=np.int32)
    with pytest.raises(ValueError, match="simplices: index out of range in row 0"):
        pdl._core.mesh_data(out_of_range, *args[1:])
    bad = mesh._raw_constraint_source().copy()
    bad[2] = len(marks.segment_markers)
    with pytest.raises(ValueError, match="constraint_source: index out of range in row 2"):
        pdl._core.mesh_data(*args[:4], bad, *args[5:])
    flipped = np.ascontiguousarray(mesh.constraint_edges[:, ::-1])
    with pytest.raises(ValueError, match="constraint_edges: not lower end first in row 0"):
        pdl._core.mesh_data(*args[:3], flipped, *args[4:])
    with pytest.raises(ValueError, match="input_points"):
        pdl._core.mesh_data(*args[:2], 1, *args[3:])
    assert len(data.core_data(mesh).edges) == len(mesh.edges)


def test_the_core_pass_refuses_neighbours_that_are_not_reciprocal() -> None:
    mesh = l_mesh()
    args = core_args(mesh)
    inner = np.argwhere(mesh.neighbors >= 0)[0]
    row, side = int(inner[0]), int(inner[1])
    one_way = mesh.neighbors.copy()
    one_way[row, side] = -1  # its neighbour still points back
    with pytest.raises(ValueError, match=r"neighbors: row \d+ is not the neighbour"):
        pdl._core.mesh_data(args[0], one_way, *args[2:])
    elsewhere = mesh.neighbors.copy()
    elsewhere[row, side] = row  # itself
    with pytest.raises(ValueError, match=r"neighbors: row \d+ is not the neighbour"):
        pdl._core.mesh_data(args[0], elsewhere, *args[2:])
    with pytest.raises(ValueError, match="neighbors: index out of range in row 0"):
        pdl._core.mesh_data(args[0], np.full_like(mesh.neighbors, mesh.nsimplex), *args[2:])
    with pytest.raises(ValueError, match="neighbors must have one row per triangle"):
        pdl._core.mesh_data(args[0], mesh.neighbors[:1].copy(), *args[2:])
    unsorted = np.ascontiguousarray(mesh.constraint_edges[::-1])
    with pytest.raises(ValueError, match="constraint_edges: not sorted by lower end"):
        pdl._core.mesh_data(*args[:3], unsorted, *args[4:])


# -- regions -------------------------------------------------------------------------------------


def two_rooms() -> tuple[np.ndarray, np.ndarray]:
    points = np.array([[0, 0], [2, 0], [2, 1], [0, 1], [1, 0], [1, 1]], dtype=float)
    segments = np.array([[0, 4], [4, 1], [1, 2], [2, 5], [5, 3], [3, 0], [4, 5]])
    return points, segments


def test_region_attributes_agree_with_triangle() -> None:
    points, segments = two_rooms()
    regions = [(0.5, 0.5, 3.0, 0.01), (1.5, 0.5, 8.0, 0.05)]
    mesh = pdl.ConstrainedDelaunay(points, segments, regions=regions).refine(min_angle=20)
    ref = triangle.triangulate(dict(vertices=points, segments=segments, regions=regions), "pq20aA")
    finder = Triangulation(ref["vertices"][:, 0], ref["vertices"][:, 1], ref["triangles"])
    centroids = mesh.points[mesh.simplices].mean(axis=1)
    theirs = ref["triangle_attributes"].ravel()[finder.get_trifinder()(*centroids.T)]
    np.testing.assert_array_equal(mesh.triangle_attributes, theirs)
    left = centroids[:, 0] < 1
    assert set(mesh.triangle_attributes[left].tolist()) == {3.0}


def test_unseeded_regions_get_zero_and_a_seed_in_a_hole_warns() -> None:
    points, segments = two_rooms()
    with pytest.warns(UserWarning, match=r"regions\[1\] at \(5\.0, 5\.0\) lie\(s\) outside"):
        cdt = pdl.ConstrainedDelaunay(points, segments, regions=[(0.5, 0.5, 2), (5, 5, 1)])
    right = cdt.points[cdt.simplices].mean(axis=1)[:, 0] > 1
    assert (cdt.triangle_attributes[right] == 0).all()
    assert (cdt.triangle_attributes[~right] == 2).all()


def test_region_seeds_of_a_triangulation_without_triangles_warn() -> None:
    # Collinear points: no triangle holds the seed (the fuzz harness's find: an IndexError).
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        cdt = pdl.ConstrainedDelaunay([[0, 0], [1, 0], [2, 0]], regions=[(0.5, 0.0, 1)])
    messages = [str(w.message) for w in caught]
    assert any("regions[0] at (0.5, 0.0) lie(s) outside" in m for m in messages), messages
    assert cdt.triangle_attributes.shape == (0,)


def test_two_seeds_that_disagree_in_one_region_are_an_error() -> None:
    points, segments = two_rooms()
    with pytest.raises(ValueError, match=r"regions\[0\] and regions\[2\] lie in one region"):
        pdl.ConstrainedDelaunay(
            points, segments, regions=[(0.5, 0.5, 2), (1.5, 0.5, 2), (0.2, 0.2, 3)]
        )
    # Agreeing seeds are fine.
    pdl.ConstrainedDelaunay(points, segments, regions=[(0.5, 0.5, 2), (0.2, 0.2, 2)])


def test_a_region_seed_on_a_segment_is_an_error() -> None:
    points, segments = two_rooms()
    with pytest.raises(ValueError, match=r"regions\[0\] at \(1\.0, 0\.5\) lies on segment 6"):
        pdl.ConstrainedDelaunay(points, segments, regions=[(1.0, 0.5, 2)])


# -- quality and second order -------------------------------------------------------------------


def test_radius_edge_ratio_is_one_over_twice_the_sine_of_the_smallest_angle() -> None:
    mesh = l_mesh(min_angle=20, max_area=0.01)
    ratio = mesh.radius_edge_ratio
    expected = 1 / (2 * np.sin(np.radians(mesh.angles.min(axis=1))))
    np.testing.assert_allclose(ratio, expected, rtol=1e-9)
    eq = pdl.ConstrainedDelaunay(regular_polygon(3))
    np.testing.assert_allclose(eq.radius_edge_ratio, [1 / np.sqrt(3)])


def test_the_quadratic_mesh_puts_midside_nodes_on_edges_with_their_markers() -> None:
    mesh = l_mesh(max_area=0.05)
    quad = mesh.quadratic()
    n = mesh.npoints
    assert quad.triangles.shape == (mesh.nsimplex, 6)
    np.testing.assert_array_equal(quad.triangles[:, :3], mesh.simplices)
    np.testing.assert_array_equal(quad.points[:n], mesh.points)
    for node, (i, j) in zip((3, 4, 5), ((0, 1), (1, 2), (2, 0))):
        mid = 0.5 * (mesh.points[mesh.simplices[:, i]] + mesh.points[mesh.simplices[:, j]])
        np.testing.assert_array_equal(quad.points[quad.triangles[:, node]], mid)
    # Each edge has one midside node, shared by its two triangles.
    assert len(np.unique(quad.triangles[:, 3:])) == len(mesh.edges) == len(quad.points) - n
    edge_row = {tuple(e): k for k, e in enumerate(mesh.edges.tolist())}
    for f, e in enumerate(mesh.boundary_edges.edges.tolist()):
        assert quad.point_markers[n + edge_row[tuple(sorted(e))]] == mesh.boundary_edges.markers[f]
    np.testing.assert_allclose(
        quad.point_attributes[n:, 0], quad.points[n:, 0] + 2 * quad.points[n:, 1], atol=1e-12
    )


# -- pickling and copies ----------------------------------------------------------------------


@pytest.mark.parametrize("clone", [pickle.loads, copy.copy, copy.deepcopy])
def test_pickles_and_copies_keep_rows_markers_and_attributes(clone) -> None:
    points, segments = two_rooms()
    mesh = pdl.ConstrainedDelaunay(
        points,
        segments,
        segment_markers=np.arange(1, 8),
        point_attributes=points,
        regions=[(0.5, 0.5, 3.0, 0.01)],
    ).refine(min_angle=20, max_area=0.02)
    again = clone(pickle.dumps(mesh)) if clone is pickle.loads else clone(mesh)
    for name in (
        "points",
        "simplices",
        "point_markers",
        "point_attributes",
        "point_kind",
        "edges",
        "edge_markers",
        "triangle_attributes",
        "constraint_source",
    ):
        np.testing.assert_array_equal(getattr(again, name), getattr(mesh, name), err_msg=name)


# -- bad input ----------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("kwargs", "error", "message"),
    [
        ({"vertex_markers": [1, 2]}, ValueError, r"vertex_markers must have shape \(6,\)"),
        ({"vertex_markers": np.ones(6) * 0.5}, ValueError, "vertex_markers must hold integer"),
        ({"vertex_markers": np.ones(6, bool)}, TypeError, "vertex_markers must hold integer"),
        ({"segment_markers": [1] * 6}, ValueError, r"segment_markers must have shape \(7,\)"),
        ({"segment_markers": [2**40] * 7}, ValueError, "segment_markers has a marker beyond"),
        ({"point_attributes": np.ones((5, 2))}, ValueError, r"point_attributes must have shape"),
        ({"point_attributes": [0, 1, np.nan, 0, 0, 0]}, ValueError, "non-finite value.*row 2"),
        ({"point_attributes": ["a"] * 6}, TypeError, "point_attributes must hold real"),
        ({"regions": [(0.5, 0.5)]}, ValueError, "regions rows must be"),
        ({"regions": [(0.5, np.inf, 1)]}, ValueError, "regions has a non-finite seed"),
        ({"regions": [(0.5, 10**400, 1)]}, ValueError, "regions has a non-finite seed.*row 0"),
        ({"regions": [(0.5, 0.5, 1, 10**400)]}, ValueError, "max_area that is not positive"),
        ({"regions": [(0.5, 0.5, 1, 0)]}, ValueError, "max_area that is not positive"),
        ({"regions": [(0.5, 0.5, "x")]}, TypeError, "regions must hold real numbers"),
    ],
)
def test_bad_markers_attributes_and_regions_are_refused(kwargs, error, message) -> None:
    points, segments = two_rooms()
    with pytest.raises(error, match=message):
        pdl.ConstrainedDelaunay(points, segments, **kwargs)


def test_a_tampered_marks_state_is_refused() -> None:
    points, segments = two_rooms()
    state = pdl.ConstrainedDelaunay(points, segments, segment_markers=np.arange(7)).__getstate__()
    state["marks"] = {**state["marks"], "segment_markers": [1, 2]}
    clone = object.__new__(pdl.ConstrainedDelaunay)
    with pytest.raises(ValueError, match=r"segment_markers must have shape \(7,\)"):
        clone.__setstate__(state)
    state["marks"] = {**state["marks"], "points": [[9.0, 9.0]]}
    with pytest.raises(ValueError, match=r"marks\.points must be the first points"):
        clone.__setstate__(state)


def test_a_state_whose_segments_do_not_fit_its_marks_is_refused() -> None:
    """The pipeline's segments (or their sources) must name the marks' segments: else the
    segment markers would be read out of range (the fuzz harness's find)."""
    points, segments = two_rooms()
    clone = object.__new__(pdl.ConstrainedDelaunay)
    state = pdl.ConstrainedDelaunay(points, segments, segment_markers=np.arange(7)).__getstate__()
    state["marks"] = {**state["marks"], "segments": segments[:5], "segment_markers": None}
    with pytest.raises(ValueError, match=r"marks\.segments must be the segments of an unrefined"):
        clone.__setstate__(state)
    twice = pdl.ConstrainedDelaunay(points, segments).refine(max_area=0.1).refine(max_area=0.05)
    refined = twice.__getstate__()  # refined as it stood: the pieces and their sources
    refined["marks"] = {**refined["marks"], "segments": segments[:5]}
    with pytest.raises(ValueError, match=r"sources names segment \d at row \d+, but marks"):
        clone.__setstate__(refined)


@pytest.mark.parametrize("refinements", [0, 1, 2])
def test_a_state_pickled_before_marks_existed_loads_unmarked(refinements: int) -> None:
    """A state without "marks" (as pickled before markers existed) loads with no markers,
    attributes or regions: as the same input without them gives the mesh."""
    points, segments = two_rooms()
    crossing = np.array([[0.5, 0.5], [2.5, 0.5]])  # crosses the wall: a crossing point
    points = np.concatenate([points, crossing])
    segments = np.concatenate([segments, [[len(points) - 2, len(points) - 1]]])
    marked = pdl.ConstrainedDelaunay(
        points,
        segments,
        vertex_markers=np.arange(len(points)) + 5,
        segment_markers=np.arange(len(segments)) + 10,
        point_attributes=np.arange(len(points), dtype=float),
        regions=[(0.25, 0.75, 3.0)],  # (no area bound: both meshes refine alike)
    )
    plain = pdl.ConstrainedDelaunay(points, segments)
    for area in (0.1, 0.05)[:refinements]:
        marked, plain = marked.refine(max_area=area), plain.refine(max_area=area)
    state = pickle.loads(pickle.dumps(marked)).__getstate__()
    del state["marks"]
    old = object.__new__(pdl.ConstrainedDelaunay)
    old.__setstate__(state)
    np.testing.assert_array_equal(old.points, marked.points)  # the mesh as it was pickled
    np.testing.assert_array_equal(old.simplices, marked.simplices)
    np.testing.assert_array_equal(old.points, plain.points)
    assert not old.triangle_attributes.any() and old.point_attributes.shape == (old.npoints, 0)
    for name in ("point_markers", "edge_markers", "point_kind", "point_segment"):
        np.testing.assert_array_equal(getattr(old, name), getattr(plain, name), err_msg=name)
    # Each input segment is recovered from its pieces, but not its direction.
    got, want = old.point_parameter, plain.point_parameter
    assert np.array_equal(np.isnan(got), np.isnan(want))
    on = ~np.isnan(want)
    assert (np.isclose(got[on], want[on]) | np.isclose(got[on], 1 - want[on])).all()


def test_a_refined_state_without_marks_whose_input_is_lost_is_refused() -> None:
    # Segment 1 repeats segment 0: its pieces carry source 0, so nothing tells its ends.
    square_ = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]
    mesh = pdl.ConstrainedDelaunay(square_, [[0, 2], [0, 2], [1, 3]]).refine(max_area=0.1)
    mesh = mesh.refine(max_area=0.05)  # (refined as it stands: its pieces and sources)
    state = mesh.__getstate__()
    del state["marks"]
    with pytest.raises(ValueError, match=r"segment 1's pieces do not run between two input"):
        object.__new__(pdl.ConstrainedDelaunay).__setstate__(state)


# -- polygon batches ---------------------------------------------------------------------------


def test_each_polygon_of_a_batch_carries_its_ring_markers() -> None:
    polygons = [L_OUTER, (L_OUTER, [L_HOLE])]
    batch = pdl.triangulate_many_polygons(polygons, max_area=0.02, ring_markers=[[3], [4, 9]])
    for k, markers in enumerate(([3], [4, 9])):
        exterior, holes = (polygons[k], []) if k == 0 else polygons[k]
        alone = pdl.triangulate_polygon(exterior, holes, ring_markers=markers).refine(max_area=0.02)
        member = batch[k]
        np.testing.assert_array_equal(member.simplices, alone.simplices)
        for name in ("point_markers", "edge_markers", "point_kind"):
            np.testing.assert_array_equal(getattr(member, name), getattr(alone, name), name)
        np.testing.assert_array_equal(member.boundary_edges.markers, alone.boundary_edges.markers)
    again = pickle.loads(pickle.dumps(batch))
    np.testing.assert_array_equal(again[1].edge_markers, batch[1].edge_markers)
    # By default ring r gets r + 1, as for triangulate_polygon.
    default = pdl.triangulate_many_polygons(polygons)
    np.testing.assert_array_equal(
        default[1].edge_markers, pdl.triangulate_polygon(L_OUTER, [L_HOLE]).edge_markers
    )


def test_ring_markers_of_a_batch_are_checked() -> None:
    with pytest.raises(ValueError, match=r"ring_markers must have one entry per polygon \(2\)"):
        pdl.triangulate_many_polygons([L_OUTER, L_OUTER], ring_markers=[[1]])
    with pytest.raises(ValueError, match=r"ring_markers\[1\] must have shape \(2,\)"):
        pdl.triangulate_many_polygons([L_OUTER, (L_OUTER, [L_HOLE])], ring_markers=[[1], [2]])
    state = pdl.triangulate_many_polygons([L_OUTER]).__getstate__()
    state["segment_markers"] = state["segment_markers"][:-1]
    clone = object.__new__(pdl.PolygonBatch)
    with pytest.raises(ValueError, match="segment_markers has 5 entries, for 6 segments"):
        clone.__setstate__(state)


# -- graded sizes -------------------------------------------------------------------------------


def test_each_region_keeps_its_own_area_bound_as_triangles_do() -> None:
    points, segments = two_rooms()
    regions = [(0.5, 0.5, 1.0, 0.0005), (1.5, 0.5, 2.0, 0.005)]
    mesh = pdl.ConstrainedDelaunay(points, segments, regions=regions).refine(min_angle=20)
    ref = triangle.triangulate(dict(vertices=points, segments=segments, regions=regions), "pq20aA")
    ref_attr = ref["triangle_attributes"].ravel()
    for attribute, bound in ((1.0, 0.0005), (2.0, 0.005)):
        ours = mesh.triangle_attributes == attribute
        assert mesh.areas[ours].max() <= bound
        # Within a factor of Triangle's count in each region (meshers differ in the details).
        theirs = int((ref_attr == attribute).sum())
        assert 0.6 < ours.sum() / theirs < 1.4, (attribute, ours.sum(), theirs)


def test_triangle_max_area_bounds_every_triangle_by_its_old_triangle() -> None:
    coarse = pdl.triangulate_polygon(L_OUTER).refine(max_area=0.1)
    centroids = coarse.points[coarse.simplices].mean(axis=1)
    bounds = np.where(centroids[:, 0] > 1, 0.001, 0.02)
    bounds[::7] = np.nan  # no bound of their own there
    fine = coarse.refine(triangle_max_area=bounds)
    old = coarse.find_simplex(fine.points[fine.simplices].mean(axis=1))
    assert (old >= 0).all()
    limit = bounds[old]
    bounded = ~np.isnan(limit)
    assert (fine.areas[bounded] <= limit[bounded]).all()
    assert fine.nsimplex > 5 * coarse.nsimplex


def test_a_sizing_function_is_met_with_few_calls_and_not_overshot() -> None:
    calls = []

    def size(xy: np.ndarray) -> np.ndarray:
        calls.append(len(xy))
        return 0.005 + 0.1 * np.hypot(xy[:, 0] - 2, xy[:, 1])

    mesh = pdl.triangulate_polygon(L_OUTER).refine(size=size)
    centroids = mesh.points[mesh.simplices].mean(axis=1)
    h = 0.005 + 0.1 * np.hypot(centroids[:, 0] - 2, centroids[:, 1])
    target = np.sqrt(3) / 4 * h**2
    assert (mesh.areas <= target).all()
    # Graded, not uniform: near (2, 0) far smaller triangles than far from it.
    assert mesh.areas[h < 0.02].mean() * 20 < mesh.areas[h > 0.15].mean()
    # Never much finer than asked: most triangles within 8x of their target area.
    assert np.median(mesh.areas / target) > 1 / 8
    assert len(calls) <= 12 and max(calls) < mesh.nsimplex * 2


def test_a_graded_mesh_pickles_back_identical() -> None:
    mesh = pdl.triangulate_polygon(L_OUTER).refine(size=lambda xy: 0.02 + 0.05 * xy[:, 0])
    again = pickle.loads(pickle.dumps(mesh))
    np.testing.assert_array_equal(again.points, mesh.points)
    np.testing.assert_array_equal(again.simplices, mesh.simplices)


@pytest.mark.parametrize(
    ("kwargs", "error", "message"),
    [
        ({"size": 0.1}, TypeError, "size must be a callable"),
        ({"size": lambda xy: np.ones(len(xy) + 1)}, ValueError, "size must return one length"),
        ({"size": lambda xy: -np.ones(len(xy))}, ValueError, "positive, finite lengths: got -1"),
        ({"size": lambda xy: np.full(len(xy), np.inf)}, ValueError, "positive, finite lengths"),
        ({"size": lambda xy: np.array(["a"] * len(xy))}, TypeError, "size must return real"),
        ({"triangle_max_area": [1.0]}, ValueError, r"triangle_max_area must have shape \(4,\)"),
        ({"triangle_max_area": [1, -1, 1, 1]}, ValueError, "positive and finite.*at row 1"),
        (
            {"triangle_max_area": [1.0] * 4, "size": lambda xy: np.ones(len(xy))},
            TypeError,
            "size or triangle_max_area, not both",
        ),
    ],
)
def test_bad_sizes_are_refused(kwargs, error, message) -> None:
    cdt = pdl.triangulate_polygon(L_OUTER)
    assert cdt.nsimplex == 4
    with pytest.raises(error, match=message):
        cdt.refine(**kwargs)


def test_a_size_beyond_the_point_budget_is_refused_naming_it() -> None:
    with pytest.raises(ValueError, match="size asks for about"):
        pdl.triangulate_polygon(L_OUTER).refine(size=lambda xy: np.full(len(xy), 1e-5))
