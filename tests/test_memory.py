"""Repeated small calls of each entry point do not grow the process: no leak per call (issue
11, section 7).

Each group of entry points runs in a child interpreter (all groups side by side), so that what
other tests allocate and cache does not count. There, each entry point is warmed up (``WARMUP``
calls: imports, caches, numpy's and the allocator's pools), then called ``CALLS`` times, and the
growth of the resident set (``/proc/self/statm``, read after ``malloc_trim`` hands freed heap
back) must stay below

    BOUND = SLACK + PER_CALL * CALLS = 256 KiB + 64 bytes per call

A call that kept one of its outputs alive (the smallest result array here is 96 bytes, plus
its numpy header and the C++ vector behind it) or leaked the C++ result it came from grows by
more than that; allocator noise (a partly used arena page) stays within the slack.

``CALLS`` is 2,000 in the default test run and 20,000 in the ``memory`` step of
``scripts/check.sh`` (``PYDELAUNAY_MEMORY_CALLS=20000``), which CI runs.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import textwrap
from pathlib import Path
from typing import Any, Callable

import pytest

CALLS = int(os.environ.get("PYDELAUNAY_MEMORY_CALLS", "2000"))
WARMUP = 300
SLACK = 1 << 18
PER_CALL = 64
BOUND = SLACK + PER_CALL * CALLS

pytestmark = pytest.mark.skipif(
    not sys.platform.startswith("linux"), reason="reads /proc/self/statm and glibc's malloc_trim"
)


def _entry_points(group: str) -> dict[str, Callable[[], Any]]:
    """The small calls of one group, each a closure over prepared input."""
    import pickle

    import numpy as np

    import pydelaunay as pdl
    from pydelaunay import dask as pdl_dask

    rng = np.random.default_rng(0)
    points, queries = rng.random((8, 2)), rng.random((4, 2))
    square = [[0, 0], [1, 0], [1, 1], [0, 1]]
    hole = [[0.4, 0.4], [0.6, 0.4], [0.6, 0.6], [0.4, 0.6]]

    def rejected(call: Callable[[], Any]) -> Callable[[], None]:
        def run() -> None:
            try:
                call()
            except (ValueError, TypeError):
                return
            raise AssertionError("expected a ValueError or TypeError")

        return run

    if group == "delaunay":
        tri = pdl.Delaunay(points)
        state = tri.__getstate__()

        def insert() -> None:
            t = pdl.Delaunay(points[:4])
            t.insert(points[4:])

        return {
            "Delaunay": lambda: pdl.Delaunay(points),
            "Delaunay.insert": insert,
            "Delaunay.find_simplex": lambda: tri.find_simplex(queries),
            "Delaunay.nearest_vertex": lambda: tri.nearest_vertex(queries),
            "Delaunay arrays": lambda: [
                getattr(pdl.Delaunay(points), name)
                for name in (
                    "vertex_neighbor_vertices",
                    "circumcenters",
                    "convex_hull",
                    "edges",
                    "vertex_to_simplex",
                    "hull_vertices",
                )
            ],
            "Delaunay.__setstate__": lambda: object.__new__(pdl.Delaunay).__setstate__(state),
            "Delaunay pickle": lambda: pickle.loads(pickle.dumps(tri)),
            "Delaunay rejected": rejected(lambda: pdl.Delaunay([[0.0, np.nan], [1, 1], [0, 1]])),
        }
    if group == "constrained":
        cdt = pdl.ConstrainedDelaunay(points, [[0, 1], [2, 3]])
        polygon = pdl.triangulate_polygon(square, [hole])
        state = polygon.__getstate__()
        cross = [[0, 0], [1, 1], [1, 0], [0, 1]]
        return {
            "ConstrainedDelaunay": lambda: pdl.ConstrainedDelaunay(points, [[0, 1], [2, 3]]),
            "ConstrainedDelaunay crossings": lambda: (
                pdl.ConstrainedDelaunay(cross, [[0, 1], [2, 3]]).simplices
            ),
            "ConstrainedDelaunay.find_simplex": lambda: cdt.find_simplex(queries),
            "ConstrainedDelaunay.refine": lambda: polygon.refine(20.0, max_area=0.2).simplices,
            "ConstrainedDelaunay arrays": lambda: (cdt.angles, cdt.areas, cdt.constraint_source),
            "ConstrainedDelaunay markers": lambda: [
                getattr(
                    pdl.triangulate_polygon(
                        square, [hole], point_attributes=np.arange(8.0), regions=[(0.1, 0.1, 2)]
                    ),
                    name,
                )
                for name in (
                    "point_markers",
                    "point_attributes",
                    "boundary_edges",
                    "edge_markers",
                    "triangle_attributes",
                    "point_kind",
                )
            ],
            "ConstrainedDelaunay graded": lambda: (
                polygon.refine(20.0, triangle_max_area=np.full(polygon.nsimplex, 0.2)).simplices
            ),
            "triangulate_polygon": lambda: pdl.triangulate_polygon(square, [hole]).simplices,
            "ConstrainedDelaunay.__setstate__": lambda: object.__new__(
                pdl.ConstrainedDelaunay
            ).__setstate__(state),
            "ConstrainedDelaunay rejected": rejected(
                lambda: pdl.ConstrainedDelaunay(cross, [[0, 1], [2, 3]], on_intersection="raise")
            ),
        }
    if group == "voronoi":
        tri = pdl.Delaunay(points)
        vor = pdl.Voronoi(tri)
        return {
            "Voronoi": lambda: pdl.Voronoi(tri).regions,
            "Voronoi from points": lambda: pdl.Voronoi(points).ridge_vertices,
            "Voronoi.cells box": lambda: vor.cells((0, 0, 1, 1)).areas,
            "Voronoi.cells polygon": lambda: vor.cells([square, hole]).areas,
            "largest_empty_circle": lambda: pdl.largest_empty_circle(tri),
            "largest_empty_circle within": lambda: pdl.largest_empty_circle(tri, within=square),
        }
    if group == "graphs":
        tri = pdl.Delaunay(points)
        return {
            "euclidean_mst": lambda: pdl.euclidean_mst(points),
            "gabriel_graph": lambda: pdl.gabriel_graph(tri).to_scipy_sparse(),
            "relative_neighborhood_graph": lambda: pdl.relative_neighborhood_graph(tri),
            "nearest_neighbors": lambda: pdl.nearest_neighbors(tri),
            "knn": lambda: pdl.knn(tri, 3, queries),
            "knn of the points": lambda: pdl.knn(points, 2),
            "orient2d": lambda: pdl.orient2d(points[:3], points[3:6], queries[:3]),
            "incircle": lambda: pdl.incircle(points[:3], points[3:6], queries[:3], points[5:]),
        }
    if group == "batch":
        sets = [points, queries, points[:3]]
        batch = pdl.triangulate_many(sets)
        polygons = pdl.triangulate_many_polygons([square, (square, [hole])])
        batch_state, polygon_state = batch.__getstate__(), polygons.__getstate__()
        return {
            "triangulate_many": lambda: pdl.triangulate_many(sets),
            "triangulate_many collect": lambda: pdl.triangulate_many(
                [points, [[0.0, np.nan]]], errors="collect"
            ),
            "iter_triangulate_many": lambda: list(pdl.iter_triangulate_many(sets, chunk_size=2)),
            "triangulate_many_polygons": lambda: pdl.triangulate_many_polygons(
                [square, (square, [hole])], max_area=0.3
            ),
            "DelaunayBatch items": lambda: [item.simplices for item in batch[1:]],
            "PolygonBatch items": lambda: [item.region for item in polygons],
            "DelaunayBatch.__setstate__": lambda: object.__new__(pdl.DelaunayBatch).__setstate__(
                batch_state
            ),
            "PolygonBatch.__setstate__": lambda: object.__new__(pdl.PolygonBatch).__setstate__(
                polygon_state
            ),
            "dask partition": lambda: pdl_dask._triangulate_partition(sets, workers=1),
        }
    raise ValueError(group)


GROUPS = ("delaunay", "constrained", "voronoi", "graphs", "batch")


def resident_bytes() -> int:
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")


def measure(group: str, calls: int) -> dict[str, int]:
    """In the child: the growth of the resident set over ``calls`` calls of each entry point."""
    import ctypes
    import gc

    trim = ctypes.CDLL("libc.so.6").malloc_trim
    growth = {}
    for name, call in _entry_points(group).items():
        for _ in range(WARMUP):
            call()
        gc.collect()
        trim(0)
        before = resident_bytes()
        for _ in range(calls):
            call()
        gc.collect()
        trim(0)
        growth[name] = resident_bytes() - before
    return growth


_children: dict[str, subprocess.Popen[str]] = {}


def _child(group: str) -> subprocess.Popen[str]:
    """The child interpreter measuring ``group``. All groups start at the first request and
    run side by side (the run is CPU-bound and each child is single-threaded)."""
    if not _children:
        here = Path(__file__).parent
        for name in GROUPS:
            code = (
                f"import json, sys; sys.path.insert(0, {str(here)!r}); import test_memory; "
                f"print('GROWTH', json.dumps(test_memory.measure({name!r}, {CALLS})))"
            )
            _children[name] = subprocess.Popen(
                [sys.executable, "-X", "faulthandler", "-W", "ignore", "-c", code],
                stdout=subprocess.PIPE,
                stderr=subprocess.PIPE,
                text=True,
            )
    return _children[group]


@pytest.mark.parametrize("group", GROUPS)
def test_repeated_calls_do_not_grow_the_process(group: str) -> None:
    child = _child(group)
    try:
        stdout, stderr = child.communicate(timeout=900)
    except subprocess.TimeoutExpired:
        child.kill()
        stdout, stderr = child.communicate()
    assert child.returncode == 0, stderr[-3000:]
    line = next(x for x in stdout.splitlines() if x.startswith("GROWTH "))
    growth: dict[str, int] = json.loads(line.split(" ", 1)[1])
    assert set(growth) == set(_entry_points(group))
    report = textwrap.indent("\n".join(f"{k}: {v} bytes" for k, v in growth.items()), "  ")
    over = {name: v for name, v in growth.items() if v >= BOUND}
    assert not over, f"grew by {BOUND} bytes or more over {CALLS} calls:\n{report}"
