"""Pictures of triangulations with matplotlib (the optional ``[plot]`` extra)."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    from .constrained import ConstrainedDelaunay
    from .delaunay import Delaunay

__all__ = ["plot_constrained", "plot_delaunay"]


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
