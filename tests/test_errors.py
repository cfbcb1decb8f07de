"""Every error path: bad values and shapes raise ValueError naming the argument and the first
bad row (or the shape), for every entry point; read-only results refuse writes."""

from __future__ import annotations

import re
from collections.abc import Callable
from typing import Any

import numpy as np
import pytest

import pydelaunay as pdl
from conftest import assert_same_triangulation, grid


def _tri() -> pdl.Delaunay:
    return pdl.Delaunay(grid(4))


# Each entry point, with the name its error must give: the bad array goes in one argument, the
# others get a valid single point that broadcasts against it.
ENTRY_POINTS: dict[str, tuple[Callable[[Any], object], str]] = {
    "Delaunay": (pdl.Delaunay, "points"),
    "insert": (lambda x: _tri().insert(x), "points"),
    "find_simplex": (lambda x: _tri().find_simplex(x), "xi"),
    "nearest_vertex": (lambda x: _tri().nearest_vertex(x), "xi"),
    "orient2d_a": (lambda x: pdl.orient2d(x, [0, 0], [1, 0]), "a"),
    "orient2d_c": (lambda x: pdl.orient2d([0, 0], [1, 0], x), "c"),
    "incircle_b": (lambda x: pdl.incircle([0, 0], x, [1, 0], [0, 1]), "b"),
    "incircle_d": (lambda x: pdl.incircle([0, 0], [1, 0], [0, 1], x), "d"),
}
POINTS_LIKE = {k: v for k, v in ENTRY_POINTS.items() if v[1] != "xi"}


def with_row_3(bad_row: list[Any]) -> list[list[Any]]:
    rows: list[list[Any]] = [[float(i), float(i * i)] for i in range(5)]
    rows[3] = bad_row
    return rows


# bad row 3 -> what the message says about it
BAD_ROWS = {
    "nan": ([1.0, np.nan], r"has a non-finite coordinate \(nan\) at row 3"),
    "inf": ([np.inf, 1.0], r"has a non-finite coordinate \(inf\) at row 3"),
    "-inf": ([1.0, -np.inf], r"has a non-finite coordinate \(-inf\) at row 3"),
    "string": (["a", 1.0], r"must be a real-valued array .*got non-numeric .* at row 3"),
    "numeric string": (["1.5", 1.0], r"must be a real-valued array .*got non-numeric .* at row 3"),
    "None": ([None, 1.0], r"must be a real-valued array .*got non-numeric \(object\).* at row 3"),
    "complex": ([1.0, 2j], r"must be a real-valued array .*got complex values at row 3"),
    "ragged long": ([1.0, 2.0, 3.0], r"must be a real-valued array .*ragged.* at row 3"),
    "ragged short": ([1.0], r"must be a real-valued array .*ragged.* at row 3"),
}


@pytest.mark.parametrize("bad_row, message", BAD_ROWS.values(), ids=BAD_ROWS.keys())
@pytest.mark.parametrize("call, name", ENTRY_POINTS.values(), ids=ENTRY_POINTS.keys())
def test_bad_row_is_named(call, name: str, bad_row: list[Any], message: str) -> None:
    with pytest.raises(ValueError, match=rf"^{name} {message}"):
        call(with_row_3(bad_row))


@pytest.mark.parametrize("call, name", ENTRY_POINTS.values(), ids=ENTRY_POINTS.keys())
def test_non_finite_array_row_is_named(call, name: str) -> None:
    x = np.zeros((10, 2))
    x[7, 1], x[8, 0] = np.inf, np.nan
    with pytest.raises(ValueError, match=rf"^{name} has a non-finite coordinate \(inf\) at row 7"):
        call(x)


# Shapes that no entry point accepts: the message names the argument and the shape.
BAD_SHAPES = [(5, 3), (3,), (1, 1), (), (4, 1)]


