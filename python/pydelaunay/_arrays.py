"""Arrays shared by every topic: read-only results, index arrays, query points, triangle areas."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ._validation import as_points

IndexArray = NDArray[np.int32]
OffsetArray = NDArray[np.int64]


def _frozen(a: NDArray[Any]) -> NDArray[Any]:
    """``a`` made read-only (results are shared between objects, never modified)."""
    a.flags.writeable = False
    return a


def all_finite(a: NDArray[np.float64]) -> bool:
    """Whether a sum of ``a`` is finite: True proves every value finite, at a fraction of a
    per-row check's cost. False (a non-finite value, or a sum that overflows) sends the caller
    on to its per-row check, so numpy need not warn about the overflow."""
    with np.errstate(over="ignore", invalid="ignore"):
        return math.isfinite(float(a.sum()))


def _query_points(xi: Any) -> tuple[NDArray[np.float64], tuple[int, ...]]:
    """Query points ``xi`` of shape (..., 2) as validated (q, 2) points, and the shape (...)."""
    try:
        shape: tuple[int, ...] | None = np.shape(xi)
    except ValueError:
        shape = None  # ragged: as_points names the bad row
    if shape == (0,):
        shape = (0, 2)
    if shape is not None and (len(shape) == 0 or shape[-1] != 2):
        raise ValueError(f"xi must have shape (..., 2), got shape {shape}")
    flat = as_points(xi if shape is None or len(shape) == 2 else np.reshape(xi, (-1, 2)), "xi")
    return flat, (len(flat),) if shape is None else shape[:-1]


def _scaled_to_unit(v: NDArray[np.float64], axes: tuple[int, ...]) -> NDArray[np.float64]:
    """``v`` times a power of two per slice (exact), so that its largest entry is in [0.5, 1)."""
    big = np.abs(v).max(axis=axes, keepdims=True)
    _, exponent = np.frexp(np.where(big > 0, big, 1.0))
    return np.ldexp(v, -exponent)


def triangle_angles(points: NDArray[np.float64], simplices: IndexArray) -> NDArray[np.float64]:
    """Interior angles in degrees, shape (m, 3), at each triangle's vertices in order.

    The same at every scale: each triangle, and then each pair of edge vectors, is scaled by
    a power of two to entries near 1 (exactly) before the products, which would otherwise
    underflow to 0 for a triangle of size 1e-200 and overflow to inf at 1e200.
    """
    p = _scaled_to_unit(points[simplices], (1, 2))
    out = np.empty((len(p), 3))
    for i in range(3):
        uv = _scaled_to_unit(
            np.stack([p[:, (i + 1) % 3] - p[:, i], p[:, (i + 2) % 3] - p[:, i]], axis=1), (1, 2)
        )
        u, v = uv[:, 0], uv[:, 1]
        cross = u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0]
        out[:, i] = np.degrees(np.arctan2(np.abs(cross), (u * v).sum(axis=1)))
    return out


def triangle_areas(points: NDArray[np.float64], simplices: IndexArray) -> NDArray[np.float64]:
    """Signed area of each triangle (positive for counter-clockwise ones)."""
    p = points[simplices]
    d1, d2 = p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]
    area: NDArray[np.float64] = 0.5 * (d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0])
    return area
