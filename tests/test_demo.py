"""The main job (`python -m pydelaunay demo`) and the pictures."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import pydelaunay as pdl
from conftest import assert_valid_delaunay
from pydelaunay.__main__ import main
from pydelaunay.demo import sample_points

matplotlib = pytest.importorskip("matplotlib")
matplotlib.use("Agg")


def test_sample_is_deterministic_and_has_the_degenerate_cases() -> None:
    pts = sample_points()
    assert np.array_equal(pts, sample_points())
    tri = pdl.Delaunay(pts)
    assert_valid_delaunay(tri)
    assert len(tri.vertices) < tri.npoints  # it carries exact duplicates


def test_demo_prints_a_summary_and_writes_a_png(tmp_path: Path) -> None:
    out = tmp_path / "demo.png"
    result = subprocess.run(
        [sys.executable, "-m", "pydelaunay", "demo", "-n", "500", "-o", str(out)],
        capture_output=True,
        text=True,
        check=True,
    )
    tri = pdl.Delaunay(sample_points(500))
    hull = len(tri.hull_vertices)
    for line in (
        f"points        {tri.npoints}",
        f"triangles     {tri.nsimplex}",
        f"hull size     {hull}",
        f"{tri.nsimplex} = {2 * len(tri.vertices) - 2 - hull}",
    ):
        assert line in result.stdout
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_demo_without_picture(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "none.png"
    assert main(["demo", "-n", "100", "-o", str(out), "--no-plot"]) == 0
    assert "triangles" in capsys.readouterr().out
    assert not out.exists()


def test_plot_draws_every_edge_and_the_finite_voronoi_edges() -> None:
    tri = pdl.Delaunay(np.random.default_rng(3).random((60, 2)))
    ax = tri.plot(voronoi=True)
    delaunay, voronoi = ax.collections
    assert len(delaunay.get_segments()) == len(tri.edges)
    interior_edges = int((tri.neighbors >= 0).sum()) // 2
    assert len(voronoi.get_segments()) == interior_edges
    # Each Voronoi edge joins the circumcentres of two adjacent triangles.
    centers = {tuple(c) for c in tri.circumcenters}
    assert all(tuple(end) in centers for seg in voronoi.get_segments() for end in seg)
    matplotlib.pyplot.close(ax.figure)


@pytest.mark.parametrize("points", [np.empty((0, 2)), [[0, 0], [1, 1], [2, 2]]], ids=str)
def test_plot_handles_lower_dimensions(points: object) -> None:
    tri = pdl.Delaunay(points)
    ax = tri.plot(voronoi=True)
    assert len(ax.collections[0].get_segments()) == len(tri.edges)
    matplotlib.pyplot.close(ax.figure)


def test_plot_constrained_draws_regions_edges_and_constraints() -> None:
    square = [[0, 0], [2, 0], [2, 2], [0, 2]]
    cdt = pdl.triangulate_polygon(square, holes=[[[0.5, 0.5], [1.5, 0.5], [1.5, 1.5], [0.5, 1.5]]])
    ax = cdt.plot()
    regions, edges, constraints = ax.collections
    assert len(regions.get_paths()) == cdt.nsimplex
    assert len(edges.get_segments()) == 3 * cdt.nsimplex
    assert len(constraints.get_segments()) == len(cdt.constraint_edges) == 8
    matplotlib.pyplot.close(ax.figure)
