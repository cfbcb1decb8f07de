"""Voronoi benchmark: pydelaunay against scipy.spatial and shapely (GEOS).

Every peer works on the same uniform random points in the unit square, in one run:

- Voronoi diagram (vertices and ridges): ``pdl.Voronoi(points)`` (its Delaunay triangulation
  included) against ``scipy.spatial.Voronoi(points)`` (Qhull).
- Cells clipped to the unit square: ``pdl.Delaunay``, then ``.voronoi()``, then
  ``.cells(clip=box)``; against ``shapely.voronoi_polygons(..., extend_to=box, ordered=True)``
  followed by ``shapely.intersection`` with the box (GEOS; its polygons are not clipped to
  the box by itself).
- Cells clipped to a non-convex polygon with a hole (a disc with a round hole and a notch,
  ~200 vertices): ``.cells(clip=polygon)`` on an existing diagram against
  ``shapely.intersection`` of GEOS's cells with the polygon.

Python peers report the median of R runs (scipy and shapely: one run from 1M points, where
they take tens of seconds).

Usage::

    python benchmarks/bench_voronoi.py                  # 100k and 1M
    python benchmarks/bench_voronoi.py --sizes 100k --repeat 5 --json results_voronoi.json
"""

from __future__ import annotations

import argparse
import functools
import json
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import scipy.spatial
import shapely

import pydelaunay as pdl
from _common import (
    HERE,
    SEED,
    default_repeats,
    listed,
    log,
    markdown_table,
    milliseconds,
    positive_int,
    ratio,
    time_median,
)

SIZES = {"10k": 10_000, "100k": 100_000, "1M": 1_000_000}
DEFAULT_SIZES = ("100k", "1M")
SLOW_PEERS_ONCE_FROM = 1_000_000
PACKAGES = ("pydelaunay", "scipy", "shapely", "numpy")
BOX = (0.0, 0.0, 1.0, 1.0)

Points = np.ndarray


def domain() -> Any:
    """A disc with a round hole and a notch cut from its rim: non-convex, with a hole."""
    disc = shapely.Point(0.5, 0.5).buffer(0.48, quad_segs=32)
    hole = shapely.Point(0.45, 0.5).buffer(0.15, quad_segs=16)
    notch = shapely.Polygon([(0.5, 0.5), (1.0, 0.9), (1.0, 1.0), (0.9, 1.0)])
    return disc.difference(hole).difference(notch)


@dataclass
class Result:
    """The timings of every step and peer on one input."""

    label: str
    n: int
    repeats: int
    seconds: dict[str, float] = field(default_factory=dict)
    counts: dict[str, int] = field(default_factory=dict)


# Each run returns (the result object, the items counted), as _common.time_median wants.


def pdl_delaunay(points: Points) -> tuple[object, Sequence[Any]]:
    tri = pdl.Delaunay(points)
    return tri, tri.simplices


def pdl_voronoi(points: Points) -> tuple[object, Sequence[Any]]:
    vor = pdl.Voronoi(points)
    return vor, vor.ridge_vertices


def pdl_voronoi_of(tri: pdl.Delaunay) -> tuple[object, Sequence[Any]]:
    vor = tri.voronoi()
    return vor, vor.ridge_vertices


def pdl_regions_of(tri: pdl.Delaunay) -> tuple[object, Sequence[Any]]:
    vor = tri.voronoi()
    return vor, vor.regions


def scipy_voronoi(points: Points) -> tuple[object, Sequence[Any]]:
    vor = scipy.spatial.Voronoi(points)
    return vor, vor.ridge_vertices


def pdl_cells(vor: pdl.Voronoi, clip: Any) -> tuple[object, Sequence[Any]]:
    cells = vor.cells(clip=clip)
    return cells, cells.areas


def pdl_cells_from_points(points: Points) -> tuple[object, Sequence[Any]]:
    # The triangulation is returned with the cells, so that, as for pdl_delaunay, freeing it
    # falls outside the timing.
    tri = pdl.Delaunay(points)
    cells = tri.voronoi().cells(clip=BOX)
    return (tri, cells), cells.areas


def shapely_cells(points: Points, clip: Any) -> tuple[object, Sequence[Any]]:
    cells = shapely.voronoi_polygons(shapely.MultiPoint(points), extend_to=clip, ordered=True)
    clipped = shapely.intersection(np.asarray(cells.geoms), clip)
    return clipped, clipped


