"""Interpolation of scattered 2-D data, with scipy.interpolate's names: change the import.

>>> import numpy as np
>>> from pydelaunay.interpolate import LinearNDInterpolator, griddata
>>> points = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [1.0, 1.0]])
>>> f = LinearNDInterpolator(points, 2 * points[:, 0] + 3 * points[:, 1])
>>> f([[0.25, 0.5], [2.0, 2.0]])
array([ 2., nan])
>>> griddata(points, points[:, 0], ([0.5, 0.75], [0.5, 0.5]), method="nearest").shape
(2,)

LinearNDInterpolator, NearestNDInterpolator
    Piecewise linear on the Delaunay triangulation (``fill_value`` outside its hull), and the
    value of the nearest data point; ``points`` may be a :class:`~pydelaunay.Delaunay`.
NaturalNeighborInterpolator
    Sibson's natural-neighbour interpolation (not in scipy): smooth, no overshoot.
griddata
    Any of them, in one call: ``method="linear"``, ``"nearest"`` or ``"natural"``.

What differs from scipy:

- The triangulation is pydelaunay's (exact: CGAL's predicates), not Qhull's, and so is the
  point location: a query is inside the hull, on it or outside exactly, where Qhull's
  ``find_simplex`` takes points within about 100 ulps outside as inside. On input in general
  position the triangles are the same, and the values agree to rounding. Where the
  triangulation is not unique (four or more cocircular points, as in grids), both pick one of
  the valid triangulations, not always the same one, so a linear interpolant can differ there.
- Nearest neighbours are found on the triangulation, exactly (scipy's cKDTree: in floating
  point); among equally near data points the one returned is any of them.
- A duplicated data point takes the value of its first occurrence.
- Data points all on one line (or fewer than three distinct ones) have no triangle: the linear
  interpolant is ``fill_value`` everywhere (Qhull raises ``QhullError``).
- Query points with a NaN or infinite coordinate get ``fill_value`` (linear) or NaN (nearest),
  as with scipy.
- ``method="cubic"`` (Clough-Tocher) is not implemented yet: ``griddata`` raises
  ``NotImplementedError`` for it.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from ._arrays import _scaled_to_unit
from ._validation import ArgumentTypeError, as_points
from .delaunay import Delaunay

__all__ = [
    "LinearNDInterpolator",
    "NaturalNeighborInterpolator",
    "NearestNDInterpolator",
    "griddata",
]

#: griddata's methods; those not yet implemented raise NotImplementedError.
METHODS = ("linear", "nearest", "cubic", "natural")
#: The query options NearestNDInterpolator takes, as cKDTree.query's.
QUERY_OPTIONS = ("eps", "p", "distance_upper_bound", "workers")


def _query_coordinates(args: tuple[Any, ...]) -> NDArray[np.float64]:
    """The query points of ``f(xi)`` or ``f(x, y)`` as a (..., 2) float64 array (scipy's
    ``_ndim_coords_from_arrays``: coordinate arrays are broadcast against each other)."""
    if len(args) == 1 and isinstance(args[0], tuple):
        args = args[0]
    if len(args) == 2:
        x, y = np.broadcast_arrays(np.asarray(args[0]), np.asarray(args[1]))
        raw = np.stack([x, y], axis=-1)
    elif len(args) == 1:
        raw = np.asarray(args[0])
        if raw.ndim == 1 and raw.size % 2 == 0:
            raw = raw.reshape(-1, 2)
    else:
        raise TypeError(f"expected xi, or x and y: got {len(args)} arguments")
    if raw.dtype.kind not in "biuf":
        raise ArgumentTypeError(f"xi must hold real numbers, got {raw.dtype} values")
    if raw.ndim == 0 or raw.shape[-1] != 2:
        raise ValueError(
            f"number of dimensions in xi does not match x: xi has shape {raw.shape}, "
            "the data points are 2-D"
        )
    return np.asarray(raw, dtype=np.float64)


class _Interpolator:
    """What scipy's NDInterpolatorBase does: the data points (rescaled when asked), the values
    as (n, k) rows of float64 or complex128, and query points back in the caller's shape."""

    def __init__(self, points: Any, values: Any, rescale: bool, values_name: str) -> None:
        if isinstance(points, Delaunay):
            if rescale:
                raise ValueError(
                    "rescale=True is not supported when points is a Delaunay triangulation"
                )
            self.tri: Delaunay | None = points
            xy = points.points
        else:
            self.tri = None
            xy = as_points(points, "points")
        self.offset: NDArray[np.float64] | None = None
        self.scale: NDArray[np.float64] | None = None
        if rescale:
            self.offset = xy.mean(axis=0)
            scale = np.ptp(xy, axis=0)
            scale[~(scale > 0)] = 1.0
            self.scale = scale
            xy = (xy - self.offset) / scale
        self.points: NDArray[np.float64] = xy
        raw = np.asarray(values)
        if raw.ndim == 0 or raw.shape[0] != len(xy):
            got = "a scalar" if raw.ndim == 0 else f"{raw.shape[0]} rows"
            raise ValueError(f"{values_name} must have a row per data point ({len(xy)}), got {got}")
        if raw.dtype.kind not in "biufc":
            raise ArgumentTypeError(
                f"{values_name} must hold real or complex numbers, got {raw.dtype} values"
            )
        self.values_shape: tuple[int, ...] = raw.shape[1:]
        dtype = np.complex128 if raw.dtype.kind == "c" else np.float64
        width = int(np.prod(self.values_shape))
        self.values: NDArray[Any] = np.ascontiguousarray(raw.reshape(len(xy), width), dtype=dtype)

    def _triangulation(self) -> Delaunay:
        if self.tri is None:
            self.tri = Delaunay(self.points)
        return self.tri

    def _queries(self, args: tuple[Any, ...]) -> tuple[NDArray[np.float64], tuple[int, ...]]:
        """The query points, flat and rescaled as the data points were, and their shape."""
        xi = _query_coordinates(args)
        shape = xi.shape[:-1]
        flat = xi.reshape(-1, 2)
        if self.scale is not None and self.offset is not None:
            flat = (flat - self.offset) / self.scale
        return np.ascontiguousarray(flat), shape

    def _shaped(self, out: NDArray[Any], shape: tuple[int, ...]) -> NDArray[Any]:
        return out.reshape(shape + self.values_shape)


