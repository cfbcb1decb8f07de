"""Pictures of triangulations with matplotlib (the optional ``[plot]`` extra).

Each function draws what it is given from its arrays alone: a :class:`~pydelaunay.Delaunay`,
:class:`~pydelaunay.ConstrainedDelaunay`, :class:`~pydelaunay.Voronoi` or
:class:`~pydelaunay.VoronoiCells`, or any object with the same attributes (the protocols below
name the ones each reads). Their ``plot()`` methods call these.
"""

from __future__ import annotations

from typing import Any, Protocol

import numpy as np
from numpy.typing import NDArray

from .delaunay import Delaunay

__all__ = ["plot_cells", "plot_constrained", "plot_delaunay", "plot_voronoi"]


class DrawnTriangulation(Protocol):
    """What :func:`plot_delaunay` reads, as :class:`~pydelaunay.Delaunay` has it."""

    @property
    def points(self) -> NDArray[np.float64]: ...
    @property
    def edges(self) -> NDArray[np.int32]: ...
    @property
    def neighbors(self) -> NDArray[np.int32]: ...
    @property
    def circumcenters(self) -> NDArray[np.float64]: ...
    @property
    def dimension(self) -> int: ...


class DrawnConstrained(Protocol):
    """What :func:`plot_constrained` reads, as :class:`~pydelaunay.ConstrainedDelaunay` has it."""

    @property
    def points(self) -> NDArray[np.float64]: ...
    @property
    def simplices(self) -> NDArray[np.int32]: ...
    @property
    def region(self) -> NDArray[np.int32]: ...
    @property
    def constraint_edges(self) -> NDArray[np.int32]: ...
    @property
    def triangle_attributes(self) -> NDArray[np.float64]: ...
    @property
    def boundary_edges(self) -> Any: ...


class DrawnVoronoi(Protocol):
    """What :func:`plot_voronoi` reads, as :class:`~pydelaunay.Voronoi` has it."""

    @property
    def points(self) -> NDArray[np.float64]: ...
    @property
    def vertices(self) -> NDArray[np.float64]: ...
    @property
    def ridge_points(self) -> NDArray[np.int32]: ...
    @property
    def ridge_vertices(self) -> NDArray[np.int32]: ...
    @property
    def ridge_directions(self) -> NDArray[np.float64]: ...


class DrawnCells(Protocol):
    """What :func:`plot_cells` reads, as :class:`~pydelaunay.VoronoiCells` has it."""

    def __len__(self) -> int: ...
    @property
    def cell_offsets(self) -> NDArray[np.int32]: ...
    @property
    def part_offsets(self) -> NDArray[np.int32]: ...
    @property
    def ring_offsets(self) -> NDArray[np.int32]: ...
    @property
    def coords(self) -> NDArray[np.float64]: ...


def _matplotlib(module: str = "matplotlib.pyplot") -> Any:
    """A matplotlib module, or an ImportError that says how to install it."""
    import importlib

    try:
        return importlib.import_module(module)
    except ImportError as exc:
        raise ImportError("plotting needs matplotlib: install pydelaunay[plot]") from exc


def _pyplot() -> Any:
    return _matplotlib("matplotlib.pyplot")


def _segments(array: np.ndarray) -> Any:
    """An (s, 2, 2) array as LineCollection segments (it takes arrays; its stubs say sequences)."""
    return array


def _frame(ax: Any, pts: np.ndarray) -> Any:
    """Fit the view to the points, with equal axes; returns ax."""
    if len(pts):
        lo, hi = pts.min(axis=0), pts.max(axis=0)
        pad = 0.02 * max(float((hi - lo).max()), 1e-300)
        ax.set_xlim(lo[0] - pad, hi[0] + pad)
        ax.set_ylim(lo[1] - pad, hi[1] + pad)
    ax.set_aspect("equal")
    return ax


def _voronoi_segments(tri: DrawnTriangulation) -> np.ndarray:
    """Finite Voronoi edges: circumcentres of each pair of adjacent triangles."""
    j, i = np.nonzero(tri.neighbors > np.arange(len(tri.neighbors))[:, None])
    c = tri.circumcenters
    return np.stack([c[j], c[tri.neighbors[j, i]]], axis=1)


