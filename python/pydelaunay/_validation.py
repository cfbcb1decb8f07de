"""Validation of arguments, done once before anything reaches the compiled core.

Every error is a ``ValueError`` (or, for an argument of the wrong type, an
:class:`ArgumentTypeError`, both a ``TypeError`` and a ``ValueError``) that names the argument
and, where one row is at fault, the first bad row.

Points are converted to float64. Integers beyond 2**53 are rounded on the way; where that makes
two different input points one (so that one of them would silently disappear as a duplicate),
the conversion refuses, naming both rows. Options each have one checker here: a count
(:func:`as_count`), a positive bound (:func:`as_bound`), a real number (:func:`as_real`) and a
worker count (:func:`as_workers`).
"""

from __future__ import annotations

import math
import numbers
import operator
from typing import Any

import numpy as np
from numpy.typing import NDArray

__all__ = [
    "MAX_WORKERS",
    "ArgumentTypeError",
    "as_attributes",
    "as_bound",
    "as_count",
    "as_indices",
    "as_markers",
    "as_points",
    "as_real",
    "as_regions",
    "as_segments",
    "as_workers",
    "check_exact_conversion",
]

#: The most threads a batch may be asked for (beyond it, a ValueError: a thread costs memory).
MAX_WORKERS = 1024

#: Counts (``max_points``, ``chunk_size``...) must fit the core's 64-bit integers.
MAX_COUNT = 2**63 - 1


class ArgumentTypeError(TypeError, ValueError):
    """An argument of the wrong type: a TypeError, and a ValueError like every other bad
    argument (so either ``except`` catches it)."""


# -- options ------------------------------------------------------------------------------


def _shown(value: Any) -> str:
    """``value`` as an error message shows it: briefly, with its type when that is the fault."""
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def as_count(
    value: Any, name: str, *, minimum: int = 0, maximum: int = MAX_COUNT, what: str = ""
) -> int:
    """``value`` as an int in [minimum, maximum]: an integer (not a bool, not a float).

    Examples
    --------
    >>> as_count(3, "lloyd_iterations")
    3
    >>> as_count(1.5, "lloyd_iterations")
    Traceback (most recent call last):
        ...
    pydelaunay._validation.ArgumentTypeError: lloyd_iterations must be an integer, got 1.5 (float)
    """
    if isinstance(value, (bool, np.bool_)):
        raise ArgumentTypeError(f"{name} must be an integer, got {value!r}")
    try:
        count = operator.index(value)
    except TypeError:
        raise ArgumentTypeError(
            f"{name} must be an integer, got {_shown(value)} ({type(value).__name__})"
        ) from None
    if count < minimum:
        raise ValueError(what or f"{name} must be >= {minimum}, got {count}")
    if count > maximum:
        raise ValueError(f"{name} must be at most {maximum}, got {count}")
    return count


