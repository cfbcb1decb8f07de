"""Exact orientation and in-circle predicates (CGAL's filtered exact arithmetic).

These are the two tests the course notes build Delaunay triangulations on: on the lifting map
``p -> (x, y, x^2 + y^2)``, ``incircle`` is the orientation of four lifted points.
"""

from __future__ import annotations

from typing import Any, Union

import numpy as np
from numpy.typing import NDArray

from . import _core
from ._validation import as_points

__all__ = ["incircle", "orient2d"]

Signs = Union[int, NDArray[np.int8]]


def _broadcast(names: str, args: tuple[Any, ...]) -> tuple[list[NDArray[np.float64]], bool]:
    """Validate each argument as one point (2,) or many (k, 2) and broadcast them together."""
    arrays, single = [], []
    for name, arg in zip(names, args):
        try:
            one = np.shape(arg) == (2,)
        except ValueError:  # ragged: as_points reports it
            one = False
        single.append(one)
        arrays.append(as_points([arg] if one else arg, name))
    lengths = {len(a) for a in arrays} - {1}
    if len(lengths) > 1:
        shapes = ", ".join(f"{n}: {a.shape}" for n, a in zip(names, arrays))
        raise ValueError(f"arguments must have the same number of points, or one each ({shapes})")
    k = lengths.pop() if lengths else 1
    return [np.ascontiguousarray(np.broadcast_to(a, (k, 2))) for a in arrays], all(single)


def _result(signs: NDArray[np.int8], scalar: bool) -> Signs:
    return int(signs[0]) if scalar else signs


def orient2d(a: Any, b: Any, c: Any) -> Signs:
    """Exact orientation of the triangle ``(a, b, c)``.

    Parameters
    ----------
    a, b, c : array_like, shape (2,) or (k, 2)
        Points; a single point broadcasts against arrays of points.

    Returns
    -------
    int or ndarray of int8, shape (k,)
        +1 if counter-clockwise (c left of the directed line ab), -1 if clockwise, 0 if collinear.
        A plain ``int`` when all three arguments are single points.

    Examples
    --------
    >>> orient2d([0, 0], [1, 0], [0, 1])
    1
    >>> orient2d([0.1, 0.1], [0.2, 0.2], [0.3, 0.3])  # collinear, exactly
    0
    """
    (pa, pb, pc), scalar = _broadcast("abc", (a, b, c))
    return _result(_core.orient2d(pa, pb, pc), scalar)


def incircle(a: Any, b: Any, c: Any, d: Any) -> Signs:
    """Exact position of ``d`` against the circle through ``a, b, c``.

    Returns +1 if ``d`` is inside the circle and ``a, b, c`` are counter-clockwise, -1 if it is
    outside, 0 if the four points are cocircular; the sign flips when ``a, b, c`` are clockwise
    (Shewchuk's convention).

    Examples
    --------
    >>> incircle([0, 0], [1, 0], [0, 1], [0.5, 0.5])
    1
    >>> incircle([0, 0], [1, 0], [0, 1], [1, 1])  # the four corners of a square
    0
    """
    (pa, pb, pc, pd), scalar = _broadcast("abcd", (a, b, c, d))
    return _result(_core.incircle(pa, pb, pc, pd), scalar)
