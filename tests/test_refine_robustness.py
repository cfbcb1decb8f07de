"""Refinement beyond CGAL's guarantees returns a valid mesh: no crash, no exception."""

from __future__ import annotations

import subprocess
import sys

# Integer points with duplicates and five segments: CGAL 5.5's Delaunay_mesher_2 fails an
# assertion (Refine_edges.h, n == zone.fh) refining it to 30 degrees. Compiled out, that was
# a segmentation fault; kept in, refine() stops there and returns the mesh so far.
SCRIPT = """
import warnings
warnings.simplefilter("ignore")
import numpy as np, pydelaunay as pdl
points = np.array([[2, 2], [3, 5], [4, 3], [2, 2], [4, 0], [5, 1], [2, 5], [5, 5], [3, 0],
                   [2, 0], [1, 4], [5, 1]], dtype=float)
segments = [[8, 7], [7, 2], [11, 4], [6, 3], [9, 2]]
cdt = pdl.ConstrainedDelaunay(points, segments)
mesh = cdt.refine(30, max_points=3000)
p, s = mesh.points, mesh.simplices
valid = (pdl.orient2d(p[s[:, 0]], p[s[:, 1]], p[s[:, 2]]) > 0).all()
print("refined", mesh.npoints <= 3000 and valid and abs(mesh.areas.sum() - cdt.areas.sum()) < 1e-9)
print(cdt.refine(20).refinement_complete)
"""


def test_refinement_beyond_the_guarantee_returns_a_valid_mesh() -> None:
    result = subprocess.run(
        [sys.executable, "-X", "faulthandler", "-c", SCRIPT],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert result.returncode == 0, result.stderr[-2000:]
    first, second = result.stdout.split("\n")[:2]
    assert first == "refined True"
    assert second == "True"