def plot_delaunay(
    tri: DrawnTriangulation,
    ax: Any = None,
    *,
    voronoi: bool = False,
    show_points: bool = True,
    triangle_color: str = "#1f5fa8",
    voronoi_color: str = "#d0542c",
) -> Any:
    """Draw ``tri`` on a matplotlib Axes (a new figure when ``ax`` is None) and return the Axes.

    With ``voronoi=True`` the finite Voronoi edges (between circumcentres of adjacent
    triangles) are drawn too, clipped to the view of the points.

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> import pydelaunay as pdl
    >>> from pydelaunay.plotting import plot_delaunay
    >>> tri = pdl.Delaunay([[0, 0], [2, 0], [0, 1], [2, 1.5]])
    >>> ax = plot_delaunay(tri, voronoi=True)
    >>> [len(lines.get_segments()) for lines in ax.collections]  # 5 edges, 1 finite ridge
    [5, 1]
    >>> plt.close(ax.figure)
    """
    LineCollection = _matplotlib("matplotlib.collections").LineCollection

    if isinstance(tri, Delaunay):  # as it is now, whatever another thread inserts
        tri = tri._snapshot()
    if ax is None:
        _, ax = _pyplot().subplots(figsize=(7, 7))
    pts = tri.points
    ax.add_collection(
        LineCollection(
            _segments(pts[tri.edges]), colors=triangle_color, linewidths=0.6, label="Delaunay"
        )
    )
    if voronoi and tri.dimension == 2:
        ax.add_collection(
            LineCollection(
                _segments(_voronoi_segments(tri)),
                colors=voronoi_color,
                linewidths=0.6,
                label="Voronoi",
            )
        )
    if show_points and len(pts):
        ax.plot(pts[:, 0], pts[:, 1], ".", color="black", markersize=2)
    return _frame(ax, pts)


def plot_constrained(
    cdt: DrawnConstrained,
    ax: Any = None,
    *,
    edge_color: str = "#1f5fa8",
    constraint_color: str = "#d0542c",
    fill_regions: bool = True,
) -> Any:
    """Draw a constrained triangulation: its triangles (filled by their ``regions``
    attribute where the mesh has any, else by connected region), its edges, and its boundary
    and constrained edges (coloured by marker where they carry more than one, with a legend).

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> import pydelaunay as pdl
    >>> from pydelaunay.plotting import plot_constrained
    >>> cdt = pdl.triangulate_polygon([[0, 0], [2, 0], [2, 2], [0, 2]])
    >>> ax = plot_constrained(cdt)
    >>> [len(c.get_paths()) for c in ax.collections]  # 2 triangles, 3 edges each, 4 sides
    [2, 6, 4]
    >>> plt.close(ax.figure)
    """
    collections = _matplotlib("matplotlib.collections")
    LineCollection, PolyCollection = collections.LineCollection, collections.PolyCollection

    if ax is None:
        _, ax = _pyplot().subplots(figsize=(7, 7))
    pts, s = cdt.points, cdt.simplices
    if fill_regions and len(s):
        attributes = cdt.triangle_attributes
        if attributes.any():
            _, index = np.unique(attributes, return_inverse=True)
            colors = _pyplot().get_cmap("Pastel2")(index % 8)
        else:
            colors = _pyplot().get_cmap("Pastel1")(cdt.region % 9)
        ax.add_collection(PolyCollection(_segments(pts[s]), facecolors=colors, edgecolors="none"))
    edges = np.concatenate([s[:, [1, 2]], s[:, [2, 0]], s[:, [0, 1]]])
    ax.add_collection(LineCollection(_segments(pts[edges]), colors=edge_color, linewidths=0.4))
    facets = cdt.boundary_edges
    markers = np.asarray(facets.markers)
    distinct = np.unique(markers)
    if len(distinct) > 1:
        cmap = _pyplot().get_cmap("tab10")
        # From tab10's second colour: its first is the mesh edges' blue.
        colors = cmap((np.searchsorted(distinct, markers) + 1) % 10)
        lines = LineCollection(_segments(pts[facets.edges]), colors=colors, linewidths=1.6)
        ax.add_collection(lines)
        handles = [
            _matplotlib("matplotlib.lines").Line2D([], [], color=cmap((k + 1) % 10), lw=1.6)
            for k in range(len(distinct))
        ]
        ax.legend(handles, [f"marker {m}" for m in distinct.tolist()], loc="best", fontsize=8)
    else:
        ax.add_collection(
            LineCollection(_segments(pts[facets.edges]), colors=constraint_color, linewidths=1.4)
        )
    return _frame(ax, pts)