class _OnTriangles(_Interpolator):
    """An interpolant on the triangulation: ``fill_value`` outside its hull and at queries with
    a non-finite coordinate; ``_inside`` gives the rows of the others."""

    def __init__(
        self, points: Any, values: Any, fill_value: Any = np.nan, rescale: bool = False
    ) -> None:
        super().__init__(points, values, rescale, "values")
        self.fill_value = _fill(fill_value, self.values.dtype)
        self._triangulation()

    def __call__(self, *args: Any) -> NDArray[Any]:
        """The interpolant at ``xi`` (shape (..., 2)) or at ``x, y`` (broadcast): shape
        ``(...) + values.shape[1:]``."""
        flat, shape = self._queries(args)
        out = np.full((len(flat), self.values.shape[1]), self.fill_value, dtype=self.values.dtype)
        finite = np.flatnonzero(np.isfinite(flat).all(axis=1))
        out[finite] = self._inside(np.ascontiguousarray(flat[finite]))
        return self._shaped(out, shape)

    def _inside(self, queries: NDArray[np.float64]) -> NDArray[Any]:
        raise NotImplementedError  # each interpolant's own


def _fill(fill_value: Any, dtype: np.dtype[Any]) -> Any:
    kind = complex if dtype == np.complex128 else float
    try:
        return kind(fill_value)
    except (TypeError, ValueError):
        raise ArgumentTypeError(
            f"fill_value must be a {kind.__name__} number, got {fill_value!r}"
        ) from None


