"""Per-polygon vertex markers, point attributes and regions in triangulate_many_polygons: each
batch[k] carries them exactly as triangulate_polygon(...) (and its refine(...)) does."""

from __future__ import annotations

import pickle
from typing import Any

import numpy as np
import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st

import pydelaunay as pdl

SQUARE = [[0.0, 0.0], [4.0, 0.0], [4.0, 4.0], [0.0, 4.0]]
HOLE = [[1.0, 1.0], [2.0, 1.0], [2.0, 2.0], [1.0, 2.0]]

#: Everything a mesh derives from its markers, attributes and regions, and its geometry.
COMPARED = (
    "points",
    "simplices",
    "neighbors",
    "is_constrained",
    "vertex_of_point",
    "point_markers",
    "point_attributes",
    "triangle_attributes",
    "edges",
    "edge_markers",
    "point_kind",
)


def assert_same_mesh(mesh: pdl.ConstrainedDelaunay, alone: pdl.ConstrainedDelaunay) -> None:
    for name in COMPARED:
        np.testing.assert_array_equal(getattr(mesh, name), getattr(alone, name), err_msg=name)
    assert mesh.refinement_complete == alone.refinement_complete
    ours, theirs = mesh.boundary_edges, alone.boundary_edges
    np.testing.assert_array_equal(ours.edges, theirs.edges)
    np.testing.assert_array_equal(ours.markers, theirs.markers)


def ring(radii: list[float], scale: float, turn: float) -> list[list[float]]:
    """A star-shaped ring (radii at equal angles: it never crosses itself), distinct points."""
    angles = turn + np.linspace(0, 2 * np.pi, len(radii), endpoint=False)
    return [[scale * r * np.cos(a), scale * r * np.sin(a)] for a, r in zip(angles, radii)]


@st.composite
def polygon_with_marks(draw: Any) -> dict[str, Any]:
    """A star polygon (radii 2..4) with perhaps a hole (radius 0.5), and per polygon its
    markers, attributes (one column) and one region seed at radius 0.75: inside the domain
    (the exterior's edges stay beyond radius 1, the hole's within 0.5), in any direction."""
    radii = draw(st.lists(st.integers(2, 4), min_size=3, max_size=8))
    exterior = ring(radii, 1.0, 0.0)
    holes = [ring([1.0] * draw(st.integers(3, 6)), 0.5, 0.1)] if draw(st.booleans()) else []
    n = len(exterior) + sum(len(h) for h in holes)
    ints = st.integers(-3, 3)
    markers = draw(st.none() | st.lists(ints, min_size=n, max_size=n))
    values = st.floats(-10, 10, allow_nan=False)
    attributes = draw(st.none() | st.lists(values, min_size=n, max_size=n))
    angle = draw(st.floats(0, 2 * np.pi))
    bound = draw(st.none() | st.sampled_from([0.05, 0.2]))
    seed = (0.75 * np.cos(angle), 0.75 * np.sin(angle), draw(st.integers(1, 9)), bound)
    regions = draw(st.none() | st.just([seed]))
    return {
        "polygon": (exterior, holes),
        "vertex_markers": markers,
        "point_attributes": attributes,
        "regions": regions,
    }


def attributes_or_zeros(attributes: Any, n: int, width: int) -> Any:
    """A polygon given None among polygons with attributes gets zeros of the batch's width."""
    if attributes is None and width:
        return np.zeros((n, width))
    return attributes


@settings(max_examples=30, deadline=None)
@given(
    st.lists(polygon_with_marks(), min_size=1, max_size=4),
    st.sampled_from([None, (20.0, 0.5), (25.0, None)]),
)
def test_each_polygon_carries_its_marks_as_triangulate_polygon(
    polygons: list[dict[str, Any]], refine: tuple[float, float | None] | None
) -> None:
    names = ("vertex_markers", "point_attributes", "regions")
    given_ = {name: [p[name] for p in polygons] for name in names}
    bounds = {} if refine is None else {"min_angle": refine[0], "max_area": refine[1]}
    batch = pdl.triangulate_many_polygons(
        [p["polygon"] for p in polygons], workers=2, **given_, **bounds
    )
    width = int(any(a is not None for a in given_["point_attributes"]))
    assert batch.point_attributes.shape[1] == width
    for k, p in enumerate(polygons):
        exterior, holes = p["polygon"]
        n = len(exterior) + sum(len(h) for h in holes)
        alone = pdl.triangulate_polygon(
            exterior,
            holes,
            vertex_markers=p["vertex_markers"],
            point_attributes=attributes_or_zeros(p["point_attributes"], n, width),
            regions=p["regions"],
        )
        if refine is not None:
            alone = alone.refine(refine[0], refine[1])
        assert_same_mesh(batch[k], alone)
        if p["vertex_markers"] is not None:  # (Triangle's rule: a nonzero marker is kept)
            given_markers = np.array(p["vertex_markers"])
            nonzero = given_markers != 0
            np.testing.assert_array_equal(
                batch[k].point_markers[:n][nonzero], given_markers[nonzero]
            )
        if refine is not None and p["regions"] is not None and p["regions"][0][3] is not None:
            # The region (the whole domain: one seed, no inner constraints) keeps its bound.
            assert batch[k].areas.max() <= p["regions"][0][3]
            np.testing.assert_array_equal(batch[k].triangle_attributes, p["regions"][0][2])


