"""A batch's input: point sets packed into one (N, 2) float64 array with offsets, checked once
for the whole batch (shape, type and finiteness), with the sets found bad."""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from typing import Any, Literal

import numpy as np
from numpy.typing import NDArray

from .._arrays import OffsetArray, all_finite
from .._validation import as_points, as_workers, check_exact_conversion

Errors = Literal["raise", "collect"]


def _workers(workers: int | None) -> int:
    return as_workers(workers)


def _check_errors_arg(errors: str) -> None:
    if not isinstance(errors, str) or errors not in ("raise", "collect"):
        raise ValueError(f"errors must be 'raise' or 'collect', not {errors!r}")


class _Packed:
    """A batch's points as one (N, 2) float64 array with offsets, and the sets found bad."""

    def __init__(
        self, points: NDArray[np.float64], offsets: OffsetArray, start: int, errors: Errors
    ) -> None:
        self.points, self.offsets, self.start = points, offsets, start
        self.collect = errors == "collect"
        self.errors: dict[int, str] = {}
        self.skip = np.zeros(len(offsets) - 1, dtype=np.uint8)

    def fail(self, k: int, exc: ValueError) -> None:
        """Set k (local) is bad: raise, or remember it and leave it out."""
        if not self.collect:
            raise exc
        self.errors[self.start + k] = str(exc)
        self.skip[k] = 1

    def check_finite(self) -> None:
        if all_finite(self.points):
            return
        finite = np.isfinite(self.points).all(axis=1)
        if finite.all():
            return
        rows = np.flatnonzero(~finite)
        for k in np.unique(np.searchsorted(self.offsets, rows, side="right") - 1).tolist():
            if self.skip[k]:
                continue
            try:  # as_points words the message, row within the set included
                as_points(
                    self.points[self.offsets[k] : self.offsets[k + 1]], f"sets[{self.start + k}]"
                )
            except ValueError as exc:
                self.fail(k, exc)

    def check_exact(self, raw: NDArray[Any]) -> None:
        """The sets whose integer points (``raw``, beside ``points``) float64 made equal."""
        for k in range(len(self.offsets) - 1):
            lo, hi = self.offsets[k], self.offsets[k + 1]
            if self.skip[k] or not _wide(raw[lo:hi]):
                continue
            try:
                check_exact_conversion(raw[lo:hi], self.points[lo:hi], f"sets[{self.start + k}]")
            except ValueError as exc:
                self.fail(k, exc)

    @property
    def skip_mask(self) -> NDArray[np.uint8] | None:
        return self.skip if self.skip.any() else None


def _pack_list(sets: Sequence[Any], start: int, errors: Errors) -> _Packed:
    """Sets given one array each: checked for shape and type one by one (cheaply), for
    finiteness all at once."""
    arrays: list[Any] = []
    bad: dict[int, ValueError] = {}
    for k, x in enumerate(sets):
        try:
            a = np.asarray(x)
            ok = a.ndim == 2 and a.shape[1] == 2 and a.dtype.kind in "biuf" and not _wide(a)
        except (TypeError, ValueError):
            ok = False
        if not ok:
            try:
                a = as_points(x, f"sets[{start + k}]")
            except ValueError as exc:
                bad[k] = exc
                a = np.empty((0, 2))
        arrays.append(a)
    lengths = np.fromiter((len(a) for a in arrays), dtype=np.int64, count=len(arrays))
    offsets = np.zeros(len(arrays) + 1, dtype=np.int64)
    np.cumsum(lengths, out=offsets[1:])
    points = np.concatenate(arrays, dtype=np.float64) if arrays else np.empty((0, 2))
    packed = _Packed(np.ascontiguousarray(points), offsets, start, errors)
    for k, error in bad.items():
        packed.fail(k, error)
    packed.check_finite()
    return packed


def _as_offsets(offsets: Any, npoints: int) -> OffsetArray:
    off = np.asarray(offsets)
    if off.ndim != 1 or len(off) < 1 or off.dtype.kind not in "iu":
        raise ValueError(
            f"offsets must be a 1-D integer array of shape (s + 1,), got {off.dtype} of shape "
            f"{off.shape}"
        )
    # Compared as given, cast only once in range: a uint64 beyond int64 would wrap.
    down = np.flatnonzero(off[1:] < off[:-1])
    if len(down):
        raise ValueError(
            f"offsets must not decrease, but offsets[{down[0] + 1}] < offsets[{down[0]}]"
        )
    if off[0] < 0 or off[-1] > npoints:
        raise ValueError(
            f"offsets must lie in [0, {npoints}] (len(points)), got {off[0]} .. {off[-1]}"
        )
    return off.astype(np.int64)


def _pack_ragged(points: Any, offsets: Any, start: int, errors: Errors) -> _Packed:
    """Sets given as rows of one (N, 2) array: set k is points[offsets[k]:offsets[k + 1]]."""
    raw = np.asarray(points)
    if raw.dtype.kind not in "biuf":
        raise ValueError(f"points must be a real-valued array of shape (N, 2), got {raw.dtype}")
    if raw.shape == (0,):
        raw = raw.reshape(0, 2)
    if raw.ndim != 2 or raw.shape[1] != 2:
        raise ValueError(f"points must have shape (N, 2), got shape {raw.shape}")
    off = _as_offsets(offsets, len(raw))
    pts = np.ascontiguousarray(raw[off[0] : off[-1]], dtype=np.float64)
    packed = _Packed(pts, off - off[0], start, errors)
    packed.check_finite()
    if _wide(raw):
        packed.check_exact(raw[off[0] : off[-1]])
    return packed


def _wide(a: NDArray[Any]) -> bool:
    """Whether ``a`` holds integers that float64 may round (beyond 2**53)."""
    wide = a.dtype.kind in "iu" and a.dtype.itemsize >= 8 and a.size > 0
    return bool(wide and (a.min() < -(2**53) or a.max() > 2**53))


def _pack(sets: Any, offsets: Any, errors: Errors) -> _Packed | None:
    """The batch packed, or None when ``sets`` is an iterable to stream."""
    if offsets is not None:
        return _pack_ragged(sets, offsets, 0, errors)
    if isinstance(sets, tuple) and len(sets) == 2 and _is_offsets(sets[1]):
        return _pack_ragged(sets[0], sets[1], 0, errors)
    if isinstance(sets, np.ndarray) and sets.ndim == 3:
        if sets.shape[2] != 2:
            raise ValueError(f"sets must have shape (s, n, 2), got shape {sets.shape}")
        s, n = sets.shape[:2]
        return _pack_ragged(sets.reshape(s * n, 2), np.arange(0, s * n + 1, max(n, 1)), 0, errors)
    if isinstance(sets, (Sequence, np.ndarray)):
        return _pack_list(list(sets) if isinstance(sets, np.ndarray) else sets, 0, errors)
    if isinstance(sets, Iterable):
        return None
    raise ValueError(
        "sets must be a sequence of (n, 2) arrays, a (points, offsets) pair, an (s, n, 2) "
        f"array or an iterable of (n, 2) arrays, not {type(sets).__name__}"
    )


def _is_offsets(x: Any) -> bool:
    return isinstance(x, np.ndarray) and x.ndim == 1 and x.dtype.kind in "iu"