@pytest.mark.parametrize("shape", BAD_SHAPES, ids=str)
@pytest.mark.parametrize("call, name", ENTRY_POINTS.values(), ids=ENTRY_POINTS.keys())
def test_wrong_shape_is_named(call, name: str, shape: tuple[int, ...]) -> None:
    expected = r"\(\.\.\., 2\)" if name == "xi" else r"\(n, 2\)"
    got = re.escape(f"got shape {shape}")
    with pytest.raises(ValueError, match=rf"^{name} must have shape {expected}, {got}"):
        call(np.ones(shape))


@pytest.mark.parametrize("call, name", POINTS_LIKE.values(), ids=POINTS_LIKE.keys())
def test_points_must_be_two_dimensional(call, name: str) -> None:
    # A valid batch of queries (xi is (..., 2)), but not a set of points.
    message = rf"^{name} must have shape \(n, 2\), got shape \(2, 2, 2\)"
    with pytest.raises(ValueError, match=message):
        call(np.ones((2, 2, 2)))


ZERO_SIZE = {k: ENTRY_POINTS[k] for k in ("Delaunay", "insert", "find_simplex", "orient2d_a")}


@pytest.mark.parametrize("shape", [(5, 0), (0, 3)], ids=str)
@pytest.mark.parametrize("call, name", ZERO_SIZE.values(), ids=ZERO_SIZE.keys())
def test_zero_size_wrong_shape_is_refused(call, name: str, shape: tuple[int, ...]) -> None:
    # Only (0, 2) and [] are empty point sets: five rows of no coordinates are not, nor is an
    # empty set of 3-D points (xi already refuses both).
    with pytest.raises(ValueError, match=rf"^{name} must have shape .*{re.escape(str(shape))}"):
        call(np.ones(shape))


def test_queries_accept_any_leading_shape() -> None:
    assert _tri().find_simplex(np.full((2, 3, 2), 1.5)).shape == (2, 3)
    assert _tri().nearest_vertex(np.full((2, 3, 2), 1.5)).shape == (2, 3)
    with pytest.raises(ValueError, match=r"^xi must have shape \(\.\.\., 2\), got shape \(0, 3\)"):
        _tri().find_simplex(np.ones((0, 3)))


@pytest.mark.parametrize(
    "bad", [with_row_3([np.nan, 0.0]), np.ones((5, 3)), with_row_3(["x", 0])], ids=str
)
def test_failed_insert_changes_nothing(bad: Any) -> None:
    tri, untouched = _tri(), _tri()
    with pytest.raises(ValueError, match=r"^points "):
        tri.insert(bad)
    assert_same_triangulation(tri, untouched)
    np.testing.assert_array_equal(tri.nearest_vertex(tri.points), untouched.vertex_of_point)


def test_cgal_error_is_a_runtime_error() -> None:
    assert issubclass(pdl.CGALError, RuntimeError)
    assert "CGALError" in pdl.__all__


# -- read-only results --------------------------------------------------------------------------

ARRAYS = [
    "points",
    "simplices",
    "neighbors",
    "edges",
    "convex_hull",
    "hull_vertices",
    "vertex_of_point",
    "vertices",
    "vertex_to_simplex",
    "circumcenters",
]
SHAPES = {"dimension 2": _tri, "dimension 1": lambda: pdl.Delaunay([[0, 0], [1, 1], [3, 3]])}


@pytest.mark.parametrize("make", SHAPES.values(), ids=SHAPES.keys())
@pytest.mark.parametrize("name", ARRAYS)
def test_arrays_are_read_only(make: Callable[[], pdl.Delaunay], name: str) -> None:
    tri = make()
    array = getattr(tri, name)
    with pytest.raises(ValueError, match="read-only"):
        array[...] = 0
    with pytest.raises(AttributeError):
        setattr(tri, name, np.zeros_like(array))


def test_vertex_neighbor_vertices_are_read_only() -> None:
    for array in _tri().vertex_neighbor_vertices:
        with pytest.raises(ValueError, match="read-only"):
            array[...] = 0
