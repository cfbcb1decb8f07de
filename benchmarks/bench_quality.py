"""Quality refinement against Triangle: triangles per second and triangle counts at 20.6, 30
and 33 degrees, on the unit square with an area bound for about a million triangles, and on the
benchmarks' wavy polygon (bench_constrained.py's rings, without the free points) with and
without an area bound. Median of --repeats runs; the machine is shared and noisy: compare the
ratios, not the seconds.

    python benchmarks/bench_quality.py [--quick] [--repeats N] [--angles 20.6 30 33] \
        [--json results_quality.json]
"""

from __future__ import annotations

import argparse
import json
import warnings
from functools import partial
from pathlib import Path
from typing import Any

import numpy as np
import triangle

import pydelaunay as pdl
from _common import (
    SEED,
    baseline_cgal_version,
    build_baseline,
    environment,
    log,
    markdown_table,
    positive_int,
    ratio,
    time_median,
)
from bench_constrained import HOLE_RING, OUTER_RING, ring_segments, wavy_ring

ANGLES = (20.6, 30.0, 33.0)
PACKAGES = ("pydelaunay", "triangle", "numpy")


def square_domain(triangles: int) -> tuple[np.ndarray, np.ndarray, Any, float]:
    points = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], dtype=np.float64)
    # pydelaunay's lattice-seeded mesh of the square at this bound has about `triangles`.
    return points, ring_segments(0, 4), None, 1.24 / triangles


def wavy_domain(
    n: int, hole: int, max_area: float | None
) -> tuple[np.ndarray, np.ndarray, Any, float | None]:
    rng = np.random.default_rng(SEED)
    outer, inner = wavy_ring(rng, n, OUTER_RING), wavy_ring(rng, hole, HOLE_RING)
    segments = np.concatenate([ring_segments(0, n), ring_segments(n, hole)])
    return np.concatenate([outer, inner]), segments, np.array([HOLE_RING[1]]), max_area


def run_pydelaunay(points, segments, holes, min_angle: float, max_area: float | None):
    cdt = pdl.ConstrainedDelaunay(points, segments, holes=holes, domain="enclosed")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # above the guarantee (none of these angles is)
        mesh = cdt.refine(min_angle, max_area=max_area, max_points=20_000_000)
    return mesh, mesh.simplices


def run_triangle(points, segments, holes, min_angle: float, max_area: float | None):
    pslg: dict[str, Any] = {"vertices": points, "segments": segments}
    if holes is not None:
        pslg["holes"] = holes
    out = triangle.triangulate(
        pslg, f"pq{min_angle:g}" + (f"a{max_area:.20f}" if max_area else "") + "Q"
    )
    return out, out["triangles"]


def main() -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--quick", action="store_true", help="100k triangles, a 10k-point polygon")
    parser.add_argument("--repeats", type=positive_int, default=3)
    parser.add_argument("--angles", type=float, nargs="+", default=ANGLES, help="min_angle values")
    parser.add_argument("--json", type=Path, metavar="PATH", help="save the results here")
    args = parser.parse_args()
    cgal = baseline_cgal_version(build_baseline("cgal_cdt_baseline"))
    results: dict[str, Any] = {"environment": environment(PACKAGES, cgal), "runs": []}
    big = not args.quick
    domains = {
        f"square, {'1M' if big else '100k'} triangles": square_domain(
            1_000_000 if big else 100_000
        ),
        f"wavy polygon {'100k' if big else '10k'}": wavy_domain(
            100_000 if big else 10_000, 2000 if big else 200, None
        ),
        f"wavy polygon {'100k' if big else '10k'}, max_area": wavy_domain(
            100_000 if big else 10_000, 2000 if big else 200, 1e-5 if big else 1e-4
        ),
    }
    rows = []
    for name, (points, segments, holes, max_area) in domains.items():
        for angle in args.angles:
            log(f"{name} at {angle} degrees")
            ours, n_ours = time_median(
                partial(run_pydelaunay, points, segments, holes, angle, max_area), args.repeats
            )
            theirs, n_theirs = time_median(
                partial(run_triangle, points, segments, holes, angle, max_area), args.repeats
            )
            results["runs"].append(
                {
                    "domain": name,
                    "min_angle": angle,
                    "pydelaunay": {"seconds": ours, "triangles": n_ours},
                    "triangle": {"seconds": theirs, "triangles": n_theirs},
                }
            )
            rows.append(
                [
                    f"{name}, {angle:g}°",
                    f"{n_ours:,}",
                    f"{n_theirs:,}",
                    ratio(n_ours, n_theirs),
                    f"{n_ours / ours / 1e3:,.0f}k",
                    f"{n_theirs / theirs / 1e3:,.0f}k",
                    ratio(ours, theirs),
                ]
            )
    header = [
        "domain, min_angle",
        "pydelaunay",
        "Triangle",
        "count ratio",
        "pydelaunay tri/s",
        "Triangle tri/s",
        "time ratio",
    ]
    print(markdown_table(header, rows))
    print(results["environment"])
    if args.json:
        args.json.write_text(json.dumps(results, indent=2) + "\n")


if __name__ == "__main__":
    main()
