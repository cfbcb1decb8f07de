"""Markers, attributes and regions benchmark: what they cost, and refinement with regions
against Triangle.

Cost of markers. The constrained benchmark's polygonal domain (bench_constrained.py: a wavy
polygon of 100,000 vertices with a 2,000-vertex hole and 100,000 points inside) and its
refinement (the unit square to a smallest angle of 20.6° and about 1.2 million triangles),
each four ways, in alternating rounds:

- plain: ``ConstrainedDelaunay(points, segments, domain="nesting").simplices`` (and
  ``triangulate_polygon(square).refine(20.6, max_area=A).simplices``);
- topology: plain, and then the topology a solver reads with or without markers:
  ``neighbors``, ``edges``, ``boundary_edges``;
- given: plain with ``vertex_markers``, ``segment_markers`` (the outer ring 1, the hole 2)
  and ``point_attributes`` (x and y) passed in;
- read: given, and then the topology and what the markers, attributes and provenance add:
  ``point_markers``, ``edge_markers``, ``point_attributes``, ``point_kind``,
  ``triangle_attributes``.

The markers' cost is given against plain and read against topology: the same work, with the
markers and without.

Graded sizes. The unit square refined to ``size(xy) = h0 (1 + 9 x)`` (edge lengths growing 10x
from left to right, h0 chosen for about 1 million triangles) with ``refine(20.6, size=size)``,
against a uniform refinement to the same number of triangles (its ``max_area`` calibrated on
the mesher to the graded mesh's count), by time.

Regions. The unit square cut in two by a segment at x = 0.3, the left part seeded with an area
bound 8 times smaller than the right part's; a global min_angle of 20.6°, about 1 million
triangles in all. pydelaunay ``ConstrainedDelaunay(..., regions=[(x, y, attribute,
max_area), ...]).refine(20.6)`` against Triangle ``"pq20.6aA"`` with the same regions, by
triangles per second (meshers make different numbers of triangles for one bound).

Seeded batches. Eight unit squares, each with one region seed (its own attribute and an area
bound for about 300,000 triangles), in one ``triangulate_many_polygons(..., min_angle=20.6,
regions=...)`` on one thread (``workers=1``) and on every core, against Triangle's
``pq20.6aA`` on each square in turn, by triangles per second.

Medians of R runs. Usage::

    python benchmarks/bench_mesh_data.py             # the sizes above
    python benchmarks/bench_mesh_data.py --quick     # a tenth
    python benchmarks/bench_mesh_data.py --repeat 5 --json results_mesh_data.json
    python benchmarks/bench_mesh_data.py --tasks domain refine   # the cost of markers only
    python benchmarks/bench_mesh_data.py --clock cpu   # CPU time: for a busy machine
"""

from __future__ import annotations

import argparse
import json
import statistics
import time
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import triangle

import pydelaunay as pdl
from _common import (
    baseline_cgal_version,
    build_baseline,
    environment,
    log,
    markdown_table,
    positive_int,
)
from bench_constrained import FULL, MIN_ANGLE, QUICK, SQUARE, make_domain, ring_segments

PACKAGES = ("pydelaunay", "triangle", "numpy")
TASKS = ("domain", "refine", "graded", "regions", "seeded")
SEEDED_POLYGONS = 8  # the seeded batch's squares
MODES = ("plain", "topology", "given", "read")
#: What a solver reads with or without markers: the neighbours, the edges, the boundary facets.
TOPOLOGY = ("neighbors", "edges", "boundary_edges")
#: And what the markers, attributes and provenance add.
READ = (
    *TOPOLOGY,
    "point_markers",
    "edge_markers",
    "boundary_edges",
    "point_attributes",
    "point_kind",
    "triangle_attributes",
)
#: The refinement's area bound for about 1.2 million triangles of the unit square.
AREA_PER_TRIANGLE = 1.0 / 0.8e6
SPLIT = 0.3  # the regions benchmark's dividing segment
FINER = 8.0  # the left region's area bound is this many times smaller


