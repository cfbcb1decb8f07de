"""Pictures of triangulations with matplotlib (the optional ``[plot]`` extra)."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    from .constrained import ConstrainedDelaunay
    from .delaunay import Delaunay
    from .voronoi import Voronoi, VoronoiCells

__all__ = ["plot_cells", "plot_constrained", "plot_delaunay", "plot_voronoi"]


def _pyplot() -> Any:
    try:
        import matplotlib.pyplot as plt
    except ImportError as exc:
        raise ImportError("plotting needs matplotlib: pip install 'pydelaunay[plot]'") from exc
    return plt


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


def _voronoi_segments(tri: Delaunay) -> np.ndarray:
    """Finite Voronoi edges: circumcentres of each pair of adjacent triangles."""
    j, i = np.nonzero(tri.neighbors > np.arange(tri.nsimplex)[:, None])
    c = tri.circumcenters
    return np.stack([c[j], c[tri.neighbors[j, i]]], axis=1)


def plot_delaunay(
    tri: Delaunay,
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
    """
    from matplotlib.collections import LineCollection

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
    cdt: ConstrainedDelaunay,
    ax: Any = None,
    *,
    edge_color: str = "#1f5fa8",
    constraint_color: str = "#d0542c",
    fill_regions: bool = True,
) -> Any:
    """Draw a constrained triangulation: its triangles (filled by region), edges, constraints."""
    from matplotlib.collections import LineCollection, PolyCollection

    if ax is None:
        _, ax = _pyplot().subplots(figsize=(7, 7))
    pts, s = cdt.points, cdt.simplices
    if fill_regions and len(s):
        colors = _pyplot().get_cmap("Pastel1")(cdt.region % 9)
        ax.add_collection(PolyCollection(_segments(pts[s]), facecolors=colors, edgecolors="none"))
    edges = np.concatenate([s[:, [1, 2]], s[:, [2, 0]], s[:, [0, 1]]])
    ax.add_collection(LineCollection(_segments(pts[edges]), colors=edge_color, linewidths=0.4))
    ax.add_collection(
        LineCollection(
            _segments(pts[cdt.constraint_edges]), colors=constraint_color, linewidths=1.4
        )
    )
    return _frame(ax, pts)


def _ridge_segments(vor: Voronoi) -> np.ndarray:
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
    vor: Voronoi,
    ax: Any = None,
    *,
    show_points: bool = True,
    show_vertices: bool = False,
    ridge_color: str = "#d0542c",
) -> Any:
    """Draw the ridges of ``vor`` (rays drawn past the view) and return the Axes."""
    from matplotlib.collections import LineCollection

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
    cells: VoronoiCells,
    ax: Any = None,
    *,
    cmap: str = "Pastel1",
    edge_color: str = "#444444",
) -> Any:
    """Fill each clipped cell (holes left open), coloured by its index, and return the Axes."""
    from matplotlib.collections import PathCollection
    from matplotlib.path import Path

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
