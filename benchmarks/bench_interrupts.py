"""Ctrl-C benchmark: how soon each long call stops after SIGINT.

Each call runs in a child process, which sends itself SIGINT from a timer thread at several
delays into the call, and measures the time from the signal to the KeyboardInterrupt (the
call's own cleanup included: threads joined, the object it was called on left as it was).
A delay past the end of the call measures nothing and is left out. The table gives, per call,
its uninterrupted time and the worst and the median of these latencies.

The calls, on uniform random points in the unit square (n = 4 million by default):

- ``Delaunay(points)``, ``knn(points, 8)``, ``euclidean_mst(points)``,
  ``largest_empty_circle(points)``, ``ConstrainedDelaunay(points, [[0, 1]])``;
- ``Voronoi.cells(clip=box)`` of a triangulation of n / 4 points;
- a crossing-segment soup of n / 20 segments (``ConstrainedDelaunay``, snap rounded);
- ``refine(max_area=...)`` of the unit square to about 1.5 n points, and to n / 6 points with 50
  rounds of Lloyd smoothing.

Usage::

    python benchmarks/bench_interrupts.py                 # n = 4,000,000
    python benchmarks/bench_interrupts.py --n 1000000 --calls Delaunay refine
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
import textwrap

from _common import log, positive_int

CHILD = """
import json, os, signal, sys, threading, time, warnings
import numpy as np, pydelaunay as pdl
warnings.simplefilter("ignore")
n = {n}
pts = np.random.default_rng(0).random((n, 2))
square = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], float)
ring = [[0, 1], [1, 2], [2, 3], [3, 0]]
s = n // 20
a = np.random.default_rng(1).random((s, 2))
b = a + 0.01 * (np.random.default_rng(2).random((s, 2)) - 0.5)
soup = (np.concatenate([a, b]), np.stack([np.arange(s), np.arange(s) + s], 1))
quarter = pdl.Delaunay(pts[: n // 4])
CALLS = {{
    "Delaunay": lambda: pdl.Delaunay(pts),
    "knn": lambda: pdl.knn(pts, 8),
    "euclidean_mst": lambda: pdl.euclidean_mst(pts),
    "largest_empty_circle": lambda: pdl.largest_empty_circle(pts),
    "ConstrainedDelaunay": lambda: pdl.ConstrainedDelaunay(pts, [[0, 1]]),
    "Voronoi.cells": lambda: quarter.voronoi().cells(clip=(0, 0, 1, 1)).areas,
    "crossing soup": lambda: pdl.ConstrainedDelaunay(*soup),
    "refine": lambda: pdl.ConstrainedDelaunay(square, ring).refine(max_area=0.6 / n),
    "refine + Lloyd": lambda: pdl.ConstrainedDelaunay(square, ring).refine(
        max_area=6 / n, lloyd_iterations=50
    ),
}}
call = CALLS[{name!r}]
start = time.perf_counter()
call()
full = time.perf_counter() - start
latencies = []
for fraction in {fractions!r}:
    sent = []
    def interrupt():
        sent.append(time.perf_counter())
        os.kill(os.getpid(), signal.SIGINT)
    timer = threading.Timer(fraction * full, interrupt)
    timer.start()
    try:
        call()
        timer.cancel()
    except KeyboardInterrupt:
        latencies.append(time.perf_counter() - sent[0])
    timer.join()
print(json.dumps({{"full": full, "latencies": latencies}}))
"""

NAMES = [
    "Delaunay",
    "knn",
    "euclidean_mst",
    "largest_empty_circle",
    "ConstrainedDelaunay",
    "Voronoi.cells",
    "crossing soup",
    "refine",
    "refine + Lloyd",
]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--n", type=positive_int, default=4_000_000)
    parser.add_argument("--calls", nargs="+", choices=NAMES, default=NAMES)
    parser.add_argument("--points", type=positive_int, default=12, help="delays per call")
    args = parser.parse_args()
    fractions = [round((k + 0.5) / args.points, 4) for k in range(args.points)]
    print(f"| call (n = {args.n:,}) | uninterrupted | worst Ctrl-C | median Ctrl-C |")
    print("|---|---:|---:|---:|")
    for name in args.calls:
        log(f"{name} ...")
        script = CHILD.format(n=args.n, name=name, fractions=fractions)
        done = subprocess.run(
            [sys.executable, "-c", textwrap.dedent(script)], capture_output=True, text=True
        )
        if done.returncode != 0:
            raise SystemExit(f"{name} failed:\n{done.stderr[-2000:]}")
        result = json.loads(done.stdout.strip().splitlines()[-1])
        ms = [1e3 * x for x in result["latencies"]]
        worst = f"{max(ms):.0f} ms" if ms else "-"
        median = f"{statistics.median(ms):.0f} ms" if ms else "-"
        print(f"| {name} | {result['full']:.2f} s | {worst} | {median} |", flush=True)


if __name__ == "__main__":
    main()
