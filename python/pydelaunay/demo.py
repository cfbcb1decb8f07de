"""The main job: triangulate a built-in sample, summarize it and draw it."""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np

from .delaunay import Delaunay

__all__ = ["run_demo", "sample_points"]


def sample_points(n: int = 2000, seed: int = 0) -> np.ndarray:
    """A built-in sample: a sunflower spiral with a jittered grid patch and exact duplicates.

    Deterministic, no download. Mixes general-position points with the degenerate cases
    (cocircular grid points, duplicates) that the exact predicates must get right.
    """
    rng = np.random.default_rng(seed)
    k = np.arange(n)
    r = np.sqrt((k + 0.5) / n)
    theta = k * np.pi * (3.0 - np.sqrt(5.0))
    spiral = np.stack([r * np.cos(theta), r * np.sin(theta)], axis=1)
    gx, gy = np.meshgrid(np.linspace(-0.3, 0.3, 13), np.linspace(-0.3, 0.3, 13))
    grid = np.stack([gx.ravel(), gy.ravel()], axis=1)
    inside = np.linalg.norm(spiral, axis=1) > 0.45
    pts = np.concatenate([spiral[inside], grid, grid[rng.choice(len(grid), 10, replace=False)]])
    return pts


def run_demo(
    n: int = 2000, output: str | Path = "pydelaunay_demo.png", plot: bool = True
) -> Delaunay:
    """Triangulate the sample, print a summary and write a PNG when matplotlib is present."""
    pts = sample_points(n)
    start = time.perf_counter()
    tri = Delaunay(pts)
    elapsed = time.perf_counter() - start
    distinct, hull = len(tri.vertices), len(tri.hull_vertices)
    print("pydelaunay demo: Delaunay triangulation of a built-in sample")
    print(f"  points        {tri.npoints} ({tri.npoints - distinct} exact duplicates kept once)")
    print(f"  triangles     {tri.nsimplex}")
    print(f"  edges         {len(tri.edges)}")
    print(f"  hull size     {hull}")
    print(f"  Euler check   f = 2n - 2 - k: {tri.nsimplex} = {2 * distinct - 2 - hull}")
    print(f"  time          {elapsed * 1e3:.2f} ms")
    if plot:
        _draw(tri, Path(output))
    return tri


def _draw(tri: Delaunay, output: Path) -> None:
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("  picture       skipped (matplotlib not installed: pip install 'pydelaunay[plot]')")
        return
    ax = tri.plot(voronoi=True)
    ax.set_title(f"Delaunay triangulation and Voronoi diagram of {tri.npoints} points")
    ax.legend(loc="upper right")
    ax.figure.savefig(output, dpi=130, bbox_inches="tight")
    plt.close(ax.figure)
    print(f"  picture       {output.resolve()}")
