"""Batch triangulation on Dask: one :func:`~pydelaunay.triangulate_many` call per partition.

Needs the ``dask`` extra (``pip install pydelaunay[dask]``). Each partition (or chunk) of point
sets is triangulated by one batch call inside a Dask task, so scheduling costs are paid per
partition, never per set, and the results travel between processes as a few flat arrays
(:class:`~pydelaunay.DelaunayBatch` pickles without per-set objects).

Inside a task, the batch uses ``workers=1`` thread by default: Dask already runs one task per
worker thread, and more threads per task would only compete for the same cores. Pass
``workers=`` to change it (for example with one Dask worker per machine).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from ._validation import as_workers
from .batch import DelaunayBatch, triangulate_many
from .batch._packing import Errors, _check_errors_arg

if TYPE_CHECKING:  # imported where used: each function needs only what it uses
    import dask.array as da
    import dask.bag as db
    import dask.dataframe as dd
    import pandas as pd


def _needs(module: str) -> Any:
    """``module`` imported, or an ImportError that says how to install it."""
    import importlib

    try:
        return importlib.import_module(module)
    except ImportError as exc:
        raise ImportError(
            f"this function needs {module.split('.')[0]}: pip install 'pydelaunay[dask]'"
        ) from exc


__all__ = ["compute_batch", "triangulate_array", "triangulate_bag", "triangulate_dataframe"]


def _triangulate_partition(sets: Any, **kwargs: Any) -> list[DelaunayBatch]:
    return [triangulate_many(list(sets), **kwargs)]


def triangulate_bag(bag: db.Bag, *, workers: int | None = 1, errors: Errors = "raise") -> db.Bag:
    """Triangulate a bag of point sets, one batch per partition.

    Parameters
    ----------
    bag : dask.bag.Bag
        Its items are point sets, each an array_like of shape (n, 2).
    workers, errors
        As for :func:`~pydelaunay.triangulate_many`, per partition. Set indices in error
        messages and in ``errors`` are positions within the partition.

    Returns
    -------
    dask.bag.Bag
        One :class:`~pydelaunay.DelaunayBatch` per partition, in partition order:
        :func:`compute_batch` joins them into one.

    Examples
    --------
    >>> import dask.bag as db
    >>> import numpy as np
    >>> import pydelaunay.dask
    >>> sets = [np.random.default_rng(k).random((30, 2)) for k in range(100)]
    >>> bag = pydelaunay.dask.triangulate_bag(db.from_sequence(sets, npartitions=4))
    >>> res = pydelaunay.dask.compute_batch(bag, scheduler="sync")
    >>> len(res), np.array_equal(res[42].simplices, pydelaunay.Delaunay(sets[42]).simplices)
    (100, True)
    """
    _check_errors_arg(errors)
    as_workers(workers)
    return bag.map_partitions(_triangulate_partition, workers=workers, errors=errors)


def _triangulate_block(block: np.ndarray, **kwargs: Any) -> list[DelaunayBatch]:
    return [triangulate_many(np.ascontiguousarray(block), **kwargs)]


def triangulate_array(
    array: da.Array, *, workers: int | None = 1, errors: Errors = "raise"
) -> db.Bag:
    """Triangulate a dask array of equal-sized point sets, shape (s, n, 2), one batch per chunk.

    The array is rechunked to whole sets first where its chunks split the last two axes.
    Returns a bag of one :class:`~pydelaunay.DelaunayBatch` per chunk along the first axis,
    as :func:`triangulate_bag` does.

    Examples
    --------
    >>> import dask.array as da
    >>> import pydelaunay.dask
    >>> points = da.random.default_rng(0).random((1000, 20, 2), chunks=(250, 20, 2))
    >>> bag = pydelaunay.dask.triangulate_array(points)
    >>> bag.npartitions, len(pydelaunay.dask.compute_batch(bag, scheduler="sync"))
    (4, 1000)
    """
    if array.ndim != 3 or array.shape[2] != 2:
        raise ValueError(f"array must have shape (s, n, 2), got shape {array.shape}")
    _check_errors_arg(errors)
    as_workers(workers)
    delayed = _needs("dask.delayed").delayed
    whole = array.rechunk({1: -1, 2: -1})
    blocks = whole.to_delayed().ravel()
    run = delayed(_triangulate_block, pure=True)
    return _needs("dask.bag").from_delayed([run(b, workers=workers, errors=errors) for b in blocks])


#: The columns of :func:`triangulate_dataframe`'s result besides the set id.
SIMPLEX_COLUMNS = ("v0", "v1", "v2", "n0", "n1", "n2")


#: The columns that number each row (its partition, its row there) while sets are shuffled.
_PLACE = ("__pydelaunay_partition", "__pydelaunay_row")


def _numbered(part: pd.DataFrame, partition_info: dict[str, Any] | None = None) -> pd.DataFrame:
    """``part`` with each row's place in the whole frame: partition number, row within it."""
    number = 0 if partition_info is None else partition_info["number"]
    return part.assign(
        **{_PLACE[0]: np.full(len(part), number, dtype=np.int64), _PLACE[1]: np.arange(len(part))}
    )


