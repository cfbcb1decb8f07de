"""Validation of array arguments, done once before anything reaches the compiled core.

Every error is a ``ValueError`` that names the argument and, where one row is at fault, the
first bad row.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

__all__ = ["as_points"]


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
