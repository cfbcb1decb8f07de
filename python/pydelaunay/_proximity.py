"""What the proximity modules share: a triangulation from points or a Delaunay object, its graph
and duplicate groups in compressed rows, and coordinates scaled for squared distances."""

from __future__ import annotations

import contextlib
import math
from collections.abc import Iterator
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ._arrays import IndexArray, _frozen
from .delaunay import Delaunay

__all__ = [
    "bounds",
    "duplicate_groups",
    "point_bounds",
    "reading",
    "scale_factor",
    "scaled",
    "triangulation",
]


def triangulation(points: Any) -> Delaunay:
    """A snapshot of ``points`` when it is a :class:`Delaunay` (its arrays as they are now,
    unchanged by another thread's insert() while the caller reads them), else the
    triangulation of ``points``."""
    return points._snapshot() if isinstance(points, Delaunay) else Delaunay(points)


@contextlib.contextmanager
def reading(points: Any) -> Iterator[Delaunay]:
    """As :func:`triangulation`, with insert() on a given :class:`Delaunay` held off until the
    block ends, for readers that query its core too (a query must see the snapshot's state)."""
    if isinstance(points, Delaunay):
        with points._reading() as snapshot:
            yield snapshot
    else:
        yield Delaunay(points)


def duplicate_groups(tri: Delaunay) -> tuple[IndexArray, IndexArray]:
    """The points at each kept vertex's position, in compressed rows over all point indices.

    Row v lists, ascending, the points whose ``vertex_of_point`` is v (v first); rows of points
    that are not kept are empty.
    """
    return tri._cached("duplicate_groups", lambda t: _compute_groups(t.vertex_of_point))


def _compute_groups(vertex_of_point: IndexArray) -> tuple[IndexArray, IndexArray]:
    n = len(vertex_of_point)
    identity = np.arange(n, dtype=np.int32)
    if np.array_equal(vertex_of_point, identity):
        order = identity
    else:
        order = np.argsort(vertex_of_point, kind="stable").astype(np.int32)
    indptr = np.zeros(n + 1, dtype=np.int32)
    np.cumsum(np.bincount(vertex_of_point, minlength=n), out=indptr[1:])
    return _frozen(indptr), _frozen(order)


Box = tuple[NDArray[np.float64], NDArray[np.float64]]  # (lowest x, y), (highest x, y)


def bounds(points: NDArray[np.float64]) -> Box | None:
    """The bounding box of ``points``, None for no points."""
    return (points.min(axis=0), points.max(axis=0)) if len(points) else None


def point_bounds(tri: Delaunay) -> Box | None:
    """The bounding box of the triangulation's points, cached."""
    return tri._cached("bounds", lambda t: bounds(t.points))


def scale_factor(*boxes: Box | None) -> float:
    """A power of two that brings the common extent of ``boxes`` near 1, or 1 if it is safe.

    Multiplying by a power of two is exact, so distances keep their order; in those units
    squared distances neither overflow (coordinates near 1e300) nor underflow (1e-300). Within
    2**-100 to 2**100 no scaling is needed, and none is done: a factor below 1 would round
    subnormal coordinates.
    """
    filled = [box for box in boxes if box is not None]
    if not filled:
        return 1.0
    lo = np.min([box[0] for box in filled], axis=0)
    hi = np.max([box[1] for box in filled], axis=0)
    # Half the difference: it cannot overflow even between -1.8e308 and 1.8e308.
    extent = float(np.max(0.5 * hi - 0.5 * lo))
    if extent == 0.0 or (2.0**-100 < extent < 2.0**100 and max(-lo.min(), hi.max()) < 2.0**150):
        return 1.0
    # Bounded so that the factor itself stays finite for subnormal extents.
    return math.ldexp(1.0, -min(max(math.frexp(extent)[1], -1020), 1020))


def scaled(tri: Delaunay, *others: NDArray[np.float64]) -> tuple[float, NDArray[np.float64]]:
    """A factor from :func:`scale_factor` for the points and ``others``, and the points times it.

    The points' own scaling is cached on the triangulation (the points themselves for 1).
    """
    own: tuple[float, NDArray[np.float64]] = tri._cached("scaled_points", _scale)
    if not others:
        return own
    factor = scale_factor(point_bounds(tri), *(bounds(o) for o in others))
    return (factor, own[1]) if factor == own[0] else (factor, tri.points * factor)


def _scale(tri: Delaunay) -> tuple[float, NDArray[np.float64]]:
    factor = scale_factor(point_bounds(tri))
    return factor, tri.points if factor == 1.0 else _frozen(tri.points * factor)
