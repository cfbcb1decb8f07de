"""What Delaunay and polygon batches share: ragged arrays, errors, indexing, slicing, pickling."""

from __future__ import annotations

import operator
from collections.abc import Iterator, Sequence
from typing import Any, ClassVar, TypeVar

import numpy as np
from numpy.typing import NDArray

from .. import _core
from .._arrays import IndexArray, OffsetArray, _frozen
from .._validation import as_index_array, as_int, as_offsets, state_field
from ._packing import _Packed

B = TypeVar("B", bound="_Batch")

_ERROR_TYPES: dict[_core.ErrorKind, type[Exception]] = {
    _core.ErrorKind.value: ValueError,
    _core.ErrorKind.cgal: _core.CGALError,
    _core.ErrorKind.memory: MemoryError,
    _core.ErrorKind.intersection: _core.IntersectingConstraintsError,
}


class _Batch:
    """What Delaunay and polygon batches share: ragged arrays, errors, indexing, pickling."""

    #: The ragged arrays of the batch, by name (pickled as they are: no per-set objects).
    _arrays: tuple[str, ...] = (
        "points",
        "point_offsets",
        "simplices",
        "simplex_offsets",
        "neighbors",
    )

    #: The offsets that each ragged array goes with; the other arrays have one row per set.
    _offsets_of: ClassVar[dict[str, str]] = {
        "points": "point_offsets",
        "simplices": "simplex_offsets",
        "neighbors": "simplex_offsets",
    }

    points: NDArray[np.float64]
    point_offsets: OffsetArray
    simplices: IndexArray
    simplex_offsets: OffsetArray
    neighbors: IndexArray
    vertex_of_point: IndexArray
    errors: dict[int, str]
    start: int

    def _set_arrays(self, arrays: dict[str, NDArray[Any]]) -> None:
        for name in self._arrays:
            setattr(self, name, _frozen(arrays[name]))

    def __len__(self) -> int:
        return len(self.simplex_offsets) - 1

    @property
    def ok(self) -> NDArray[np.bool_]:
        """Whether each set has a result (False where ``errors`` has its index)."""
        out = np.ones(len(self), dtype=bool)
        out[[k - self.start for k in self.errors]] = False
        return out

    def _index(self, i: int) -> int:
        k = operator.index(i)
        if not -len(self) <= k < len(self):
            raise IndexError(f"set index {i} out of range for a batch of {len(self)}")
        k %= len(self)
        if self.start + k in self.errors:
            raise ValueError(f"set {self.start + k} has no result: {self.errors[self.start + k]}")
        return k

    def _rows(self, name: str, offsets: OffsetArray, k: int) -> NDArray[Any]:
        a: NDArray[Any] = getattr(self, name)
        return a[offsets[k] : offsets[k + 1]]

    def __iter__(self) -> Iterator[Any]:
        for k in range(len(self)):
            yield None if self.start + k in self.errors else self[k]

    def __getitem__(self, i: int | slice) -> Any:
        if isinstance(i, slice):
            return self._slice(i)
        return self._item(self._index(i))

    def _item(self, k: int) -> Any:
        raise NotImplementedError

    def _slice(self: B, s: slice) -> B:
        """Sets ``s`` (a contiguous range) as a batch of their own: views of this one's arrays,
        with the offsets rebased, ``start`` and ``errors`` keeping their set indices."""
        a, b, step = s.indices(len(self))
        if step != 1:
            raise ValueError(
                f"a batch slice must be contiguous (step 1, not {step}); for other selections "
                "use concatenate() of one-set slices"
            )
        b = max(a, b)
        out = object.__new__(type(self))
        arrays = {}
        for name in self._arrays:
            values = getattr(self, name)
            if name.endswith("_offsets"):
                arrays[name] = values[a : b + 1] - values[a]
            elif name in self._offsets_of:
                offsets = getattr(self, self._offsets_of[name])
                arrays[name] = values[offsets[a] : offsets[b]]
            else:
                arrays[name] = values[a:b]
        out._set_arrays(arrays)
        out.start = self.start + a
        out.errors = {k: m for k, m in self.errors.items() if out.start <= k < self.start + b}
        return out

    def __getstate__(self) -> dict[str, Any]:
        state = {name: getattr(self, name) for name in self._arrays}
        state.update(errors=self.errors, start=self.start)
        return state

    def __setstate__(self, state: dict[str, Any]) -> None:
        # Checked as the constructors check their input, and for the consistency they give
        # their results: the compiled helpers index by these arrays, trusting them.
        start = as_int(state_field(state, "start"), "start")
        errors = state_field(state, "errors")
        arrays = {name: state_field(state, name) for name in self._arrays}
        sets = len(as_offsets(arrays["simplex_offsets"], "simplex_offsets")) - 1
        if not isinstance(errors, dict) or not all(
            isinstance(k, int) and start <= k < start + sets and isinstance(m, str)
            for k, m in errors.items()
        ):
            raise ValueError(
                f"errors must map set indices in [{start}, {start + sets}) to messages"
            )
        ok = np.ones(sets, dtype=bool)
        ok[[k - start for k in errors]] = False
        self._set_arrays(self._checked(arrays, ok))
        self.errors, self.start = dict(sorted(errors.items())), start

    def _checked(self, arrays: dict[str, Any], ok: NDArray[np.bool_]) -> dict[str, NDArray[Any]]:
        """The arrays of a pickled state, checked (``ok``: the sets with a result)."""
        sets = len(ok)
        points = np.asarray(arrays["points"])
        if points.dtype != np.float64 or points.ndim != 2 or points.shape[1:] != (2,):
            raise ValueError(
                f"points must be a float64 array of shape (N, 2), got {points.dtype} of shape "
                f"{points.shape}"
            )
        points = np.ascontiguousarray(points)
        point_offsets = as_offsets(arrays["point_offsets"], "point_offsets", sets, len(points))
        simplices = np.asarray(arrays["simplices"])
        simplex_offsets = as_offsets(
            arrays["simplex_offsets"], "simplex_offsets", sets, len(simplices)
        )
        # Types and shapes here; the rows (finite points, indices in their set's range, the
        # neighbours' pairing) in one compiled pass, as the constructors make them.
        simplices = as_index_array(simplices, "simplices", 3, None)
        neighbors = as_index_array(arrays["neighbors"], "neighbors", 3, None)
        if neighbors.shape != simplices.shape:
            raise ValueError(f"neighbors must have shape {simplices.shape}, got {neighbors.shape}")
        _core.check_batch_triangles(
            points,
            point_offsets,
            np.logical_not(ok).view(np.uint8),
            simplices,
            simplex_offsets,
            neighbors,
        )
        return {
            **arrays,
            "points": points,
            "point_offsets": point_offsets,
            "simplices": simplices,
            "simplex_offsets": simplex_offsets,
            "neighbors": neighbors,
        }

    @classmethod
    def concatenate(cls: type[B], batches: Sequence[B]) -> B:
        """One batch of the sets of several, in order (set indices run on across them).

        Examples
        --------
        >>> import pydelaunay as pdl
        >>> a = pdl.triangulate_many([[[0, 0], [1, 0], [0, 1]]])
        >>> b = pdl.triangulate_many([[[0, 0], [1, 0], [0, 1], [1, 1]]])
        >>> len(pdl.DelaunayBatch.concatenate([a, b]).simplices)
        3
        """
        if not batches:
            raise ValueError("batches must hold at least one batch")
        out = object.__new__(cls)
        arrays = {}
        for name in cls._arrays:
            parts = [getattr(b, name) for b in batches]
            if name.endswith("_offsets"):
                ends = np.cumsum([0] + [p[-1] for p in parts[:-1]])
                parts = [parts[0]] + [p[1:] + e for p, e in zip(parts[1:], ends[1:])]
            arrays[name] = np.concatenate(parts)
        out._set_arrays(arrays)
        out.start = batches[0].start
        out.errors = {}
        offset = 0
        for b in batches:
            out.errors.update({offset + k - b.start: m for k, m in b.errors.items()})
            offset += len(b)
        out.errors = {out.start + k: m for k, m in out.errors.items()}
        return out