def test_multipolygon_parts_number_their_points_as_triangulate_polygon() -> None:
    star = ring([3, 1] * 5, 1.0, 0.0)
    multi = shapely.MultiPolygon(
        [shapely.Polygon(star), shapely.Polygon(np.array(SQUARE) + 10, [np.array(HOLE) + 10])]
    )
    n = len(star) + 8
    markers = np.arange(n) % 5 - 2
    attributes = np.column_stack([np.arange(n), -np.arange(n)]).astype(float)
    regions = [(0.1, 0.1, 3, 0.05), (10.5, 10.5, 4, 0.3)]
    batch = pdl.triangulate_many_polygons(
        [SQUARE, multi],
        max_area=0.5,
        vertex_markers=[None, markers],
        point_attributes=[None, attributes],
        regions=[None, regions],
        ring_markers=[None, [5, 6, 7]],
    )
    alone = pdl.triangulate_polygon(
        multi,
        vertex_markers=markers,
        point_attributes=attributes,
        regions=regions,
        ring_markers=[5, 6, 7],
    ).refine(max_area=0.5)
    assert_same_mesh(batch[1], alone)
    assert set(np.unique(batch[1].triangle_attributes).tolist()) == {3.0, 4.0}
    # Each part keeps its own region's bound.
    star_part = batch[1].triangle_attributes == 3
    assert batch[1].areas[star_part].max() <= 0.05 < batch[1].areas[~star_part].max() <= 0.3
    np.testing.assert_array_equal(batch[0].point_attributes, np.zeros((batch[0].npoints, 2)))


def marked_batch(**kwargs: Any) -> pdl.PolygonBatch:
    return pdl.triangulate_many_polygons(
        [SQUARE, (SQUARE, [HOLE]), SQUARE],
        vertex_markers=[[1, 2, 3, 4], None, [9, 9, 9, 9]],
        point_attributes=[np.arange(4.0), np.arange(8.0), None],
        regions=[[(3.5, 3.5, 2.0, 0.1)], None, [(0.5, 0.5, 1.0), (3.0, 3.0, 1.0)]],
        **kwargs,
    )


@pytest.mark.parametrize("refined", [False, True])
def test_pickled_batches_keep_the_marks(refined: bool) -> None:
    batch = marked_batch(**({"max_area": 0.3} if refined else {}))
    back = pickle.loads(pickle.dumps(batch))
    for name in pdl.PolygonBatch._arrays:
        np.testing.assert_array_equal(getattr(back, name), getattr(batch, name), err_msg=name)
    for k in range(len(batch)):
        assert_same_mesh(back[k], batch[k])
        assert_same_mesh(pickle.loads(pickle.dumps(batch[k])), batch[k])
    whole = pdl.PolygonBatch.concatenate([back[:1], back[1:]])
    for k in range(len(batch)):
        assert_same_mesh(whole[k], batch[k])


def test_a_batch_pickled_before_the_marks_loads_without_them() -> None:
    batch = pdl.triangulate_many_polygons([SQUARE, (SQUARE, [HOLE])], max_area=0.5)
    state = batch.__getstate__()
    for name in ("vertex_markers", "point_attributes", "regions", "region_offsets"):
        del state[name]
    old = object.__new__(pdl.PolygonBatch)
    old.__setstate__(state)
    for k in range(len(batch)):
        assert_same_mesh(old[k], batch[k])
    assert old.point_attributes.shape == (len(old.vertex_markers), 0)
    del state["segment_markers"]
    with pytest.raises(ValueError, match="pickled state has no field 'segment_markers'"):
        object.__new__(pdl.PolygonBatch).__setstate__(state)


