"""pydelaunay.interpolate against scipy.interpolate: the same values on input in general
position, scipy's shapes and options, and exact properties (linear precision, data points
reproduced) where the two differ by design."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import pydelaunay as pdl
from pydelaunay.interpolate import (
    LinearNDInterpolator,
    NaturalNeighborInterpolator,
    NearestNDInterpolator,
    griddata,
)

scipy_interpolate = pytest.importorskip("scipy.interpolate")


def scattered(n: int, seed: int = 0) -> np.ndarray:
    return np.random.default_rng(seed).random((n, 2))


def smooth(xy: np.ndarray) -> np.ndarray:
    return np.sin(3 * xy[:, 0]) * np.cos(2 * xy[:, 1]) + xy[:, 0] ** 2


def queries(n: int, seed: int = 1) -> np.ndarray:
    """Points in and around the unit square (about a third outside the hull)."""
    return np.random.default_rng(seed).random((n, 2)) * 1.4 - 0.2


def assert_agrees(ours: np.ndarray, theirs: np.ndarray) -> None:
    assert ours.shape == theirs.shape and ours.dtype == theirs.dtype
    np.testing.assert_array_equal(np.isnan(ours), np.isnan(theirs))
    np.testing.assert_allclose(ours, theirs, rtol=1e-12, atol=1e-14)


# -- linear ------------------------------------------------------------------------------------


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_linear_agrees_with_scipy_in_general_position(seed: int) -> None:
    xy = scattered(2_000, seed)
    q = queries(5_000, seed + 10)
    ours = LinearNDInterpolator(xy, smooth(xy))(q)
    theirs = scipy_interpolate.LinearNDInterpolator(xy, smooth(xy))(q)
    assert np.isnan(ours).sum() > 1_000  # outside the hull: fill_value on both sides
    assert_agrees(ours, theirs)


def test_linear_values_of_any_trailing_shape_and_complex_values_agree_with_scipy() -> None:
    xy = scattered(500)
    values = np.stack([smooth(xy), xy[:, 0], xy[:, 1], -xy[:, 1]], axis=1).reshape(500, 2, 2)
    q = queries(300)
    for v in (values, values * (1 + 2j), smooth(xy).astype(np.float32), np.arange(500)):
        ours = LinearNDInterpolator(xy, v, fill_value=-1.5)(q)
        theirs = scipy_interpolate.LinearNDInterpolator(xy, v, fill_value=-1.5)(q)
        assert_agrees(ours, theirs)


def test_linear_query_shapes_are_scipys() -> None:
    xy = scattered(100)
    ours, theirs = (
        cls(xy, smooth(xy))
        for cls in (LinearNDInterpolator, scipy_interpolate.LinearNDInterpolator)
    )
    x, y = np.meshgrid(np.linspace(0, 1, 7), np.linspace(0, 1, 5))
    for args in [(x, y), ((x, y),), (np.stack([x, y], -1),), (0.5, 0.5), ([0.5, 0.5],)]:
        assert_agrees(ours(*args), theirs(*args))
    assert ours(x[0], 0.5).shape == (7,)  # broadcast, as scipy's
    assert ours(np.empty((0, 2))).shape == (0,)


def test_rescale_agrees_with_scipy_on_incommensurable_axes() -> None:
    xy = scattered(1_000) * [1e6, 1e-3]
    q = queries(2_000) * [1e6, 1e-3]
    ours = LinearNDInterpolator(xy, smooth(xy / [1e6, 1e-3]), rescale=True)(q)
    theirs = scipy_interpolate.LinearNDInterpolator(xy, smooth(xy / [1e6, 1e-3]), rescale=True)(q)
    assert_agrees(ours, theirs)


def test_a_given_triangulation_is_used_and_rescale_with_it_is_refused() -> None:
    xy = scattered(300)
    tri = pdl.Delaunay(xy)
    f = LinearNDInterpolator(tri, smooth(xy))
    assert f.tri is tri
    np.testing.assert_array_equal(f(queries(50)), LinearNDInterpolator(xy, smooth(xy))(queries(50)))
    with pytest.raises(ValueError, match="rescale=True is not supported"):
        LinearNDInterpolator(tri, smooth(xy), rescale=True)


def test_linear_reproduces_the_data_points_exactly_and_linear_functions() -> None:
    xy = scattered(1_000, 5)
    plane = 3.0 - 2.0 * xy[:, 0] + 0.5 * xy[:, 1]
    f = LinearNDInterpolator(xy, plane)
    np.testing.assert_array_equal(f(xy), plane)  # a corner's weight is exactly 1
    q = queries(3_000)
    inside = pdl.Delaunay(xy).find_simplex(q) >= 0
    np.testing.assert_allclose(
        f(q)[inside], (3.0 - 2.0 * q[:, 0] + 0.5 * q[:, 1])[inside], rtol=1e-13
    )
    assert np.isnan(f(q)[~inside]).all()


@settings(max_examples=40, deadline=None)
@given(
    st.lists(
        st.tuples(st.floats(-1e3, 1e3), st.floats(-1e3, 1e3)), min_size=3, max_size=40, unique=True
    ),
    st.tuples(st.floats(-5, 5), st.floats(-5, 5), st.floats(-5, 5)),
)
def test_linear_precision_on_any_points(points: list[tuple[float, float]], coef: tuple) -> None:
    """Any triangulation reproduces a linear function: inside the hull, the interpolant is the
    plane (to rounding), whatever triangles the points make; outside, it is fill_value."""
    xy = np.array(points)
    a, b, c = coef
    f = LinearNDInterpolator(xy, a + b * xy[:, 0] + c * xy[:, 1], fill_value=np.inf)
    q = np.vstack([xy, xy.mean(axis=0), xy[:3].mean(axis=0)])
    got = f(q)
    inside = pdl.Delaunay(xy).find_simplex(q) >= 0
    scale = 1 + abs(a) + (abs(b) + abs(c)) * 1e3
    np.testing.assert_allclose(
        got[inside], (a + b * q[:, 0] + c * q[:, 1])[inside], atol=1e-9 * scale
    )
    assert np.isinf(got[~inside]).all()


def test_degenerate_data_has_defined_results() -> None:
    line = np.column_stack([np.arange(5.0), np.arange(5.0)])
    f = LinearNDInterpolator(line, np.arange(5.0), fill_value=-1)
    np.testing.assert_array_equal(f([[1.0, 1.0], [0.5, 0.7]]), [-1.0, -1.0])  # no triangle
    near = NearestNDInterpolator(line, np.arange(5.0))
    np.testing.assert_array_equal(near([[1.2, 0.9], [9.0, 9.0]]), [1.0, 4.0])
    # A duplicated point takes its first occurrence's value.
    xy = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [1.0, 0.0]])
    dup = LinearNDInterpolator(xy, [0.0, 10.0, 20.0, 99.0])
    assert dup([[1.0, 0.0]])[0] == 10.0
    assert NearestNDInterpolator(xy, [0.0, 10.0, 20.0, 99.0])([[0.9, 0.0]])[0] == 10.0


def test_queries_with_nan_get_the_fill_value_as_in_scipy() -> None:
    xy = scattered(200)
    q = np.array([[0.5, 0.5], [np.nan, 0.5], [0.5, np.inf]])
    ours = LinearNDInterpolator(xy, smooth(xy), fill_value=7.0)(q)
    theirs = scipy_interpolate.LinearNDInterpolator(xy, smooth(xy), fill_value=7.0)(q)
    assert_agrees(ours, theirs)
    assert np.isnan(NearestNDInterpolator(xy, smooth(xy))(q)[1:]).all()


def test_nan_values_propagate_to_their_triangles_only() -> None:
    xy = scattered(300)
    values = smooth(xy)
    values[0] = np.nan
    q = queries(2_000)
    assert_agrees(
        LinearNDInterpolator(xy, values)(q), scipy_interpolate.LinearNDInterpolator(xy, values)(q)
    )


# -- nearest -----------------------------------------------------------------------------------


def test_nearest_agrees_with_scipy() -> None:
    xy = scattered(3_000, 3)
    values = np.column_stack([smooth(xy), xy[:, 0]])
    q = queries(5_000)
    ours = NearestNDInterpolator(xy, values)(q)
    theirs = scipy_interpolate.NearestNDInterpolator(xy, values)(q)
    assert_agrees(ours, theirs)
    assert_agrees(
        NearestNDInterpolator(xy, values, rescale=True)(q),
        scipy_interpolate.NearestNDInterpolator(xy, values, rescale=True)(q),
    )


def test_nearest_distance_upper_bound_is_cKDTrees() -> None:
    xy = scattered(500)
    q = queries(2_000)
    for bound in (0.01, 0.05, np.inf):
        assert_agrees(
            NearestNDInterpolator(xy, smooth(xy))(q, distance_upper_bound=bound),
            scipy_interpolate.NearestNDInterpolator(xy, smooth(xy))(q, distance_upper_bound=bound),
        )
    ours = NearestNDInterpolator(xy, smooth(xy) * 1j)(
        q, distance_upper_bound=0.02, eps=0.1, workers=-1
    )
    theirs = scipy_interpolate.NearestNDInterpolator(xy, smooth(xy) * 1j)(
        q, distance_upper_bound=0.02
    )
    assert_agrees(ours, theirs)


def test_nearest_refuses_what_it_cannot_do() -> None:
    f = NearestNDInterpolator(scattered(20), np.arange(20))
    with pytest.raises(ValueError, match=r"p=1: only the Euclidean distance"):
        f([[0.5, 0.5]], p=1)
    with pytest.raises(TypeError, match=r"unexpected query options \['k'\]"):
        f([[0.5, 0.5]], k=2)


# -- griddata ------------------------------------------------------------------------------------


@pytest.mark.parametrize("method", ["linear", "nearest"])
def test_griddata_agrees_with_scipy_on_a_grid(method: str) -> None:
    xy = scattered(4_000, 7)
    grid = np.meshgrid(np.linspace(-0.1, 1.1, 60), np.linspace(-0.1, 1.1, 50))
    ours = griddata(xy, smooth(xy), tuple(grid), method=method, fill_value=0.25)
    theirs = scipy_interpolate.griddata(xy, smooth(xy), tuple(grid), method=method, fill_value=0.25)
    assert ours.shape == (50, 60)
    assert_agrees(ours, theirs)


def test_griddata_methods_not_implemented_and_unknown_are_named() -> None:
    xy = scattered(20)
    with pytest.raises(NotImplementedError, match="method='cubic' is not implemented yet"):
        griddata(xy, np.arange(20), xy, method="cubic")
    with pytest.raises(ValueError, match=r"unknown method 'spline': known are \['linear'"):
        griddata(xy, np.arange(20), xy, method="spline")


# -- bad input -----------------------------------------------------------------------------------


def test_bad_input_gets_errors_naming_the_argument() -> None:
    xy = scattered(10)
    with pytest.raises(
        ValueError, match=r"values must have a row per data point \(10\), got 9 rows"
    ):
        LinearNDInterpolator(xy, np.arange(9))
    with pytest.raises(ValueError, match=r"y must have a row per data point \(10\), got a scalar"):
        NearestNDInterpolator(xy, 1.0)
    with pytest.raises(TypeError, match="values must hold real or complex numbers, got <U1"):
        LinearNDInterpolator(xy, list("abcdefghij"))
    with pytest.raises(ValueError, match=r"points has a non-finite coordinate \(nan\) at row 3"):
        LinearNDInterpolator(np.where(np.arange(10)[:, None] == 3, np.nan, xy), np.arange(10))
    with pytest.raises(ValueError, match=r"points must have shape \(n, 2\)"):
        LinearNDInterpolator(np.zeros((10, 3)), np.arange(10))
    with pytest.raises(TypeError, match="fill_value must be a float number"):
        LinearNDInterpolator(xy, np.arange(10), fill_value="none")
    f = LinearNDInterpolator(xy, np.arange(10))
    with pytest.raises(
        ValueError, match=r"number of dimensions in xi does not match x: xi has shape \(4, 3\)"
    ):
        f(np.zeros((4, 3)))
    with pytest.raises(TypeError, match="xi must hold real numbers"):
        f([["a", "b"]])
    with pytest.raises(TypeError, match="expected xi, or x and y: got 3 arguments"):
        f(1.0, 2.0, 3.0)


# -- natural neighbours ----------------------------------------------------------------------


def sibson_by_voronoi_areas(xy: np.ndarray, values: np.ndarray, q: np.ndarray) -> np.ndarray:
    """Sibson's interpolant from its definition, with pydelaunay's own clipped Voronoi cells:
    the area each data point's cell loses when q is inserted, over the area of q's cell."""
    box = (-10.0, -10.0, 11.0, 11.0)
    before = pdl.Voronoi(xy).cells(clip=box).areas
    out = []
    for point in q:
        after = pdl.Voronoi(np.vstack([xy, point])).cells(clip=box).areas
        stolen = before - after[:-1]
        out.append(stolen @ values / after[-1])
    return np.array(out)


def test_natural_neighbours_are_sibsons_by_definition() -> None:
    xy = scattered(40, 8)
    values = smooth(xy)
    tri = pdl.Delaunay(xy)
    q = queries(40, 9)
    q = q[tri.find_simplex(q) >= 0][:15]
    np.testing.assert_allclose(
        NaturalNeighborInterpolator(xy, values)(q),
        sibson_by_voronoi_areas(xy, values, q),
        rtol=1e-9,
        atol=1e-12,
    )


def test_natural_neighbours_reproduce_linear_functions_and_the_data() -> None:
    xy = scattered(2_000, 11)
    plane = 0.5 + 3 * xy[:, 0] - xy[:, 1]
    f = NaturalNeighborInterpolator(xy, np.column_stack([plane, -plane]) * (1 + 1j))
    q = queries(5_000, 12)
    inside = pdl.Delaunay(xy).find_simplex(q) >= 0
    got = f(q)
    expected = (0.5 + 3 * q[:, 0] - q[:, 1])[:, None] * [1, -1] * (1 + 1j)
    np.testing.assert_allclose(got[inside], expected[inside], rtol=1e-10, atol=1e-12)
    assert np.isnan(got[~inside]).all()
    np.testing.assert_array_equal(NaturalNeighborInterpolator(xy, plane)(xy), plane)


def test_natural_neighbours_are_continuous_and_bounded_by_the_data() -> None:
    xy = scattered(500, 13)
    values = smooth(xy)
    f = NaturalNeighborInterpolator(xy, values, fill_value=-9.0)
    q = queries(3_000, 14)
    got = f(q)
    inside = got != -9.0
    assert inside.sum() > 1_000
    assert (got[inside] >= values.min() - 1e-12).all() and (
        got[inside] <= values.max() + 1e-12
    ).all()
    near = f(q + 1e-9)
    both = inside & (near != -9.0)
    assert np.abs(near[both] - got[both]).max() < 1e-6


def test_natural_neighbours_handle_what_the_others_do() -> None:
    xy = scattered(300, 15)
    f = NaturalNeighborInterpolator(xy, smooth(xy), fill_value=2.5)
    out = f(np.array([[0.5, 0.5], [np.nan, 0.5], [5.0, 5.0]]))
    assert out[1] == 2.5 and out[2] == 2.5 and np.isfinite(out[0])
    grid = np.meshgrid(np.linspace(0, 1, 9), np.linspace(0, 1, 7))
    assert griddata(xy, smooth(xy), tuple(grid), method="natural").shape == (7, 9)
    line = np.column_stack([np.arange(4.0), np.arange(4.0)])
    assert np.isnan(NaturalNeighborInterpolator(line, np.arange(4.0))([[1.0, 1.0]])).all()
    # No data points at all: every query gets the fill value.
    for cls in (LinearNDInterpolator, NaturalNeighborInterpolator, NearestNDInterpolator):
        assert np.isnan(cls(np.empty((0, 2)), np.empty(0))([[0.5, 0.5]])).all()
    with pytest.raises(ValueError, match="values must have a row per data point"):
        NaturalNeighborInterpolator(xy, np.arange(5))