class LinearNDInterpolator(_OnTriangles):
    """Piecewise linear interpolation on the Delaunay triangulation of the data points:
    scipy.interpolate.LinearNDInterpolator's interface, in 2-D.

    Parameters
    ----------
    points : array_like, shape (n, 2), or Delaunay
        The data points, or a :class:`~pydelaunay.Delaunay` triangulation of them (used as
        it is: its ``points`` are the data points).
    values : array_like, shape (n, ...)
        Real or complex values at the data points (NaN propagates to the triangles it is a
        corner of).
    fill_value : float or complex, optional
        The value outside the triangulation's convex hull (default NaN).
    rescale : bool, optional
        Rescale the points (and the queries) to unit extent about their mean first, as scipy
        does. Not with a Delaunay for ``points``.

    Examples
    --------
    A linear function is reproduced inside the hull:

    >>> import numpy as np
    >>> rng = np.random.default_rng(1)
    >>> xy = rng.random((50, 2))
    >>> f = LinearNDInterpolator(xy, 1 + xy[:, 0] - 2 * xy[:, 1])
    >>> q = np.array([[0.5, 0.5]])
    >>> bool(np.allclose(f(q), 1 + 0.5 - 1.0))
    True
    >>> f(0.5, 0.5).shape, f(np.zeros((3, 4, 2))).shape
    ((), (3, 4))
    """

    def _inside(self, queries: NDArray[np.float64]) -> NDArray[Any]:
        tri = self._triangulation()
        out = np.full(
            (len(queries), self.values.shape[1]), self.fill_value, dtype=self.values.dtype
        )
        simplex = tri.find_simplex(queries)
        inside = np.flatnonzero(simplex >= 0)
        if len(inside):
            weights, corners = _barycentric(
                tri.points, tri.simplices[simplex[inside]], queries[inside]
            )
            out[inside] = np.einsum("qc,qck->qk", weights, self.values[corners])
        return out


def _barycentric(
    points: NDArray[np.float64], corners: NDArray[np.int32], q: NDArray[np.float64]
) -> tuple[NDArray[np.float64], NDArray[np.int32]]:
    """The barycentric coordinates (m, 3) of each q in its triangle (which holds it: the point
    location is exact), and the triangles' corners (m, 3).

    Weight i is the area of the triangle q makes with the other two corners, from the corners'
    offsets to q, each triangle's offsets scaled by a power of two to near 1 (exact: no
    product under- or overflows at any scale). So a corner's own weight is exactly 1 there, and
    a sliver's weights are still sound. Rounding can make an area slightly negative: it is 0
    (q is inside). Where every area rounds to 0, the nearest corner takes it all."""
    d = _scaled_to_unit(points[corners] - q[:, None, :], (1, 2))
    x, y = d[..., 0], d[..., 1]
    nxt, prv = [1, 2, 0], [2, 0, 1]
    w = np.maximum(x[:, nxt] * y[:, prv] - y[:, nxt] * x[:, prv], 0.0)
    total = w.sum(axis=1)
    flat = np.flatnonzero(~(total > 0))
    if len(flat):
        nearest = np.argmin(x[flat] ** 2 + y[flat] ** 2, axis=1)
        w[flat] = 0.0
        w[flat, nearest] = 1.0
        total[flat] = 1.0
    return w / total[:, None], corners


class NearestNDInterpolator(_Interpolator):
    """The value of the nearest data point: scipy.interpolate.NearestNDInterpolator's
    interface, in 2-D, with the nearest point found exactly on the Delaunay triangulation.

    Parameters
    ----------
    x : array_like, shape (n, 2), or Delaunay
        The data points (or a triangulation of them).
    y : array_like, shape (n, ...)
        The values at the data points, of any numeric dtype (the result is float64, or
        complex128 for complex values, so that NaN can mark queries with no answer).
    rescale : bool, optional
        As for :class:`LinearNDInterpolator`.
    tree_options : dict, optional
        Accepted for scipy's signature and ignored: there is no k-d tree to configure.

    Examples
    --------
    >>> import numpy as np
    >>> f = NearestNDInterpolator([[0, 0], [1, 0], [0, 1]], [10, 20, 30])
    >>> f([[0.9, 0.1], [0.1, 0.2]])
    array([20., 10.])
    >>> f([[5, 5]], distance_upper_bound=1.0)
    array([nan])
    """

    def __init__(
        self, x: Any, y: Any, rescale: bool = False, tree_options: dict[str, Any] | None = None
    ) -> None:
        super().__init__(x, y, rescale, "y")
        self.tree_options = dict(tree_options or {})
        self._triangulation()

    def __call__(self, *args: Any, **query_options: Any) -> NDArray[Any]:
        """The nearest data point's value at each query (NaN where the query has a
        non-finite coordinate, or no data point within ``distance_upper_bound``).

        ``query_options`` are cKDTree.query's: ``distance_upper_bound`` (a point at that
        distance or farther gets NaN, as cKDTree's strict bound), ``eps`` and ``workers``
        (accepted: the answer is exact and uses every core anyway) and ``p`` (2 only)."""
        unknown = sorted(set(query_options) - set(QUERY_OPTIONS))
        if unknown:
            raise TypeError(f"unexpected query options {unknown}: known are {list(QUERY_OPTIONS)}")
        if query_options.get("p", 2) != 2:
            raise ValueError(f"p={query_options['p']!r}: only the Euclidean distance (p=2)")
        bound = float(query_options.get("distance_upper_bound", np.inf))
        flat, shape = self._queries(args)
        out = np.full((len(flat), self.values.shape[1]), np.nan, dtype=self.values.dtype)
        finite = np.flatnonzero(np.isfinite(flat).all(axis=1))
        queries = flat[finite]
        nearest = self._triangulation().nearest_vertex(queries)
        found = nearest >= 0
        if bound < np.inf:
            d = np.hypot(*(queries[found] - self.points[nearest[found]]).T)
            found[np.flatnonzero(found)[~(d < bound)]] = False
        out[finite[found]] = self.values[nearest[found]]
        return self._shaped(out, shape)