@pytest.mark.parametrize(
    ("name", "value", "message"),
    [
        ("vertex_markers", [1, 2, 3], r"vertex_markers\[0\] must have shape \(4,\), one per row"),
        ("vertex_markers", [1.5, 0, 0, 0], r"vertex_markers\[0\] must hold integer markers"),
        ("point_attributes", [0, 1, np.nan, 3], r"point_attributes\[0\] has a non-finite value"),
        ("regions", [(1, 2)], r"regions\[0\] rows must be \(x, y, attribute\)"),
        ("regions", [(2, 0, 1)], r"regions\[0\]\[0\] at \(2.0, 0.0\) lies on segment 0"),
    ],
)
def test_a_bad_entry_fails_its_polygon_only(name: str, value: Any, message: str) -> None:
    polygons = [SQUARE, (SQUARE, [HOLE])]
    entries = [value, None]
    with pytest.raises(ValueError, match=r"^polygons\[0\]: " + message):
        pdl.triangulate_many_polygons(polygons, **{name: entries})
    batch = pdl.triangulate_many_polygons(polygons, errors="collect", **{name: entries})
    assert list(batch.errors) == [0]
    assert batch.errors[0].startswith("polygons[0]: ")
    assert batch.ok.tolist() == [False, True]
    assert_same_mesh(batch[1], pdl.triangulate_polygon(SQUARE, [HOLE]))


def test_entries_must_match_the_polygons() -> None:
    with pytest.raises(ValueError, match=r"vertex_markers must have one entry per polygon \(2\)"):
        pdl.triangulate_many_polygons([SQUARE, SQUARE], vertex_markers=[None])
    with pytest.raises(ValueError, match=r"regions must have one entry per polygon \(1\), got 2"):
        pdl.triangulate_many_polygons([SQUARE], regions=[None, None])
    with pytest.raises(
        ValueError,
        match=r"^polygons\[2\]: point_attributes\[2\] has 2 attributes per point, but "
        r"point_attributes\[0\] has 1",
    ):
        pdl.triangulate_many_polygons(
            [SQUARE] * 3, point_attributes=[np.zeros(4), None, np.zeros((4, 2))]
        )


def test_seeds_that_disagree_fail_their_polygon() -> None:
    regions = [None, [(0.5, 0.5, 1.0), (3.5, 3.5, 2.0)]]
    with pytest.raises(ValueError, match="lie in one region"):
        pdl.triangulate_polygon(SQUARE, regions=regions[1])
    with pytest.raises(ValueError, match=r"^polygons\[1\]: regions\[0\] and regions\[1\] lie"):
        pdl.triangulate_many_polygons([SQUARE, SQUARE], regions=regions)
    batch = pdl.triangulate_many_polygons(
        [SQUARE, SQUARE], regions=regions, errors="collect", max_area=0.5
    )
    assert list(batch.errors) == [1]
    assert_same_mesh(batch[0], pdl.triangulate_polygon(SQUARE).refine(max_area=0.5))


def test_seeds_outside_the_domain_warn_naming_the_polygons() -> None:
    inside_hole = [(1.5, 1.5, 4.0, 0.01)]
    with pytest.warns(UserWarning, match=r"regions\[0\] at \(1.5, 1.5\) lie\(s\) outside"):
        alone = pdl.triangulate_polygon(SQUARE, [HOLE], regions=inside_hole).refine(max_area=1)
    with pytest.warns(UserWarning, match=r"outside the domain or in a hole .* in polygons \[1\]"):
        batch = pdl.triangulate_many_polygons(
            [SQUARE, (SQUARE, [HOLE])], regions=[None, inside_hole], max_area=1
        )
    assert_same_mesh(batch[1], alone)
    assert not batch[1].triangle_attributes.any()


def test_seeded_polygons_on_threads_give_what_one_worker_gives() -> None:
    """More seeded polygons than the threads keep in flight (four per thread), one of them
    failing: every mesh, and the failure, as with one worker on the main thread."""
    polygons = [np.add(SQUARE, [5.0 * k, 0.0]) for k in range(20)]
    regions: list[Any] = [[(5.0 * k + 0.5, 0.5, float(k), 0.05 + 0.01 * k)] for k in range(20)]
    regions[7] = [(35.5, 0.5, 1.0), (38.5, 3.5, 2.0)]  # two seeds of one region that disagree
    kwargs: dict[str, Any] = {"regions": regions, "min_angle": 25, "errors": "collect"}
    one = pdl.triangulate_many_polygons(polygons, workers=1, **kwargs)
    two = pdl.triangulate_many_polygons(polygons, workers=2, **kwargs)
    assert list(one.errors) == list(two.errors) == [7]
    assert one.errors[7] == two.errors[7]
    for k in range(20):
        if k == 7:
            continue
        assert_same_mesh(two[k], one[k])
        np.testing.assert_array_equal(two[k].triangle_attributes, one[k].triangle_attributes)
        assert set(two[k].triangle_attributes.tolist()) == {float(k)}