def bench_input(label: str, args: argparse.Namespace) -> Result:
    points = np.random.default_rng(SEED).random((SIZES[label], 2))
    n = len(points)
    result = Result(label, n, args.repeat or default_repeats(n))
    slow_repeats = 1 if n >= SLOW_PEERS_ONCE_FROM else result.repeats
    box, poly = shapely.box(*BOX), domain()
    tri, vor = pdl.Delaunay(points), pdl.Voronoi(points)

    runs: dict[str, tuple[Callable[[], tuple[object, Sequence[Any]]], int]] = {
        "pdl Delaunay": (functools.partial(pdl_delaunay, points), result.repeats),
        "pdl Voronoi": (functools.partial(pdl_voronoi, points), result.repeats),
        "pdl Voronoi of Delaunay": (functools.partial(pdl_voronoi_of, tri), result.repeats),
        "pdl Voronoi + regions list": (functools.partial(pdl_regions_of, tri), result.repeats),
        "scipy Voronoi": (functools.partial(scipy_voronoi, points), slow_repeats),
        "pdl cells box": (functools.partial(pdl_cells, vor, BOX), result.repeats),
        "pdl points to box cells": (
            functools.partial(pdl_cells_from_points, points),
            result.repeats,
        ),
        "shapely cells box": (functools.partial(shapely_cells, points, box), slow_repeats),
        "pdl cells polygon": (functools.partial(pdl_cells, vor, poly), result.repeats),
        "shapely cells polygon": (functools.partial(shapely_cells, points, poly), slow_repeats),
    }
    for name, (run, repeats) in runs.items():
        log(f"[{label}] {name} x{repeats} ...")
        result.seconds[name], result.counts[name] = time_median(run, repeats)
    check_areas(vor, poly, points)
    return result


def check_areas(vor: pdl.Voronoi, poly: Any, points: Points) -> None:
    """The clipped cells tile their region: a benchmark of wrong answers is worth nothing."""
    for clip, area in ((BOX, 1.0), (poly, poly.area)):
        total = float(vor.cells(clip=clip).areas.sum())
        if abs(total - area) > 1e-9 * area:
            raise SystemExit(f"cells do not tile the clip region: {total} != {area}")


# (column, a, b): time of a over time of b.
RATIOS = (
    ("Voronoi speed-up vs scipy", "scipy Voronoi", "pdl Voronoi"),
    ("box cells from points / Delaunay", "pdl points to box cells", "pdl Delaunay"),
    ("box cells speed-up vs shapely", "shapely cells box", "pdl cells box"),
    ("polygon cells speed-up vs shapely", "shapely cells polygon", "pdl cells polygon"),
)


def report(results: Sequence[Result], env: str) -> str:
    steps = list(results[0].seconds)
    times = markdown_table(
        ["step", *(f"{r.label} ms" for r in results)],
        [[s, *(milliseconds(r.seconds[s]) for r in results)] for s in steps],
    )
    ratios = markdown_table(
        ["ratio", *(r.label for r in results)],
        [[name, *(ratio(r.seconds[a], r.seconds[b]) for r in results)] for name, a, b in RATIOS],
    )
    return "\n".join([env, "", times, "", ratios])


def environment() -> str:
    import platform
    from importlib.metadata import version

    peers = ", ".join(f"{name} {version(name)}" for name in PACKAGES)
    return f"{peers}; Python {platform.python_version()}, {platform.machine()}"


def parse_args(argv: Sequence[str] | None = None) -> argparse.Namespace:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--sizes", default=",".join(DEFAULT_SIZES), help=listed(list(SIZES)))
    parser.add_argument("--repeat", type=positive_int, help="runs per step (default 5, 3 at 1M)")
    parser.add_argument(
        "--json", type=Path, default=HERE / "results_voronoi.json", help="save the results here"
    )
    args = parser.parse_args(argv)
    args.labels = [s.strip() for s in args.sizes.split(",") if s.strip()]
    unknown = [s for s in args.labels if s not in SIZES]
    if unknown:
        parser.error(f"--sizes: unknown {listed(unknown)}; choose among {listed(list(SIZES))}")
    return args


def main(argv: Sequence[str] | None = None) -> None:
    args = parse_args(argv)
    results = [bench_input(label, args) for label in args.labels]
    env = environment()
    print(report(results, env))
    payload = {"environment": env, "results": [asdict(r) for r in results]}
    args.json.write_text(json.dumps(payload, indent=2) + "\n")
    log(f"saved {args.json}")


if __name__ == "__main__":
    main()
