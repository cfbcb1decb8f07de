"""Proximity benchmark: EMST, k nearest neighbours, nearest neighbours and the largest empty
circle, pydelaunay against mlpack, scipy.spatial and its own triangulation, in one run.

Every peer gets the same uniform random points in the unit square:

- EMST: ``pdl.euclidean_mst(points)`` (its Delaunay triangulation included), mlpack's
  dual-tree Borůvka ``mlpack.emst(input_=points)``, and scipy: ``scipy.spatial.Delaunay`` then
  ``scipy.sparse.csgraph.minimum_spanning_tree`` over its edges.
- k-NN (k = 8, each point's own neighbours): ``pdl.knn(points, 8)`` (its Delaunay included)
  against ``cKDTree(points)`` then ``.query(points, 9, workers=-1)`` (the first is the point).
- nearest neighbours and the largest empty circle, on top of an existing ``pdl.Delaunay``
  (built afresh before each repeat, so no cached array helps), against the time of that
  ``pdl.Delaunay(points)`` (timed apart, moments before) and of the ``pdl.Delaunay`` row.

Each figure is the best and the median of R runs; the ratios, of the best (the machines here
are shared, and the least disturbed run is the closest to the code's own speed). All timings
come from this one run.

Usage::

    python benchmarks/bench_proximity.py                   # 1M points
    python benchmarks/bench_proximity.py --n 100000 --repeat 3 --json results.json
"""

from __future__ import annotations

import argparse
import json
import statistics
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import mlpack
import numpy as np
import scipy.sparse
import scipy.sparse.csgraph
import scipy.spatial

import pydelaunay as pdl
from _common import (
    HERE,
    SEED,
    default_repeats,
    log,
    markdown_table,
    milliseconds,
    positive_int,
    ratio,
)

K = 8
PACKAGES = ("pydelaunay", "mlpack", "scipy", "numpy")


def timed(
    run: Callable[..., Any], repeats: int, setup: Callable[[], Any] | None = None
) -> tuple[float, float, float | None]:
    """Best and median seconds of ``run(setup())`` (or ``run()``) over ``repeats`` calls, and
    the best seconds of the setup itself (timed apart), which thus ran moments before."""
    seconds, setups = [], []
    for _ in range(repeats):
        start = time.perf_counter()
        arg = setup() if setup else None
        setups.append(time.perf_counter() - start)
        start = time.perf_counter()
        result = run(arg) if setup else run()
        seconds.append(time.perf_counter() - start)
        del result, arg
    return min(seconds), statistics.median(seconds), min(setups) if setup else None


def scipy_emst(points: np.ndarray) -> Any:
    """scipy's way: the Delaunay graph from ``vertex_neighbor_vertices``, then csgraph's MST."""
    indptr, indices = scipy.spatial.Delaunay(points).vertex_neighbor_vertices
    rows = np.repeat(np.arange(len(points)), np.diff(indptr))
    d = points[rows] - points[indices]
    graph = scipy.sparse.csr_array((np.hypot(d[:, 0], d[:, 1]), indices, indptr))
    return scipy.sparse.csgraph.minimum_spanning_tree(graph)


def kdtree_knn(points: np.ndarray) -> Any:
    return scipy.spatial.cKDTree(points).query(points, K + 1, workers=-1)


def check_agreement(points: np.ndarray) -> None:
    """The peers compute the same thing: equal EMST lengths and k-NN distances."""
    ours = pdl.euclidean_mst(points).total_length
    theirs = float(scipy_emst(points).sum())
    mlpacks = float(mlpack.emst(input_=points)["output"][:, 2].sum())
    log(f"EMST total length: pydelaunay {ours!r}, scipy {theirs!r}, mlpack {mlpacks!r}")
    assert abs(ours - theirs) <= 1e-9 * theirs and abs(ours - mlpacks) <= 1e-9 * theirs
    distances = pdl.knn(points, K)[1]
    assert np.array_equal(distances, kdtree_knn(points)[0][:, 1:]), "k-NN distances differ"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--n", type=positive_int, default=1_000_000)
    parser.add_argument("--repeat", type=positive_int, default=None)
    parser.add_argument("--json", type=Path, default=HERE / "results_proximity.json")
    args = parser.parse_args()
    n = args.n
    repeats = args.repeat or default_repeats(n)
    points = np.random.default_rng(SEED).random((n, 2))
    check_agreement(points)

    def fresh() -> pdl.Delaunay:
        return pdl.Delaunay(points)

    seconds: dict[str, float] = {}  # best of R: on a shared machine the least disturbed run
    medians: dict[str, float] = {}
    setups: dict[str, float] = {}  # the Delaunay built before each task on top of it
    jobs: dict[str, tuple[Callable[..., Any], Callable[[], Any] | None]] = {
        "pdl.Delaunay": (fresh, None),
        "pdl.euclidean_mst": (lambda: pdl.euclidean_mst(points), None),
        "mlpack.emst": (lambda: mlpack.emst(input_=points), None),
        "scipy Delaunay + csgraph MST": (lambda: scipy_emst(points), None),
        f"pdl.knn k={K}": (lambda: pdl.knn(points, K), None),
        f"cKDTree build + query k={K}": (lambda: kdtree_knn(points), None),
        "pdl.nearest_neighbors(tri)": (pdl.nearest_neighbors, fresh),
        "pdl.largest_empty_circle(tri)": (pdl.largest_empty_circle, fresh),
    }
    for name, (run, setup) in jobs.items():
        log(f"{name} x{repeats} ...")
        seconds[name], medians[name], setup_seconds = timed(run, repeats, setup)
        if setup_seconds is not None:
            setups[name] = setup_seconds

    delaunay = seconds["pdl.Delaunay"]
    rows = [[name, milliseconds(s), milliseconds(medians[name])] for name, s in seconds.items()]
    print(f"uniform points: n = {n:,}, best and median of {repeats}; ratios of the best\n")
    print(markdown_table(["task", "best ms", "median ms"], rows))
    ratios = [
        ("EMST: mlpack / pydelaunay", seconds["mlpack.emst"], seconds["pdl.euclidean_mst"]),
        (
            "EMST: scipy / pydelaunay",
            seconds["scipy Delaunay + csgraph MST"],
            seconds["pdl.euclidean_mst"],
        ),
        (
            f"k-NN k={K}: cKDTree / pydelaunay",
            seconds[f"cKDTree build + query k={K}"],
            seconds[f"pdl.knn k={K}"],
        ),
        *(
            (f"{name} / its Delaunay", seconds[name], setups[name])
            for name in ("pdl.nearest_neighbors(tri)", "pdl.largest_empty_circle(tri)")
        ),
        ("nearest neighbours / pdl.Delaunay row", seconds["pdl.nearest_neighbors(tri)"], delaunay),
        (
            "largest empty circle / pdl.Delaunay row",
            seconds["pdl.largest_empty_circle(tri)"],
            delaunay,
        ),
    ]
    print()
    print(markdown_table(["ratio", "value"], [[name, ratio(a, b)] for name, a, b in ratios]))
    from importlib.metadata import version

    record = {
        "environment": ", ".join(f"{p} {version(p)}" for p in PACKAGES),
        "n": n,
        "repeats": repeats,
        "seconds": seconds,
        "median_seconds": medians,
        "setup_seconds": setups,
        "ratios": {name: a / b for name, a, b in ratios},
    }
    args.json.write_text(json.dumps(record, indent=1) + "\n")
    log(f"wrote {args.json}")


if __name__ == "__main__":
    main()