class NaturalNeighborInterpolator(_OnTriangles):
    """Sibson's natural-neighbour interpolation on the Delaunay triangulation: what scipy
    does not have. The weight of a data point at x is the share of x's Voronoi cell (were x
    inserted) taken from that point's cell (CGAL's ``natural_neighbor_coordinates_2``).

    It reproduces linear functions, is continuous (with continuous derivatives away from the
    data points), and each value is a convex combination of the data values of x's natural
    neighbours: no overshoot. Outside the convex hull it is ``fill_value``; on a hull edge,
    linear along the edge. The arguments are :class:`LinearNDInterpolator`'s.

    Examples
    --------
    >>> import numpy as np
    >>> rng = np.random.default_rng(2)
    >>> xy = rng.random((200, 2))
    >>> f = NaturalNeighborInterpolator(xy, 2 * xy[:, 0] - xy[:, 1])
    >>> bool(np.allclose(f([[0.5, 0.5]]), 0.5))
    True
    """

    def _inside(self, queries: NDArray[np.float64]) -> NDArray[Any]:
        # On every core, without the GIL; complex values as pairs of real columns (the
        # interpolation is linear in them).
        values = self.values.view(np.float64)
        fill = np.full(self.values.shape[1], self.fill_value, dtype=self.values.dtype)
        result = np.empty((len(queries), values.shape[1]))
        self._triangulation()._with_core(
            lambda core: core.natural_neighbor_interpolate(
                queries, values, fill.view(np.float64), result
            )
        )
        return result.view(self.values.dtype)


def griddata(
    points: Any,
    values: Any,
    xi: Any,
    method: str = "linear",
    fill_value: Any = np.nan,
    rescale: bool = False,
) -> NDArray[Any]:
    """Interpolate scattered 2-D data at ``xi``: scipy.interpolate.griddata's interface.

    Parameters
    ----------
    points : array_like, shape (n, 2)
        The data points.
    values : array_like, shape (n, ...)
        The values at them.
    xi : array_like, shape (..., 2), or a tuple (x, y) of arrays broadcast together
        The points to interpolate at.
    method : {"linear", "nearest", "natural"}
        :class:`LinearNDInterpolator`, :class:`NearestNDInterpolator` or
        :class:`NaturalNeighborInterpolator` (not in scipy). ``"cubic"`` raises
        NotImplementedError (not implemented yet).
    fill_value : float, optional
        Outside the convex hull, for "linear" (default NaN).
    rescale : bool, optional
        Rescale to unit extent first, as scipy does.

    Examples
    --------
    >>> import numpy as np
    >>> points = np.array([[0.0, 0.0], [2.0, 0.0], [0.0, 2.0], [2.0, 2.0], [1.0, 0.5]])
    >>> x, y = np.meshgrid([0.5, 1.5], [0.5, 1.5])
    >>> griddata(points, points.sum(axis=1), (x, y))
    array([[1., 2.],
           [2., 3.]])
    """
    if method == "linear":
        return LinearNDInterpolator(points, values, fill_value=fill_value, rescale=rescale)(xi)
    if method == "nearest":
        return NearestNDInterpolator(points, values, rescale=rescale)(xi)
    if method == "natural":
        return NaturalNeighborInterpolator(points, values, fill_value=fill_value, rescale=rescale)(
            xi
        )
    if method in METHODS:
        raise NotImplementedError(
            f"griddata: method={method!r} is not implemented yet "
            "(only 'linear', 'nearest' and 'natural')"
        )
    raise ValueError(f"griddata: unknown method {method!r}: known are {list(METHODS)}")
