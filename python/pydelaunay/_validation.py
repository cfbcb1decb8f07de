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


# -- pickled states ----------------------------------------------------------------------------
#
# An unpickled object is rebuilt from its state: a tampered one must fail here, with a message
# naming the field and its first bad row, rather than reach the compiled core.


def state_field(state: Any, name: str) -> Any:
    """``state[name]``, for a state that must be a dict holding it."""
    if not isinstance(state, dict):
        raise TypeError(f"pickled state must be a dict, got {type(state).__name__}")
    try:
        return state[name]
    except KeyError:
        raise ValueError(f"pickled state has no field {name!r}") from None


def as_int(x: Any, name: str, low: int = 0) -> int:
    """``x`` as a Python int of at least ``low`` (bools refused)."""
    if isinstance(x, bool) or not isinstance(x, (int, np.integer)):
        raise TypeError(f"{name} must be an integer, got {type(x).__name__}")
    if x < low:
        raise ValueError(f"{name} must be at least {low}, got {x}")
    return int(x)


def _first_row(bad: NDArray[np.bool_]) -> int:
    return int(np.flatnonzero(bad.reshape(len(bad), -1).any(axis=1))[0])


def as_index_array(
    x: Any,
    name: str,
    width: int | None,
    low: int | NDArray[np.int64] = 0,
    high: int | NDArray[np.int64] | None = None,
    dtype: type[np.integer[Any]] = np.int32,
) -> NDArray[Any]:
    """``x`` as a C-contiguous integer array of shape (r,) (``width`` None) or (r, width) whose
    row i lies in ``[low[i], high[i])`` (bounds per row, or one for all)."""
    raw = np.asarray(x)
    if raw.dtype.kind not in "iu":
        raise TypeError(f"{name} must be an integer array, got {raw.dtype} values")
    shape = "(r,)" if width is None else f"(r, {width})"
    if raw.ndim != (1 if width is None else 2) or (width is not None and raw.shape[1] != width):
        raise ValueError(f"{name} must have shape {shape}, got shape {raw.shape}")
    info = np.iinfo(dtype)
    if raw.size and (raw.min() < info.min or raw.max() > info.max):
        raise ValueError(f"{name} has a value beyond {dtype.__name__}")
    values = np.ascontiguousarray(raw, dtype=dtype)
    lo = np.asarray(low) if width is None else np.asarray(low).reshape(-1, 1)
    bad = values < lo
    if high is not None:
        hi = np.asarray(high) if width is None else np.asarray(high).reshape(-1, 1)
        bad |= values >= hi
    if bad.any():
        row = _first_row(bad)
        raise ValueError(f"{name} has an index out of range ({values[row].tolist()}) at row {row}")
    return values


def as_offsets(
    x: Any, name: str, rows: int | None = None, total: int | None = None
) -> NDArray[Any]:
    """``x`` as int64 offsets of ``rows`` + 1 entries, from 0, not decreasing, ending at
    ``total`` (the length of the ragged array they cut)."""
    off = as_index_array(x, name, None, dtype=np.int64)
    if len(off) < 1 or (rows is not None and len(off) != rows + 1):
        want = "at least 1" if rows is None else str(rows + 1)
        raise ValueError(f"{name} must have {want} entries, got {len(off)}")
    down = np.flatnonzero(np.diff(off) < 0)
    if len(down):
        raise ValueError(f"{name} must not decrease, but does at row {int(down[0]) + 1}")
    if off[0] != 0 or (total is not None and off[-1] != total):
        end = "" if total is None else f" and end at {total}"
        raise ValueError(f"{name} must start at 0{end}, got {off[0]} .. {off[-1]}")
    return off


def as_flags(x: Any, name: str, shape: tuple[int, ...]) -> NDArray[np.bool_]:
    """``x`` as a C-contiguous bool array of this shape."""
    raw = np.asarray(x)
    if raw.dtype != np.bool_:
        raise TypeError(f"{name} must be a bool array, got {raw.dtype} values")
    if raw.shape != shape:
        raise ValueError(f"{name} must have shape {shape}, got shape {raw.shape}")
    return np.ascontiguousarray(raw)


def check_triangles(
    simplices: NDArray[np.int32], neighbors: NDArray[np.int32], name: str = "simplices"
) -> None:
    """Raise unless each triangle has three different corners and ``neighbors`` pairs up: the
    triangle across each edge holds that edge, the other way round, and has this one across
    it. The compiled helpers
    walk the triangles by these two arrays, trusting both; the index ranges are checked
    already."""
    s, nb = simplices, neighbors
    same = (s[:, 0] == s[:, 1]) | (s[:, 1] == s[:, 2]) | (s[:, 0] == s[:, 2])
    if same.any():
        raise ValueError(f"{name} has a triangle with a repeated corner at row {_first_row(same)}")
    j, i = np.nonzero(nb >= 0)
    j = j.astype(np.int32)
    other = nb[j, i]
    # Where this triangle is across from the other, the edge runs the other way round there
    # (both counter-clockwise): the other's next corners are this one's b then a.
    k = np.argmax(nb[other] == j[:, None], axis=1)
    bad = (
        (nb[other, k] != j)
        | (s[other, (k + 1) % 3] != s[j, (i + 2) % 3])
        | (s[other, (k + 2) % 3] != s[j, (i + 1) % 3])
    )
    if bad.any():
        row = int(j[np.argmax(bad)])
        raise ValueError(
            f"neighbors does not match {name} at row {row} (the triangle across an edge must "
            "share it and have this one across it)"
        )
