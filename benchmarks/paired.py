"""Paired A/B timing of two builds of pydelaunay, for changes whose cost is a few percent.

Two long-lived worker processes, one importing pydelaunay from each of two folders (each holding
a ``pydelaunay`` package with its compiled ``_core``), run each workload alternately in ABBA
order; the table gives the median of the per-round ratios B/A and the ratio of the best times.
Pairing cancels most of a shared machine's drift, which single runs a minute apart do not.

Usage::

    # a package folder per build, e.g. from two checkouts' build trees
    mkdir -p /tmp/a /tmp/b && cp -r python/pydelaunay /tmp/b/   # (and the other build in /tmp/a)
    python benchmarks/paired.py /tmp/a /tmp/b --rounds 6 refine knn emst
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

HERE = Path(__file__).resolve().parent


Workload = tuple[Callable[[], Any] | None, Callable[[], Any]]  # (untimed setup, timed call)


def workloads() -> dict[str, Workload]:
    """The workloads; their data is built once per worker."""
    import numpy as np

    import bench_batch as bb
    import bench_constrained as bc
    import bench_voronoi as bv
    import pydelaunay as pdl

    domain = bc.make_domain(bc.FULL)
    polygons = bb.make_polygons(2_000, 200)
    points = np.random.default_rng(0).random((1_000_000, 2))
    rng = np.random.default_rng(1)
    a = rng.random((10_000, 2))
    b = a + 0.02 * (rng.random((10_000, 2)) - 0.5)
    soup = (np.concatenate([a, b]), np.stack([np.arange(10_000), np.arange(10_000) + 10_000], 1))
    fresh: dict[str, Any] = {}

    def triangulate() -> None:
        # Built afresh before each timed call on it, untimed: no cached arrays help.
        fresh["tri"] = pdl.Delaunay(points)

    return {
        "delaunay": (None, lambda: pdl.Delaunay(points)),
        "cdt": (None, lambda: bc.domain_pydelaunay(domain)),
        "refine": (None, lambda: bc.refine_pydelaunay(4e-6)),
        "refine_full": (None, lambda: bc.refine_pydelaunay(1.04e-6)),
        "polygons": (None, lambda: pdl.triangulate_many_polygons(polygons, workers=1)),
        "soup": (None, lambda: pdl.ConstrainedDelaunay(*soup)),
        "knn": (None, lambda: pdl.knn(points, 8)),
        "emst": (None, lambda: pdl.euclidean_mst(points)),
        "lec": (triangulate, lambda: pdl.largest_empty_circle(fresh["tri"])),
        "cells": (triangulate, lambda: fresh["tri"].voronoi().cells(clip=bv.BOX).areas),
    }


def worker() -> None:
    """Reads a workload name per line, runs it once, prints its time in seconds."""
    sys.path.insert(0, str(HERE))
    table = workloads()
    print("ready", flush=True)
    for line in sys.stdin:
        setup, call = table[line.strip()]
        if setup is not None:
            setup()
        start = time.perf_counter()
        call()
        print(time.perf_counter() - start, flush=True)


def spawn(package_folder: str) -> subprocess.Popen[str]:
    env = dict(os.environ, PYTHONPATH=package_folder)
    process = subprocess.Popen(
        [sys.executable, __file__, "--worker"],
        stdin=subprocess.PIPE,
        stdout=subprocess.PIPE,
        text=True,
        env=env,
    )
    assert process.stdout is not None
    if process.stdout.readline().strip() != "ready":
        raise SystemExit(f"the worker for {package_folder} did not start")
    return process


def timed(process: subprocess.Popen[str], name: str) -> float:
    assert process.stdin is not None and process.stdout is not None
    process.stdin.write(name + "\n")
    process.stdin.flush()
    return float(process.stdout.readline())


def main() -> None:
    if sys.argv[1:] == ["--worker"]:
        return worker()
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("a", help="folder holding build A's pydelaunay package")
    parser.add_argument("b", help="folder holding build B's pydelaunay package")
    parser.add_argument("workloads", nargs="+")
    parser.add_argument("--rounds", type=int, default=6)
    args = parser.parse_args()
    a, b = spawn(args.a), spawn(args.b)
    print("| workload | B/A median | bests B/A | best A | best B |")
    print("|---|---:|---:|---:|---:|")
    for name in args.workloads:
        timed(a, name), timed(b, name)  # warm
        ratios, times_a, times_b = [], [], []
        for k in range(args.rounds):
            if k % 2 == 0:
                ta, tb = timed(a, name), timed(b, name)
            else:
                tb, ta = timed(b, name), timed(a, name)
            times_a.append(ta), times_b.append(tb), ratios.append(tb / ta)
        print(
            f"| {name} | {statistics.median(ratios):.3f} | {min(times_b) / min(times_a):.3f} "
            f"| {1e3 * min(times_a):.0f} ms | {1e3 * min(times_b):.0f} ms |",
            flush=True,
        )


if __name__ == "__main__":
    main()