def read_all(mesh: pdl.ConstrainedDelaunay, names: Sequence[str]) -> None:
    for name in names:
        getattr(mesh, name)


def three_ways(plain: Callable[[], Any], given: Callable[[], Any]) -> dict[str, Callable[[], Any]]:
    """The modes of MODES: plain; plain, then its topology read; given; and given, then every
    array a solver reads."""

    def reading(run: Callable[[], Any], names: Sequence[str]) -> Callable[[], Any]:
        def read() -> Any:
            mesh, simplices = run()
            read_all(mesh, names)
            return mesh, simplices

        return read

    return {
        "plain": plain,
        "topology": reading(plain, TOPOLOGY),
        "given": given,
        "read": reading(given, READ),
    }


def domain_runs(sizes: Any) -> dict[str, Callable[[], Any]]:
    domain = make_domain(sizes)
    n_outer = sizes.polygon
    markers = np.where(np.arange(len(domain.segments)) < n_outer, 1, 2)

    def plain() -> Any:
        cdt = pdl.ConstrainedDelaunay(domain.points, domain.segments, domain="nesting")
        return cdt, cdt.simplices

    def given() -> Any:
        cdt = pdl.ConstrainedDelaunay(
            domain.points,
            domain.segments,
            domain="nesting",
            vertex_markers=np.zeros(len(domain.points), dtype=np.int32),
            segment_markers=markers,
            point_attributes=domain.points,
        )
        return cdt, cdt.simplices

    return three_ways(plain, given)


def refine_runs(triangles: int) -> dict[str, Callable[[], Any]]:
    area = 1.2e6 / triangles * AREA_PER_TRIANGLE

    def plain() -> Any:
        mesh = pdl.triangulate_polygon(SQUARE).refine(MIN_ANGLE, max_area=area)
        return mesh, mesh.simplices

    def given() -> Any:
        cdt = pdl.triangulate_polygon(SQUARE, vertex_markers=[1, 2, 3, 4], point_attributes=SQUARE)
        mesh = cdt.refine(MIN_ANGLE, max_area=area)
        return mesh, mesh.simplices

    return three_ways(plain, given)


def alternate(
    runs: dict[str, Callable[[], Any]], repeats: int, clock: Callable[[], float] = time.perf_counter
) -> dict[str, dict[str, float]]:
    """Median seconds of each run, the runs taken in turn `repeats` times, and triangles."""
    seconds: dict[str, list[float]] = {mode: [] for mode in runs}
    triangles: dict[str, int] = {}
    for _ in range(repeats):
        for mode, run in runs.items():
            start = clock()
            result = run()
            seconds[mode].append(clock() - start)
            triangles[mode] = len(result[1])
            del result
    return {
        mode: {"seconds": statistics.median(s), "triangles": triangles[mode]}
        for mode, s in seconds.items()
    }


def two_rooms(fine: float) -> dict[str, Any]:
    points = np.array([[0, 0], [SPLIT, 0], [1, 0], [1, 1], [SPLIT, 1], [0, 1]], dtype=float)
    segments = np.array([[0, 1], [1, 2], [2, 3], [3, 4], [4, 5], [5, 0], [1, 4]])
    regions = np.array([[SPLIT / 2, 0.5, 1.0, fine], [(1 + SPLIT) / 2, 0.5, 2.0, FINER * fine]])
    return {"vertices": points, "segments": segments, "regions": regions}


def regions_runs(triangles: int) -> dict[str, Callable[[], Any]]:
    # Triangles per unit area: SPLIT / fine + (1 - SPLIT) / (FINER fine), at 0.8 per bound.
    fine = 0.8 * (SPLIT + (1 - SPLIT) / FINER) / triangles * 1.2
    pslg = two_rooms(fine)

    def ours() -> Any:
        cdt = pdl.ConstrainedDelaunay(
            pslg["vertices"], pslg["segments"], regions=pslg["regions"].tolist()
        )
        mesh = cdt.refine(MIN_ANGLE)
        return mesh, mesh.simplices

    def theirs() -> Any:
        out = triangle.triangulate(pslg, f"pq{MIN_ANGLE:g}aA")
        return out, out["triangles"]

    return {"pydelaunay": ours, "triangle": theirs}