def as_real(value: Any, name: str) -> float:
    """``value`` as a float: a real number (an int, a float, a numpy scalar; not a bool, not a
    string). NaN and infinities pass: the caller's range check words them."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (numbers.Real, np.number)):
        raise ArgumentTypeError(
            f"{name} must be a real number, got {_shown(value)} ({type(value).__name__})"
        )
    try:
        return float(value)
    except (OverflowError, TypeError, ValueError):  # an int beyond the doubles; np.complex
        raise ValueError(f"{name} must be a finite real number, got {_shown(value)}") from None


def as_bound(value: Any, name: str) -> float | None:
    """``value`` as a positive finite float, or None for no bound.

    Examples
    --------
    >>> as_bound(None, "max_area") is None, as_bound(2, "max_area")
    (True, 2.0)
    >>> as_bound(float("inf"), "max_edge")
    Traceback (most recent call last):
        ...
    ValueError: max_edge must be a positive finite number, got inf
    """
    if value is None:
        return None
    bound = as_real(value, name)
    if not (math.isfinite(bound) and bound > 0):
        raise ValueError(f"{name} must be a positive finite number, got {_shown(value)}")
    return bound


def as_workers(value: Any) -> int:
    """A worker (thread) count for the core: None is 0 (every core), else 1..MAX_WORKERS."""
    if value is None:
        return 0
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)):
        raise ArgumentTypeError(f"workers must be a positive integer or None, got {_shown(value)}")
    if value < 1:
        raise ValueError(f"workers must be a positive integer or None, got {value!r}")
    if value > MAX_WORKERS:
        raise ValueError(f"workers must be at most {MAX_WORKERS} (threads), got {value!r}")
    return int(value)


# -- points -------------------------------------------------------------------------------


def _first_bad_row(raw: Any) -> int | None:
    """Index of the first row of ``raw`` that is not a pair of real numbers, if it has rows."""
    try:
        rows = list(raw)
    except TypeError:
        return None
    for i, row in enumerate(rows):
        try:
            given = np.asarray(row)
            values = _numeric_objects(given) if given.dtype.kind == "O" else given
            if values is None or values.dtype.kind not in "biuf" or values.shape != (2,):
                return i
        except (TypeError, ValueError):
            return i
    return None


def _non_numeric(name: str, raw: Any, detail: str) -> ValueError:
    row = _first_bad_row(raw)
    where = f" at row {row}" if row is not None else ""
    return ValueError(f"{name} must be a real-valued array of shape (n, 2); {detail}{where}")


def _is_real(v: Any) -> bool:
    """Whether ``v`` is a real number (Python's, numpy's, Fraction, Decimal; not a string,
    not complex, not None)."""
    if isinstance(v, (numbers.Real, np.integer, np.floating)):
        return True
    return isinstance(v, numbers.Number) and not isinstance(v, numbers.Complex)  # Decimal


def _numeric_objects(raw: NDArray[Any]) -> NDArray[Any] | None:
    """An object array of real numbers as float64 (None if it holds anything else)."""
    if not all(_is_real(v) for v in raw.flat):
        return None
    try:
        with np.errstate(over="ignore", invalid="ignore"):
            return np.array([float(v) for v in raw.flat], dtype=np.float64).reshape(raw.shape)
    except OverflowError:  # an int beyond the doubles: inf, which the finiteness check words
        return np.array(
            [float(v) if abs(v) < 2**1024 else math.copysign(math.inf, v) for v in raw.flat],
            dtype=np.float64,
        ).reshape(raw.shape)


def _point_geometries(x: Any, name: str) -> Any:
    """Coordinates of shapely points, or of the points of a GeoSeries / GeoDataFrame (by their
    ``geometry``); other geometries are an error naming their type. Anything else: ``x``."""
    if isinstance(getattr(x, "geom_type", None), str):  # one shapely geometry
        if x.geom_type not in ("Point", "MultiPoint"):
            raise ArgumentTypeError(
                f"{name} must be points (array_like (n, 2), a shapely Point or MultiPoint), "
                f"not a shapely {x.geom_type}"
            )
        parts = list(x.geoms) if x.geom_type == "MultiPoint" else [x]
        return _points_of(np.array(parts, dtype=object), name)
    geometry = getattr(x, "geometry", None)  # a GeoSeries or GeoDataFrame
    if geometry is not None and not isinstance(geometry, str) and hasattr(geometry, "__len__"):
        return _points_of(np.array(list(geometry), dtype=object), name)
    return x


def _points_of(geoms: NDArray[Any], name: str) -> NDArray[np.float64]:
    """Coordinates of a 1-D object array of shapely Points; others named by row and type."""
    rows = np.empty((len(geoms), 2), dtype=np.float64)
    for i, g in enumerate(geoms):
        if getattr(g, "geom_type", None) != "Point":
            kind = f"a shapely {g.geom_type}" if hasattr(g, "geom_type") else type(g).__name__
            raise ArgumentTypeError(f"{name} must hold shapely Points, got {kind} at row {i}")
        if g.is_empty:
            raise ValueError(f"{name} has an empty Point at row {i}")
        rows[i] = (g.x, g.y)
    return rows


def check_exact_conversion(raw: NDArray[Any], points: NDArray[np.float64], name: str) -> None:
    """Refuse if converting ``raw`` (integers, or numbers as objects) to ``points`` (float64)
    made two different input points equal: ValueError naming both rows. Integers within
    2**53 convert exactly, so this costs one comparison of the extremes then."""
    kind = raw.dtype.kind
    if kind in "iu" and raw.dtype.itemsize >= 8 and raw.size:
        if -(2**53) <= int(raw.min()) and int(raw.max()) <= 2**53:
            return
        # Exact where the float converts back to the same integer (below 2**63 / 2**64).
        top = float(2**63 if kind == "i" else 2**64)
        fits = points < top
        back = np.where(fits, points, 0).astype(raw.dtype)
        inexact = ~fits | (back != raw)
    elif kind == "O" and raw.size:
        # Python compares ints, Fractions and Decimals with floats exactly.
        inexact = np.array([v != f for v, f in zip(raw.flat, points.ravel().tolist())])
        inexact = inexact.reshape(raw.shape)
    else:
        return
    rows_inexact = np.flatnonzero(inexact.any(axis=1))
    if not len(rows_inexact):
        return
    _, group, counts = np.unique(points, axis=0, return_inverse=True, return_counts=True)
    group = group.ravel()
    shared = np.unique(group[rows_inexact][counts[group[rows_inexact]] > 1])
    for g in shared.tolist():
        rows = np.flatnonzero(group == g)
        values = [tuple(raw[r].tolist()) for r in rows]
        first = next((j for j in range(1, len(rows)) if values[j] != values[0]), None)
        if first is None:  # all the same input point: a duplicate anyway
            continue
        raise ValueError(
            f"{name} rows {rows[0]} and {rows[first]} are different points "
            f"({values[0][0]}, {values[0][1]} and {values[first][0]}, {values[first][1]}) "
            "that are equal as float64 (integers beyond 2**53 are rounded): subtract a common "
            "offset first, or round them yourself"
        )


def as_points(x: Any, name: str = "points") -> NDArray[np.float64]:
    """Return ``x`` as a C-contiguous float64 array of shape (n, 2) with finite coordinates.

    An empty input gives shape (0, 2). The result is ``x`` itself when it already qualifies.
    ``x`` may also be an object array of real numbers, shapely Points (one, a MultiPoint, or
    an array of them) or a GeoSeries / GeoDataFrame of Points.

    Examples
    --------
    >>> as_points([[0, 0], [1, 0.5]]).dtype
    dtype('float64')
    >>> as_points([[0, 0], [1, float("nan")]])
    Traceback (most recent call last):
        ...
    ValueError: points has a non-finite coordinate (nan) at row 1
    >>> as_points([[2**60, 0], [2**60 + 1, 0]])  # doctest: +ELLIPSIS
    Traceback (most recent call last):
        ...
    ValueError: points rows 0 and 1 are different points (...) that are equal as float64 ...
    """
    x = _point_geometries(x, name)
    try:
        raw = np.asarray(x)
    except (TypeError, ValueError) as exc:  # ragged nested sequences
        raise _non_numeric(name, x, f"got a ragged sequence ({exc})") from None
    exact_from = raw
    if raw.dtype.kind == "O":
        if raw.ndim == 1 and len(raw) and all(hasattr(g, "geom_type") for g in raw):
            raw = exact_from = _points_of(raw, name)
        else:
            converted = _numeric_objects(raw)
            if converted is None:
                raise _non_numeric(name, x, f"got non-numeric ({raw.dtype}) values")
            raw = converted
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
    check_exact_conversion(exact_from, points, name)
    return points


# -- indices ------------------------------------------------------------------------------


def as_indices(raw: NDArray[Any], name: str, what: str) -> NDArray[Any]:
    """``raw`` checked to hold integers (integer dtype, integral floats, or integer objects),
    unchanged, so that range checks compare and report the values as given (1e+20, not the
    int64 it would cast to). ``what`` says what they should be, for the message."""
    kind = raw.dtype.kind
    if kind in "iu":
        return raw
    if kind == "f":
        bad = ~np.isfinite(raw) | (raw != np.round(raw))
    elif kind == "O":
        bad = np.array(
            [
                not (
                    (isinstance(v, (numbers.Integral, np.integer)) and not isinstance(v, bool))
                    or (isinstance(v, (float, np.floating)) and math.isfinite(v) and v == int(v))
                )
                for v in raw.flat
            ],
            dtype=bool,
        ).reshape(raw.shape)
    else:
        raise ArgumentTypeError(f"{name} must hold {what}, got {raw.dtype} values")
    if bad.any():
        at = np.argwhere(bad)[0]
        value = raw[tuple(at)]
        value = value.item() if isinstance(value, np.generic) else value
        row = f"row {at[0]}" if raw.ndim > 1 else f"position {at[0]}"
        raise ValueError(
            f"{name} must hold {what}, got {raw.dtype} values ({_shown(value)} at {row})"
        )
    return raw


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
    >>> as_segments([[0, 1e20]], pts)
    Traceback (most recent call last):
        ...
    ValueError: segments has an index out of range (1e+20, for 3 points) at row 0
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
    if raw.dtype.kind not in "iufO":
        raise ValueError(f"{name} must hold integer point indices, got {raw.dtype} values")
    if raw.dtype.kind == "f" and not isinstance(x, np.ndarray):
        # numpy reads a list mixing ints beyond int64 and others as floats: keep the ints.
        given = np.asarray(x, dtype=object)
        if all(isinstance(v, int) for v in given.flat):
            raw = given
    raw = as_indices(raw, name, "integer point indices")
    # The row search only when min and max say there is one to find.
    if raw.size and (raw.min() < 0 or raw.max() >= len(points)):
        outside = (raw < 0) | (raw >= len(points))
        row = int(np.flatnonzero(outside.any(axis=1))[0])
        value = raw[row][outside[row]][0]
        raise ValueError(
            f"{name} has an index out of range ({value}, for {len(points)} points) at row {row}"
        )
    segs = np.ascontiguousarray(raw.astype(np.int64), dtype=np.int32)
    same = np.flatnonzero((points[segs[:, 0]] == points[segs[:, 1]]).all(axis=1))
    if len(same):
        row = int(same[0])
        raise ValueError(
            f"{name} has a zero-length segment at row {row} (points {segs[row, 0]} and "
            f"{segs[row, 1]} coincide)"
        )
    return segs


# -- markers, attributes, regions ------------------------------------------------------------------


def as_markers(x: Any, name: str, n: int) -> NDArray[np.int32]:
    """``x`` as (n,) int32 markers (any integers, negative ones included); ``None``: zeros.

    Examples
    --------
    >>> as_markers([1, 0, 2], "vertex_markers", 3).tolist()
    [1, 0, 2]
    >>> as_markers([1, 0.5], "vertex_markers", 2)
    Traceback (most recent call last):
        ...
    ValueError: vertex_markers must hold integer markers, got float64 values (0.5 at position 1)
    """
    if x is None:
        return np.zeros(n, dtype=np.int32)
    raw = np.asarray(x)
    if raw.dtype.kind == "b":
        raise ArgumentTypeError(f"{name} must hold integer markers, got bool values")
    if raw.shape != (n,):
        raise ValueError(f"{name} must have shape ({n},), one per row, got shape {raw.shape}")
    raw = as_indices(raw, name, "integer markers")
    info = np.iinfo(np.int32)
    if raw.size and (raw.min() < info.min or raw.max() > info.max):
        row = int(np.flatnonzero((raw < info.min) | (raw > info.max))[0])
        raise ValueError(f"{name} has a marker beyond int32 ({_shown(raw[row])}) at row {row}")
    return np.ascontiguousarray(raw.astype(np.int64), dtype=np.int32)


def as_attributes(x: Any, name: str, n: int) -> NDArray[np.float64]:
    """``x`` as (n, a) finite float64 attributes ((n,) is one attribute); ``None``: (n, 0)."""
    if x is None:
        return np.zeros((n, 0))
    raw = np.asarray(x)
    if raw.ndim == 1 and raw.shape[0] == n:
        raw = raw.reshape(n, 1)
    if raw.ndim != 2 or raw.shape[0] != n:
        raise ValueError(f"{name} must have shape ({n}, a), one row per point, got {raw.shape}")
    if raw.dtype.kind not in "iuf":
        raise ArgumentTypeError(f"{name} must hold real numbers, got {raw.dtype} values")
    out = np.ascontiguousarray(raw, dtype=np.float64)
    finite = np.isfinite(out)
    if not finite.all():
        row = _first_row(~finite)
        bad = out[row][~finite[row]][0]
        raise ValueError(f"{name} has a non-finite value ({bad}) at row {row}")
    return out


def as_regions(x: Any, name: str = "regions") -> NDArray[np.float64]:
    """Region seeds ``(x, y, attribute[, max_area])`` as (r, 4) float64, max_area NaN where
    it is None, NaN or missing (no bound); a bound must otherwise be positive.

    Examples
    --------
    >>> as_regions([(0.5, 0.5, 1), (2, 2, 7, 0.1)]).tolist()
    [[0.5, 0.5, 1.0, nan], [2.0, 2.0, 7.0, 0.1]]
    >>> as_regions([(0, 0, 1, -2)])
    Traceback (most recent call last):
        ...
    ValueError: regions has a max_area that is not positive (-2.0) at row 0
    >>> as_regions([(10**400, 0, 1)])
    Traceback (most recent call last):
        ...
    ValueError: regions has a non-finite seed or attribute at row 0
    """
    if x is None:
        return np.zeros((0, 4))
    rows = list(x)
    out = np.full((len(rows), 4), np.nan)
    for i, row in enumerate(rows):
        values = list(row) if np.ndim(row) == 1 else None
        if values is None or len(values) not in (3, 4):
            raise ValueError(
                f"{name} rows must be (x, y, attribute) or (x, y, attribute, max_area), "
                f"got {row!r} at row {i}"
            )
        for j, v in enumerate(values):
            if j == 3 and v is None:
                continue
            if isinstance(v, bool) or not _is_real(v):
                raise ArgumentTypeError(f"{name} must hold real numbers, got {v!r} at row {i}")
            try:
                out[i, j] = float(v)
            except OverflowError:  # an int beyond the doubles: as a non-finite value
                out[i, j] = np.inf
    finite = np.isfinite(out[:, :3])
    if not finite.all():
        row = _first_row(~finite)
        raise ValueError(f"{name} has a non-finite seed or attribute at row {row}")
    area = out[:, 3]
    bad = ~np.isnan(area) & ~((area > 0) & np.isfinite(area))
    if bad.any():
        row = int(np.flatnonzero(bad)[0])
        raise ValueError(f"{name} has a max_area that is not positive ({area[row]}) at row {row}")
    return out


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
    low: int | NDArray[np.int64] | None = 0,
    high: int | NDArray[np.int64] | None = None,
    dtype: type[np.integer[Any]] = np.int32,
) -> NDArray[Any]:
    """``x`` as a C-contiguous integer array of shape (r,) (``width`` None) or (r, width) whose
    row i lies in ``[low[i], high[i])`` (bounds per row, or one for all; ``low`` None: any
    value of ``dtype``, the caller checks the rows)."""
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
    if low is None:
        return values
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