def _simplices_frame(
    part: pd.DataFrame, by: str, x: str, y: str, workers: int | None
) -> pd.DataFrame:
    pd = _needs("pandas")
    part = part.reset_index() if by not in part.columns else part
    # Each set's rows in their order in the frame (a shuffle may have mixed them).
    keys = [by, *_PLACE] if _PLACE[0] in part.columns else [by]
    part = part.sort_values(keys, kind="stable")
    ids, starts = np.unique(part[by].to_numpy(), return_index=True)
    offsets = np.append(starts, len(part)).astype(np.int64)
    points = part[[x, y]].to_numpy(dtype=np.float64)
    res = triangulate_many(points, offsets, workers=workers)
    columns: dict[str, Any] = {by: np.repeat(ids, np.diff(res.simplex_offsets))}
    for i in range(3):
        columns[f"v{i}"] = res.simplices[:, i]
        columns[f"n{i}"] = res.neighbors[:, i]
    return pd.DataFrame(columns)[[by, *SIMPLEX_COLUMNS]]


def triangulate_dataframe(
    df: dd.DataFrame, by: str, *, x: str = "x", y: str = "y", workers: int | None = 1
) -> dd.DataFrame:
    """Triangulate the point sets of a dask DataFrame of points, grouped by a set-id column.

    Each partition is triangulated in one batch call, so each set must lie within one
    partition. A frame indexed by the set id with known divisions (``df.set_index(by)``)
    already keeps equal ids in one partition; any other frame is first shuffled on ``by``
    (``df.shuffle(by)``), each row carrying its place in the frame, so that every set is
    whole and its rows keep their order.

    Parameters
    ----------
    df : dask.dataframe.DataFrame
        One row per point, with coordinates ``x`` and ``y`` and the set id ``by`` (a column
        or the index).
    by : str
        The set-id column.
    x, y : str
        The coordinate columns.
    workers : int or None
        As for :func:`~pydelaunay.triangulate_many`, per partition (one thread by default).

    Returns
    -------
    dask.dataframe.DataFrame
        One row per triangle: the set id, ``v0, v1, v2`` (the triangle's points, as positions
        among the set's rows in their order in ``df``) and ``n0, n1, n2`` (the rows,
        within the set, of the triangles opposite them; -1 on the hull), counter-clockwise,
        in the order of ``pdl.Delaunay(points of the set)``.

    Examples
    --------
    >>> import dask.dataframe as dd
    >>> import pandas as pd
    >>> import pydelaunay.dask
    >>> pts = pd.DataFrame({"cell": [0, 0, 0, 0, 1, 1, 1], "x": [0, 1, 0, 1, 5, 6, 5],
    ...                     "y": [0, 0, 1, 1, 5, 5, 6]})
    >>> tri = pydelaunay.dask.triangulate_dataframe(dd.from_pandas(pts, npartitions=1), "cell")
    >>> tri.compute(scheduler="sync")["cell"].tolist()
    [0, 0, 1]
    """
    pd = _needs("pandas")
    as_workers(workers)
    if by not in df.columns and df.index.name != by:
        raise ValueError(f"by must name a column or the index of df, got {by!r}")
    for name, column in (("x", x), ("y", y)):
        if column not in df.columns:
            raise ValueError(f"{name}={column!r} is not a column of df")
    meta_id = df.index.dtype if by not in df.columns else df[by].dtype
    meta = pd.DataFrame(
        {by: pd.Series(dtype=meta_id), **{c: pd.Series(dtype=np.int32) for c in SIMPLEX_COLUMNS}}
    )
    if by in df.columns or not df.known_divisions:
        frame = df if by in df.columns else df.reset_index()
        numbered = frame.map_partitions(_numbered, meta=_numbered(frame._meta))
        df = numbered.shuffle(on=by)
    return df.map_partitions(_simplices_frame, by, x, y, workers, meta=meta)


def compute_batch(bag: db.Bag, **compute_kwargs: Any) -> DelaunayBatch:
    """Compute a bag of batches (from :func:`triangulate_bag` or :func:`triangulate_array`)
    into one :class:`~pydelaunay.DelaunayBatch`, sets in order; ``compute_kwargs`` go to
    ``bag.compute``."""
    return DelaunayBatch.concatenate(bag.compute(**compute_kwargs))
