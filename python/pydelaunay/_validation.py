"""Validation of array arguments, done once before anything reaches the compiled core.

Every error is a ``ValueError`` that names the argument and, where one row is at fault, the
first bad row.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

__all__ = ["as_points", "as_segments"]


def _first_bad_row(raw: Any) -> int | None:
    """Index of the first row of ``raw`` that is not a pair of real numbers, if it has rows."""
    try:
        rows = list(raw)
    except TypeError:
        return None
    for i, row in enumerate(rows):
        try:
            values = np.asarray(row)
            if values.dtype.kind not in "biuf" or values.shape != (2,):
                return i
        except (TypeError, ValueError):
            return i
    return None


def _non_numeric(name: str, raw: Any, detail: str) -> ValueError:
    row = _first_bad_row(raw)
    where = f" at row {row}" if row is not None else ""
    return ValueError(f"{name} must be a real-valued array of shape (n, 2); {detail}{where}")


def as_points(x: Any, name: str = "points") -> NDArray[np.float64]:
    """Return ``x`` as a C-contiguous float64 array of shape (n, 2) with finite coordinates.

    An empty input gives shape (0, 2). The result is ``x`` itself when it already qualifies.

    Examples
    --------
    >>> as_points([[0, 0], [1, 0.5]]).dtype
    dtype('float64')
    >>> as_points([[0, 0], [1, float("nan")]])
    Traceback (most recent call last):
        ...
    ValueError: points has a non-finite coordinate (nan) at row 1
    """
    try:
        raw = np.asarray(x)
    except (TypeError, ValueError) as exc:  # ragged nested sequences
        raise _non_numeric(name, x, f"got a ragged sequence ({exc})") from None
    if raw.dtype.kind not in "biuf":
        kind = "complex" if raw.dtype.kind == "c" else f"non-numeric ({raw.dtype})"
        raise _non_numeric(name, x, f"got {kind} values")
    if raw.shape == (0,):  # an empty sequence: no points
        return np.empty((0, 2), dtype=np.float64)
    if raw.ndim != 2 or raw.shape[1] != 2:
        raise ValueError(f"{name} must have shape (n, 2), got shape {raw.shape}")
    points = np.ascontiguousarray(raw, dtype=np.float64)
    if not np.isfinite(points).all():
        row = int(np.argmin(np.isfinite(points).all(axis=1)))
        bad = points[row][~np.isfinite(points[row])][0]
        raise ValueError(f"{name} has a non-finite coordinate ({bad}) at row {row}")
    return points


def as_segments(x: Any, points: NDArray[np.float64], name: str = "segments") -> NDArray[np.int32]:
    """Return segments as a C-contiguous int32 array of shape (s, 2) of valid point indices.

    ``None`` or an empty sequence gives shape (0, 2). A segment must join two different
    points: equal indices or equal coordinates are an error.

    Examples
    --------
    >>> pts = as_points([[0, 0], [1, 0], [1, 1]])
    >>> as_segments([[0, 1], [1, 2]], pts).tolist()
    [[0, 1], [1, 2]]
    >>> as_segments([[0, 3]], pts)
    Traceback (most recent call last):
        ...
    ValueError: segments has an index out of range (3, for 3 points) at row 0
    """
    if x is None:
        return np.empty((0, 2), dtype=np.int32)
    try:
        raw = np.asarray(x)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name} must be an integer array of shape (s, 2): {exc}") from None
    if raw.shape == (0,):
        return np.empty((0, 2), dtype=np.int32)
    if raw.ndim != 2 or raw.shape[1] != 2:
        raise ValueError(f"{name} must have shape (s, 2), got shape {raw.shape}")
    if raw.dtype.kind not in "iu":
        if raw.dtype.kind == "f" and np.all(np.isfinite(raw)) and np.all(raw == np.round(raw)):
            raw = raw.astype(np.int64)
        else:
            raise ValueError(f"{name} must hold integer point indices, got {raw.dtype} values")
    # The row search only when min and max say there is one to find.
    if raw.size and (raw.min() < 0 or raw.max() >= len(points)):
        bad = np.flatnonzero(((raw < 0) | (raw >= len(points))).any(axis=1))
        row = int(bad[0])
        value = raw[row][(raw[row] < 0) | (raw[row] >= len(points))][0]
        raise ValueError(
            f"{name} has an index out of range ({value}, for {len(points)} points) at row {row}"
        )
    segs = np.ascontiguousarray(raw, dtype=np.int32)
    same = np.flatnonzero((points[segs[:, 0]] == points[segs[:, 1]]).all(axis=1))
    if len(same):
        row = int(same[0])
        raise ValueError(
            f"{name} has a zero-length segment at row {row} (points {segs[row, 0]} and "
            f"{segs[row, 1]} coincide)"
        )
    return segs
