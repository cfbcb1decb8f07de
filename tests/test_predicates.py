"""orient2d and incircle: exact signs (checked with rational arithmetic) on random and on
adversarial input where the plain float expression is wrong; conventions, broadcasting, types."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

import pydelaunay as pdl
from conftest import exact_incircle, exact_orient, lattice_circle


def float_orient(a: np.ndarray, b: np.ndarray, c: np.ndarray) -> np.ndarray:
    """The textbook float expression: what exact predicates exist to replace."""
    det = (b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0])
    return np.sign(det)


def float_incircle(a: np.ndarray, b: np.ndarray, c: np.ndarray, d: np.ndarray) -> np.ndarray:
    (ax, ay), (bx, by), (cx, cy) = (a - d).T, (b - d).T, (c - d).T
    al, bl, cl = ax * ax + ay * ay, bx * bx + by * by, cx * cx + cy * cy
    det = ax * (by * cl - bl * cy) - ay * (bx * cl - bl * cx) + al * (bx * cy - by * cx)
    return np.sign(det)


def exact_signs(exact, *args: np.ndarray) -> np.ndarray:
    return np.array([exact(*row) for row in zip(*args)], dtype=np.int8)


# -- adversarial inputs -------------------------------------------------------------------------


def ulp_grid_near_line(x0: float, b: float, c: float, size: int = 32) -> tuple[np.ndarray, ...]:
    """Shewchuk's orientation test: a runs over a size x size grid of ulps at (x0, x0), and b
    and c lie on the line y = x."""
    i, j = np.meshgrid(np.arange(size), np.arange(size))
    u = np.spacing(x0)
    a = np.stack([x0 + i.ravel() * u, x0 + j.ravel() * u], axis=1)
    return a, np.full_like(a, b), np.full_like(a, c)


ORIENT_CASES = {
    "shewchuk": lambda: ulp_grid_near_line(0.5, 12.0, 24.0),
    "offset_1e15": lambda: ulp_grid_near_line(1e15, -3e15 + 0.5, 7e15),
    "tiny": lambda: tuple(p * 2.0**-1000 for p in ulp_grid_near_line(0.5, 12.0, 24.0)),
}


def lattice_circle_ulps(rng: np.random.Generator) -> tuple[np.ndarray, ...]:
    """Four points of one exact lattice circle, the fourth moved by -3..3 ulps per axis."""
    circle = lattice_circle()
    quads = np.array([rng.choice(len(circle), 4, replace=False) for _ in range(30)])
    k = np.arange(-3, 4)
    shift = np.stack(np.meshgrid(k, k), axis=-1).reshape(-1, 2)
    a, b, c, d = (np.repeat(circle[quads[:, r]], len(shift), axis=0) for r in range(4))
    d = d + np.tile(shift, (len(quads), 1)) * np.spacing(d)
    return a, b, c, d


def near_circle(rng: np.random.Generator, radius: float, center: float) -> tuple[np.ndarray, ...]:
    """Four rounded points of one circle each: nearly cocircular."""
    t = rng.uniform(0, 2 * np.pi, (1500, 4))
    p = np.stack([np.cos(t), np.sin(t)], axis=-1) * radius + center
    return tuple(p[:, r] for r in range(4))


INCIRCLE_CASES = {
    "lattice_circle_ulps": lattice_circle_ulps,
    "unit_circle": lambda rng: near_circle(rng, 1.0, 0.0),
    "offset_1e15": lambda rng: near_circle(rng, 1e15, 1e15),
}


@pytest.mark.parametrize("case", ORIENT_CASES.values(), ids=ORIENT_CASES.keys())
def test_orient2d_exact_where_floats_fail(case) -> None:
    a, b, c = case()
    expected = exact_signs(exact_orient, a, b, c)
    assert np.any(float_orient(a, b, c) != expected), "input not adversarial"
    assert set(expected.tolist()) == {-1, 0, 1}
    np.testing.assert_array_equal(pdl.orient2d(a, b, c), expected)


@pytest.mark.parametrize("case", INCIRCLE_CASES.values(), ids=INCIRCLE_CASES.keys())
def test_incircle_exact_where_floats_fail(case, rng: np.random.Generator) -> None:
    a, b, c, d = case(rng)
    expected = exact_signs(exact_incircle, a, b, c, d)
    assert np.any(float_incircle(a, b, c, d) != expected), "input not adversarial"
    np.testing.assert_array_equal(pdl.incircle(a, b, c, d), expected)


def test_incircle_exactly_cocircular_is_zero() -> None:
    circle = lattice_circle()
    rolled = [np.roll(circle, -r, axis=0) for r in (0, 5, 17, 30)]
    np.testing.assert_array_equal(pdl.incircle(*rolled), 0)
    np.testing.assert_array_equal(pdl.incircle(*(p + 1e15 for p in rolled)), 0)


def test_random_input_matches_rationals(rng: np.random.Generator) -> None:
    a, b, c, d = (rng.normal(size=(300, 2)) * 10.0 ** rng.integers(-5, 6, (300, 1)) for _ in "abcd")
    np.testing.assert_array_equal(pdl.orient2d(a, b, c), exact_signs(exact_orient, a, b, c))
    np.testing.assert_array_equal(pdl.incircle(a, b, c, d), exact_signs(exact_incircle, a, b, c, d))


coordinates = st.floats(
    min_value=-1e30, max_value=1e30, allow_nan=False, allow_infinity=False, allow_subnormal=True
)
points_strategy = arrays(np.float64, (4, 2), elements=coordinates | st.integers(-3, 3))


@settings(max_examples=300, deadline=None)
@given(points_strategy)
def test_predicates_match_rationals(p: np.ndarray) -> None:
    a, b, c, d = p
    assert pdl.orient2d(a, b, c) == exact_orient(a, b, c)
    assert pdl.incircle(a, b, c, d) == exact_incircle(a, b, c, d)


# -- conventions --------------------------------------------------------------------------------


def test_orientation_signs() -> None:
    assert pdl.orient2d([0, 0], [1, 0], [0, 1]) == 1  # counter-clockwise
    assert pdl.orient2d([0, 0], [0, 1], [1, 0]) == -1  # clockwise
    assert pdl.orient2d([0, 0], [1, 1], [3, 3]) == 0
    assert pdl.orient2d([0.1, 0.1], [0.2, 0.2], [0.3, 0.3]) == 0  # collinear as doubles


def test_incircle_signs() -> None:
    a, b, c = [0, 0], [2, 0], [0, 2]  # counter-clockwise; circle centre (1, 1)
    assert pdl.incircle(a, b, c, [1, 1]) == 1
    assert pdl.incircle(a, b, c, [3, 3]) == -1
    assert pdl.incircle(a, b, c, [2, 2]) == 0
    assert pdl.incircle(b, a, c, [1, 1]) == -1  # clockwise flips the sign
    assert pdl.incircle(b, a, c, [3, 3]) == 1


def test_permutation_symmetries(rng: np.random.Generator) -> None:
    a, b, c, d = (rng.random((500, 2)) for _ in "abcd")
    o, i = pdl.orient2d(a, b, c), pdl.incircle(a, b, c, d)
    np.testing.assert_array_equal(pdl.orient2d(b, c, a), o)
    np.testing.assert_array_equal(pdl.orient2d(b, a, c), -o)
    np.testing.assert_array_equal(pdl.incircle(c, a, b, d), i)
    np.testing.assert_array_equal(pdl.incircle(a, c, b, d), -i)
    # d inside the circle of a CCW triangle is inside whichever way it is written.
    np.testing.assert_array_equal(o * i, pdl.orient2d(b, a, c) * pdl.incircle(b, a, c, d))


# -- broadcasting and return types -------------------------------------------------------------


@pytest.mark.parametrize("single", range(4), ids=list("abcd"))
def test_single_point_broadcasts(single: int, rng: np.random.Generator) -> None:
    args = [rng.random((50, 2)) for _ in range(4)]
    one = [0.5, 0.25]
    args[single] = one
    tiled = [np.tile(one, (50, 1)) if k == single else p for k, p in enumerate(args)]
    got = pdl.incircle(*args)
    assert got.shape == (50,) and got.dtype == np.int8
    np.testing.assert_array_equal(got, pdl.incircle(*tiled))
    if single < 3:
        np.testing.assert_array_equal(pdl.orient2d(*args[:3]), pdl.orient2d(*tiled[:3]))


def test_single_points_give_python_int() -> None:
    for result in (
        pdl.orient2d([0, 0], [1, 0], [0, 1]),
        pdl.orient2d(np.zeros(2), (1.0, 0.0), np.array([0.0, 1.0])),
        pdl.incircle([0, 0], [1, 0], [0, 1], [0.5, 0.5]),
        pdl.incircle([0, 0], [1, 0], [0, 1], [5, 5]),
    ):
        assert type(result) is int and result in (-1, 0, 1)


def test_arrays_give_int8_arrays() -> None:
    one_row = pdl.orient2d([[0, 0]], [1, 0], [0, 1])
    assert isinstance(one_row, np.ndarray) and one_row.shape == (1,) and one_row.dtype == np.int8
    empty = pdl.incircle(np.empty((0, 2)), [0, 0], [1, 0], [0, 1])
    assert empty.shape == (0,) and empty.dtype == np.int8
    assert pdl.orient2d([[0, 0]] * 3, [[1, 0]] * 3, [[0, 1], [1, 1], [2, 0]]).tolist() == [1, 1, 0]


def test_mismatched_lengths_are_rejected() -> None:
    with pytest.raises(ValueError, match=r"same number of points.*a: \(3, 2\), b: \(4, 2\)"):
        pdl.orient2d(np.zeros((3, 2)), np.zeros((4, 2)), [0, 0])
    with pytest.raises(ValueError, match=r"same number of points.*d: \(2, 2\)"):
        pdl.incircle(np.zeros((3, 2)), [0, 0], [1, 1], np.zeros((2, 2)))


@pytest.mark.parametrize("name", "abcd")
def test_bad_single_point_names_its_argument(name: str) -> None:
    args = {k: [float(i), 0.0] for i, k in enumerate("abcd")}
    args[name] = [0.0, np.nan]
    with pytest.raises(ValueError, match=rf"^{name} has a non-finite coordinate \(nan\) at row 0"):
        pdl.incircle(*args.values())