def seeded_runs(triangles: int) -> dict[str, Callable[[], Any]]:
    """A polygon batch of squares with region seeds, on one thread and on every core, against
    Triangle's pq20.6aA on each square in turn (the same seeds); `triangles` in all."""
    squares = [SQUARE + np.array([2.0 * k, 0.0]) for k in range(SEEDED_POLYGONS)]
    area = 1.5 * SEEDED_POLYGONS / triangles  # about 0.8 triangles per bound, as refine_runs
    seeds = [[[2.0 * k + 0.5, 0.5, float(k + 1), area]] for k in range(SEEDED_POLYGONS)]

    def batch(workers: int | None) -> Callable[[], Any]:
        def run() -> Any:
            out = pdl.triangulate_many_polygons(
                squares, min_angle=MIN_ANGLE, regions=seeds, workers=workers
            )
            return out, range(sum(out[k].nsimplex for k in range(len(out))))

        return run

    def theirs() -> Any:
        outs = [
            triangle.triangulate(
                {"vertices": sq, "segments": ring_segments(0, 4), "regions": seeds[k]},
                f"pq{MIN_ANGLE:g}aA",
            )
            for k, sq in enumerate(squares)
        ]
        return outs, range(sum(len(o["triangles"]) for o in outs))

    return {"one thread": batch(1), "all cores": batch(None), "triangle loop": theirs}


def seeded_table(result: dict[str, dict[str, float]]) -> str:
    title = f"{SEEDED_POLYGONS} seeded squares in one polygon batch"
    return rate_table(
        title, result, "rate / Triangle's", lambda rate, run: rate[run] / rate["triangle loop"]
    )


def graded_size(h0: float) -> Callable[[np.ndarray], np.ndarray]:
    return lambda xy: h0 * (1 + 9 * xy[:, 0])


def graded_runs(triangles: int) -> dict[str, Callable[[], Any]]:
    # About 0.5 h^-2 triangles per unit area at size h (CGAL's mesh is finer than the bound):
    # h = h0 (1 + 9x) integrates to 1 / (h0^2 * 10 * 0.5 / 2), h0 for the target.
    h0 = float(np.sqrt(2.0 / (0.5 * 10 * triangles)))
    size = graded_size(h0)
    count = pdl.triangulate_polygon(SQUARE).refine(MIN_ANGLE, size=size).nsimplex
    # The uniform bound that makes as many triangles, calibrated on the mesher itself.
    area = 1.0 / count
    for _ in range(2):
        made = pdl.triangulate_polygon(SQUARE).refine(MIN_ANGLE, max_area=area).nsimplex
        area *= made / count

    def ours() -> Any:
        mesh = pdl.triangulate_polygon(SQUARE).refine(MIN_ANGLE, size=size)
        return mesh, mesh.simplices

    def uniform() -> Any:
        mesh = pdl.triangulate_polygon(SQUARE).refine(MIN_ANGLE, max_area=area)
        return mesh, mesh.simplices

    return {"graded": ours, "uniform": uniform}


def graded_table(result: dict[str, dict[str, float]]) -> str:
    uniform = result["uniform"]["seconds"]
    rows = [
        [
            mode,
            f"{r['seconds'] * 1e3:,.0f}",
            f"{r['triangles']:,}",
            f"{r['seconds'] / uniform:.2f}",
        ]
        for mode, r in result.items()
    ]
    return "**Graded sizes (size=) against uniform**\n\n" + markdown_table(
        ["", "ms", "triangles", "time / uniform"], rows
    )


