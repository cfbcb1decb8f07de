"""pydelaunay.spatial against scipy.spatial: the same hulls on input in general position (up to
where the vertex loop starts and how each edge is directed), scipy's plotting on our objects,
and defined results where Qhull raises."""

from __future__ import annotations

import warnings
from typing import Any

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import pydelaunay as pdl
from pydelaunay import spatial

scipy_spatial = pytest.importorskip("scipy.spatial")


def facets(simplices: np.ndarray) -> list[tuple[int, int]]:
    return [tuple(sorted(map(int, e))) for e in simplices]


def assert_same_hull(ours: spatial.ConvexHull, theirs: Any) -> None:
    v = list(theirs.vertices)
    start = v.index(int(ours.vertices[0]))
    assert list(ours.vertices) == v[start:] + v[:start]  # counter-clockwise, the same loop
    assert sorted(facets(ours.simplices)) == sorted(facets(theirs.simplices))
    theirs_row = {f: k for k, f in enumerate(facets(theirs.simplices))}
    for k, f in enumerate(facets(ours.simplices)):
        np.testing.assert_allclose(
            ours.equations[k],
            theirs.equations[theirs_row[f]],
            rtol=1e-12,
            atol=1e-14,
        )
        # Neighbours: the same edges opposite the same vertices.
        for j in range(2):
            vertex = int(ours.simplices[k, j])
            t = theirs_row[f]
            tj = list(theirs.simplices[t]).index(vertex)
            assert facets(ours.simplices[[ours.neighbors[k, j]]]) == facets(
                theirs.simplices[[theirs.neighbors[t, tj]]]
            )
    assert ours.area == pytest.approx(theirs.area, rel=1e-12)
    assert ours.volume == pytest.approx(theirs.volume, rel=1e-12)
    np.testing.assert_array_equal(ours.min_bound, theirs.min_bound)
    np.testing.assert_array_equal(ours.max_bound, theirs.max_bound)
    assert ours.coplanar.shape == theirs.coplanar.shape == (0, 3)
    assert ours.good is theirs.good is None
    assert (ours.ndim, ours.npoints) == (2, len(ours.points))


@pytest.mark.parametrize("n", [3, 10, 1_000, 50_000])
def test_convex_hull_agrees_with_scipy(n: int) -> None:
    points = np.random.default_rng(n).normal(size=(n, 2))
    assert_same_hull(spatial.ConvexHull(points), scipy_spatial.ConvexHull(points))


@settings(max_examples=60, deadline=None)
@given(
    st.lists(
        st.tuples(st.floats(-100, 100), st.floats(-100, 100)), min_size=3, max_size=60, unique=True
    )
)
def test_every_point_is_inside_every_edges_halfplane(points: list[tuple[float, float]]) -> None:
    """The hull's corners turn left, exactly, and every point is on the inner side of every
    edge (exact orientation): a property, on any input, collinear and clustered included."""
    xy = np.array(points)
    hull = spatial.ConvexHull(xy)
    corners = xy[hull.vertices]
    if len(corners) >= 3:
        turns = pdl.orient2d(np.roll(corners, 1, axis=0), corners, np.roll(corners, -1, axis=0))
        assert (turns == 1).all()
        for a, b in hull.simplices:
            assert (pdl.orient2d(xy[a], xy[b], xy) >= 0).all()
    else:  # collinear (or one point, as 0.0 and -0.0): on the line through the two ends
        assert hull.volume == 0.0
        assert (pdl.orient2d(corners[0], corners[-1], xy) == 0).all()


def test_scipys_plot_draws_our_hull() -> None:
    matplotlib = pytest.importorskip("matplotlib")
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    points = np.random.default_rng(3).random((200, 2))
    hull = spatial.ConvexHull(points)
    fig = scipy_spatial.convex_hull_plot_2d(hull)
    lines = [c for ax in fig.axes for c in ax.collections]
    assert sum(len(c.get_segments()) for c in lines if hasattr(c, "get_segments")) == len(
        hull.simplices
    )
    plt.close(fig)


def test_degenerate_input_has_a_defined_hull_where_qhull_raises() -> None:
    line = [[0.0, 0.0], [1.0, 1.0], [3.0, 3.0], [2.0, 2.0]]
    with pytest.raises(scipy_spatial.QhullError):
        scipy_spatial.ConvexHull(line)
    hull = spatial.ConvexHull(line)
    assert list(hull.vertices) == [0, 2]
    assert hull.volume == 0.0 and hull.area == pytest.approx(2 * np.hypot(3, 3))
    one = spatial.ConvexHull([[5.0, 5.0], [5.0, 5.0]])
    assert list(one.vertices) == [0] and one.area == 0.0 and one.volume == 0.0
    # Collinear points on an edge are not corners; of duplicated corners the first is kept.
    square = [[0, 0], [1, 0], [2, 0], [2, 2], [0, 2], [2, 0]]
    assert list(spatial.ConvexHull(square).vertices) == [0, 2, 3, 4]


def test_incremental_hulls_and_options() -> None:
    rng = np.random.default_rng(4)
    first, more = rng.random((500, 2)), rng.random((100, 2)) * 1.5
    hull = spatial.ConvexHull(first, incremental=True)
    hull.add_points(more)
    assert_same_hull(hull, scipy_spatial.ConvexHull(np.concatenate([first, more])))
    hull.close()
    with pytest.raises(RuntimeError, match="the hull is closed"):
        hull.add_points(more)
    with pytest.raises(RuntimeError, match="not built with incremental=True"):
        spatial.ConvexHull(first).add_points(more)
    spatial._warned_options = False
    with pytest.warns(UserWarning, match=r"qhull_options='QJ' ignored"):
        spatial.ConvexHull(first, qhull_options="QJ")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        spatial.ConvexHull(first, qhull_options="QJ")  # once only


def test_bad_points_are_refused_naming_the_row() -> None:
    with pytest.raises(ValueError, match=r"points has a non-finite coordinate \(inf\) at row 1"):
        spatial.ConvexHull([[0, 0], [np.inf, 1], [1, 1]])
    with pytest.raises(ValueError, match="points must hold at least one point"):
        spatial.ConvexHull(np.empty((0, 2)))
    with pytest.raises(ValueError, match=r"points must have shape \(n, 2\)"):
        spatial.ConvexHull(np.zeros((4, 3)))