def _raise_first(errors: Sequence[_core.SetError], start: int, name: str) -> None:
    """Raise the batch's first error from the core, as its own type, naming the set."""
    first = errors[0]
    raise _ERROR_TYPES.get(first.kind, RuntimeError)(
        f"{name}[{start + first.set}]: {first.message}"
    )


def _core_errors(found: Sequence[_core.SetError], packed: _Packed, name: str) -> dict[int, str]:
    if found and not packed.collect:
        _raise_first(found, packed.start, name)
    errors = dict(packed.errors)
    for e in found:
        errors[packed.start + e.set] = f"{name}[{packed.start + e.set}]: {e.message}"
    return dict(sorted(errors.items()))


def _checked_vertex_of_point(
    x: Any, offsets: OffsetArray, ok: NDArray[np.bool_], name: str = "vertex_of_point"
) -> IndexArray:
    """A batch's pickled ``vertex_of_point`` (local indices, with ``offsets``): in a set with a
    result, each point's entry is a kept point no higher than it (-1 allowed elsewhere)."""
    v = as_index_array(x, name, None, None)
    if len(v) != offsets[-1]:
        raise ValueError(f"{name} must have {offsets[-1]} entries, got {len(v)}")
    _core.check_vertex_of_point(name, v, offsets, np.logical_not(ok).view(np.uint8))
    return v