def cost_table(name: str, result: dict[str, dict[str, float]]) -> str:
    """Each mode against plain; given against plain and read against topology again, as the
    cost of the markers (the same work with and without them)."""
    plain = result["plain"]["seconds"]
    base = {"given": "plain", "read": "topology"}
    rows = [
        [
            mode,
            f"{result[mode]['seconds'] * 1e3:,.0f}",
            f"{result[mode]['triangles']:,}",
            f"{result[mode]['seconds'] / plain:.2f}",
            f"{result[mode]['seconds'] / result[base[mode]]['seconds']:.2f}"
            if mode in base
            else "",
        ]
        for mode in MODES
        if mode in result
    ]
    header = ["", "ms", "triangles", "time / plain", "markers' cost"]
    return f"**{name}**\n\n" + markdown_table(header, rows)


def regions_table(result: dict[str, dict[str, float]]) -> str:
    return rate_table(
        "Refinement with two regions' area bounds",
        result,
        "pydelaunay's rate / peer's",
        lambda rate, peer: rate["pydelaunay"] / rate[peer],
    )


def rate_table(
    title: str,
    result: dict[str, dict[str, float]],
    label: str,
    ratio: Callable[[dict[str, float], str], float],
) -> str:
    """Each run's time, triangles and triangles per second, and `ratio` of the rates."""
    rate = {p: r["triangles"] / r["seconds"] for p, r in result.items()}
    rows = [
        [
            run,
            f"{r['seconds'] * 1e3:,.0f}",
            f"{r['triangles']:,}",
            f"{rate[run] / 1e6:.2f}",
            f"{ratio(rate, run):.2f}x",
        ]
        for run, r in result.items()
    ]
    header = ["", "ms", "triangles", "M triangles/s", label]
    return f"**{title}**\n\n" + markdown_table(header, rows)


def parse_args(argv: Sequence[str] | None = None) -> argparse.Namespace:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--quick", action="store_true", help="a tenth of the sizes")
    parser.add_argument("--repeat", type=positive_int, default=3, metavar="R")
    parser.add_argument(
        "--json", type=Path, metavar="PATH", help="save the results here (updating the file's)"
    )
    parser.add_argument(
        "--clock",
        choices=("wall", "cpu"),
        default="wall",
        help="wall time, or this process's CPU time (steadier on a busy machine; the tasks "
        "are single-threaded)",
    )
    parser.add_argument(
        "--tasks", nargs="+", choices=TASKS, default=list(TASKS), help="run only these (all)"
    )
    return parser.parse_args(argv)


def main(argv: Sequence[str] | None = None) -> None:
    args = parse_args(argv)
    sizes = QUICK if args.quick else FULL
    cgal = baseline_cgal_version(build_baseline("cgal_cdt_baseline"))
    results: dict[str, Any] = {"environment": environment(PACKAGES, cgal)}
    runs = {
        "domain": ("plain, given, read", lambda: domain_runs(sizes)),
        "refine": ("plain, given, read", lambda: refine_runs(sizes.triangles)),
        "graded": ("size=, uniform", lambda: graded_runs(sizes.triangles)),
        "regions": ("pydelaunay, triangle", lambda: regions_runs(sizes.triangles)),
        "seeded": ("one thread, all cores, triangle", lambda: seeded_runs(2 * sizes.triangles)),
    }
    for task in TASKS:
        if task in args.tasks:
            log(f"[{task}] {runs[task][0]} ...")
            clock = time.process_time if args.clock == "cpu" else time.perf_counter
            results[task] = alternate(runs[task][1](), args.repeat, clock)
    tables = {
        "domain": lambda r: cost_table("Polygonal domain (CDT)", r),
        "refine": lambda r: cost_table("Refinement of the square", r),
        "graded": graded_table,
        "regions": regions_table,
        "seeded": seeded_table,
    }
    for task in TASKS:
        if task in results:
            print(tables[task](results[task]), end="\n\n")
    print(results["environment"])
    if args.json:
        # Tasks not run this time keep their last results.
        saved = json.loads(args.json.read_text()) if args.json.exists() else {}
        clocks = {**saved.get("clock", {}), **{task: args.clock for task in args.tasks}}
        args.json.write_text(json.dumps({**saved, **results, "clock": clocks}, indent=2) + "\n")


if __name__ == "__main__":
    main()