def _ridge_segments(vor: DrawnVoronoi) -> np.ndarray:
    """Every ridge as a segment: rays and whole lines cut at a length past the sites' extent."""
    pts, rv = vor.points, vor.ridge_vertices
    if len(pts) == 0:
        return np.empty((0, 2, 2))
    reach = 2.0 * max(float(np.ptp(pts, axis=0).max()), 1e-300)
    ends = np.empty((len(rv), 2, 2))
    finite = rv[:, 0] >= 0
    ends[finite] = vor.vertices[rv[finite]]
    ray = ~finite & (rv[:, 1] >= 0)
    start = vor.vertices[rv[ray, 1]]
    ends[ray] = np.stack([start, start + reach * vor.ridge_directions[ray]], axis=1)
    line = rv[:, 1] < 0
    mid = pts[vor.ridge_points[line]].mean(axis=1)
    d = reach * vor.ridge_directions[line]
    ends[line] = np.stack([mid - d, mid + d], axis=1)
    return ends


def plot_voronoi(
    vor: DrawnVoronoi,
    ax: Any = None,
    *,
    show_points: bool = True,
    show_vertices: bool = False,
    ridge_color: str = "#d0542c",
) -> Any:
    """Draw the ridges of ``vor`` (rays drawn past the view) and return the Axes.

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> import pydelaunay as pdl
    >>> from pydelaunay.plotting import plot_voronoi
    >>> vor = pdl.Voronoi([[0, 0], [2, 0], [0, 1], [2, 1.5]])
    >>> ax = plot_voronoi(vor)
    >>> len(ax.collections[0].get_segments()) == len(vor.ridge_points) == 5
    True
    >>> plt.close(ax.figure)
    """
    LineCollection = _matplotlib("matplotlib.collections").LineCollection

    if ax is None:
        _, ax = _pyplot().subplots(figsize=(7, 7))
    ax.add_collection(
        LineCollection(_segments(_ridge_segments(vor)), colors=ridge_color, linewidths=0.6)
    )
    pts = vor.points
    if show_points and len(pts):
        ax.plot(pts[:, 0], pts[:, 1], ".", color="black", markersize=2)
    if show_vertices and len(vor.vertices):
        ax.plot(vor.vertices[:, 0], vor.vertices[:, 1], ".", color=ridge_color, markersize=2)
    return _frame(ax, pts)


def plot_cells(
    cells: DrawnCells,
    ax: Any = None,
    *,
    cmap: str = "Pastel1",
    edge_color: str = "#444444",
) -> Any:
    """Fill each clipped cell (holes left open), coloured by its index, and return the Axes.

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> import pydelaunay as pdl
    >>> from pydelaunay.plotting import plot_cells
    >>> cells = pdl.Voronoi([[0, 0], [2, 0], [0, 1], [2, 1.5]]).cells(clip=(-1, -1, 3, 3))
    >>> ax = plot_cells(cells)
    >>> len(ax.collections[0].get_paths())  # one filled cell per point
    4
    >>> plt.close(ax.figure)
    """
    PathCollection = _matplotlib("matplotlib.collections").PathCollection
    Path = _matplotlib("matplotlib.path").Path

    if ax is None:
        _, ax = _pyplot().subplots(figsize=(7, 7))
    paths, colors = [], []
    palette = _pyplot().get_cmap(cmap)
    for i in range(len(cells)):
        first, last = cells.cell_offsets[i], cells.cell_offsets[i + 1]
        rings = cells.part_offsets[first], cells.part_offsets[last]
        loops = [
            cells.coords[cells.ring_offsets[k] : cells.ring_offsets[k + 1]] for k in range(*rings)
        ]
        if loops:
            paths.append(Path.make_compound_path(*(Path(loop, closed=True) for loop in loops)))
            colors.append(palette(i % palette.N))
    collection = PathCollection(paths, facecolors=colors, edgecolors=edge_color, linewidths=0.4)
    collection.set_transform(ax.transData)
    ax.add_collection(collection)
    return _frame(ax, cells.coords)
