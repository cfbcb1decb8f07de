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


def triangle_areas(points: NDArray[np.float64], simplices: IndexArray) -> NDArray[np.float64]:
    """Signed area of each triangle (positive for counter-clockwise ones)."""
    p = points[simplices]
    d1, d2 = p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]
    area: NDArray[np.float64] = 0.5 * (d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0])
    return area
