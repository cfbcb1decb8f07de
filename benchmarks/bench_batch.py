"""Batch benchmark: pydelaunay.triangulate_many against per-set loops and a C++ CGAL loop.

Every peer triangulates the same batch of uniform random point sets in one run and returns
triangles (and neighbors where the peer has them):

- batch wN: ``pdl.triangulate_many((points, offsets), workers=N)``, N = 1, 2 (and every core).
- batch list: the same from a list of (n, 2) arrays, workers=1 (the list-input overhead).
- CGAL range_info, range_plain, range_filtered: ``cgal_batch_baseline.cpp``, one thread (best of
  R, in process); range_filtered is range_info with pydelaunay's predicates (FilteredKernel).
- loop Delaunay: ``[pdl.Delaunay(s) for s in sets]``.
- loop triangle: ``[triangle.triangulate({"vertices": s}, "Qzn") for s in sets]``.

Polygons with a hole each: ``pdl.triangulate_many_polygons`` against a loop over
``pdl.triangulate_polygon``.

Python peers report the median (and the best) of R runs. The scaling ratio w1 / w2 is measured
R times, each pair back to back, and reported as best and median: other processes share the
cores. With ``--dask``, a bag of sets made inside the workers is triangulated on a
distributed.LocalCluster of 1 and then 2 worker processes (one thread each).

Usage::

    python benchmarks/bench_batch.py                  # 10k x 100 and 100k x 10 points
    python benchmarks/bench_batch.py --quick          # 1k x 100 and 10k x 10
    python benchmarks/bench_batch.py --dask --repeat 5
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import tempfile
import time
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import triangle

import pydelaunay as pdl
from _common import (
    HERE,
    SEED,
    baseline_cgal_version,
    build_baseline,
    environment,
    log,
    markdown_table,
    positive_int,
    run_text,
)

PACKAGES = ("pydelaunay", "triangle", "numpy")
WORKLOADS = {"full": ((10_000, 100), (100_000, 10)), "quick": ((1_000, 100), (10_000, 10))}


def make_batch(sets: int, n: int, seed: int = SEED) -> tuple[np.ndarray, np.ndarray]:
    points = np.random.default_rng(seed).random((sets * n, 2))
    return points, np.arange(0, sets * n + 1, n, dtype=np.int64)


def timings(run: Callable[[], Any], repeats: int) -> list[float]:
    """Seconds of each of `repeats` calls of `run`; the result is dropped outside the timing."""
    seconds = []
    for _ in range(repeats):
        start = time.perf_counter()
        result = run()
        seconds.append(time.perf_counter() - start)
        del result
    return seconds


def cgal_baseline(
    binary: Path, points: np.ndarray, offsets: np.ndarray, repeats: int
) -> dict[str, float]:
    with tempfile.NamedTemporaryFile(suffix=".bin") as f:
        np.array([len(offsets) - 1, len(points)], dtype=np.int64).tofile(f)
        offsets.tofile(f)
        points.tofile(f)
        f.flush()
        result: dict[str, float] = json.loads(run_text([str(binary), f.name, str(repeats)]))
    return result


def bench_workload(sets: int, n: int, repeats: int, binary: Path) -> dict[str, Any]:
    points, offsets = make_batch(sets, n)
    as_list = [points[offsets[k] : offsets[k + 1]] for k in range(sets)]
    label = f"{sets:,} sets x {n} points"
    times: dict[str, list[float]] = {}

    def batch(workers: int | None) -> Callable[[], Any]:
        return lambda: pdl.triangulate_many((points, offsets), workers=workers)

    log(f"[{label}] batch w1 / w2, {repeats} pairs ...")
    times["batch w1"], times["batch w2"] = [], []
    cpu_over_wall = []
    for _ in range(repeats):  # back to back, so each ratio sees the same load
        times["batch w1"] += timings(batch(1), 1)
        cpu = time.process_time()
        times["batch w2"] += timings(batch(2), 1)
        cpu_over_wall.append((time.process_time() - cpu) / times["batch w2"][-1])
    log(f"[{label}] batch, every core; batch from a list ...")
    times["batch all cores"] = timings(batch(None), repeats)
    times["batch list w1"] = timings(lambda: pdl.triangulate_many(as_list, workers=1), repeats)
    log(f"[{label}] CGAL C++ loop ...")
    cgal = cgal_baseline(binary, points, offsets, repeats)
    times["CGAL range_info"] = [cgal["range_info"]]
    times["CGAL range_plain"] = [cgal["range_plain"]]
    times["CGAL range_filtered"] = [cgal["range_filtered"]]
    loop_repeats = min(3, max(1, repeats // 2))  # the loops take seconds each
    log(f"[{label}] loops over pdl.Delaunay and triangle.triangulate x{loop_repeats} ...")
    times["loop Delaunay"] = timings(
        lambda: [pdl.Delaunay(s).simplices for s in as_list], loop_repeats
    )
    times["loop triangle"] = timings(
        lambda: [triangle.triangulate({"vertices": s}, "Qzn") for s in as_list], loop_repeats
    )
    check = pdl.triangulate_many((points, offsets))
    if len(check.simplices) != int(cgal["faces"]):
        log(f"[{label}] warning: {len(check.simplices)} triangles, CGAL made {cgal['faces']}")
    scaling = [a / b for a, b in zip(times["batch w1"], times["batch w2"])]
    return {
        "label": label,
        "sets": sets,
        "n": n,
        "repeats": repeats,
        "times": times,
        "w1_over_w2": scaling,
        # Near 2: both threads ran all along, so a w1 / w2 short of 2 is other load on the cores.
        "w2_cpu_over_wall": cpu_over_wall,
    }


def best(values: Sequence[float]) -> float:
    return min(values)


def median(values: Sequence[float]) -> float:
    return statistics.median(values)


def times_table(results: Sequence[dict[str, Any]]) -> str:
    peers = list(results[0]["times"])
    header = ["peer", *(f"{r['label']}: median ms (best)" for r in results)]
    rows = [
        [
            p,
            *(
                f"{1e3 * median(r['times'][p]):,.1f} ({1e3 * best(r['times'][p]):,.1f})"
                for r in results
            ),
        ]
        for p in peers
    ]
    return markdown_table(header, rows)


def _med(r: dict[str, Any], peer: str) -> float:
    return median(r["times"][peer])


def _best(r: dict[str, Any], peer: str) -> float:
    return best(r["times"][peer])


def _speedup(peer: str) -> Callable[[dict[str, Any]], str]:
    return lambda r: f"{_med(r, peer) / _med(r, 'batch all cores'):.2f}x"


def _overhead(peer: str) -> Callable[[dict[str, Any]], str]:
    """Microseconds per set beyond the C++ loop's with the same predicates (best times: the
    least-disturbed runs)."""
    return lambda r: f"{1e6 * (_best(r, peer) - _best(r, 'CGAL range_filtered')) / r['sets']:.2f}"


def targets_table(results: Sequence[dict[str, Any]]) -> str:
    measures: list[tuple[str, Callable[[dict[str, Any]], str]]] = [
        ("loop triangle / batch (all cores)", _speedup("loop triangle")),
        ("loop Delaunay / batch (all cores)", _speedup("loop Delaunay")),
        (
            "w1 / w2 (best, median of pairs)",
            lambda r: f"{max(r['w1_over_w2']):.2f}x, {median(r['w1_over_w2']):.2f}x",
        ),
        (
            "w2 process CPU / wall time (best, median)",
            lambda r: f"{max(r['w2_cpu_over_wall']):.2f}, {median(r['w2_cpu_over_wall']):.2f}",
        ),
        (
            "batch w1 / CGAL range_info (best)",
            lambda r: f"{_best(r, 'batch w1') / _best(r, 'CGAL range_info'):.2f}x",
        ),
        (
            "batch w1 / CGAL range_filtered (best)",
            lambda r: f"{_best(r, 'batch w1') / _best(r, 'CGAL range_filtered'):.2f}x",
        ),
        ("overhead per set, w1 best - CGAL range_filtered (µs)", _overhead("batch w1")),
        ("overhead per set, list w1 best - CGAL range_filtered (µs)", _overhead("batch list w1")),
        ("batch w1 per set, best (µs)", lambda r: f"{1e6 * _best(r, 'batch w1') / r['sets']:.2f}"),
    ]
    header = ["measure", *(r["label"] for r in results)]
    return markdown_table(header, [[name, *(f(r) for r in results)] for name, f in measures])


# -- polygons -----------------------------------------------------------------------------------


def make_polygons(
    count: int, k: int, seed: int = SEED
) -> list[tuple[np.ndarray, list[np.ndarray]]]:
    """Star-shaped rings of k vertices with a square hole each."""
    rng = np.random.default_rng(seed)
    angles = np.linspace(0, 2 * np.pi, k, endpoint=False)
    hole = [np.array([[-0.2, -0.2], [0.2, -0.2], [0.2, 0.2], [-0.2, 0.2]])]
    radii = 1 + 0.5 * rng.random((count, k))
    return [(np.stack([r * np.cos(angles), r * np.sin(angles)], axis=1), hole) for r in radii]


def bench_polygons(count: int, k: int, repeats: int) -> dict[str, Any]:
    polygons = make_polygons(count, k)
    label = f"{count:,} polygons of {k} + 4 vertices"
    log(f"[{label}] polygon batch and loop ...")
    times = {
        "batch w1": timings(lambda: pdl.triangulate_many_polygons(polygons, workers=1), repeats),
        "batch all cores": timings(lambda: pdl.triangulate_many_polygons(polygons), repeats),
        "loop triangulate_polygon": timings(
            lambda: [pdl.triangulate_polygon(e, h).simplices for e, h in polygons],
            min(3, repeats),
        ),
    }
    return {"label": label, "times": times}


def polygons_table(result: dict[str, Any]) -> str:
    t = result["times"]
    loop = median(t["loop triangulate_polygon"])
    rows = [
        [peer, f"{1e3 * median(v):,.1f}", f"{1e3 * best(v):,.1f}", f"{loop / median(v):.2f}x"]
        for peer, v in t.items()
    ]
    return markdown_table([result["label"], "median ms", "best ms", "loop / this"], rows)


# -- dask ---------------------------------------------------------------------------------------


def _make_sets(seeds: Sequence[int], per_partition: int, n: int) -> list[np.ndarray]:
    (seed,) = seeds
    points = np.random.default_rng(seed).random((per_partition * n, 2))
    return [points[k * n : (k + 1) * n] for k in range(per_partition)]


def _count(batches: Sequence[pdl.DelaunayBatch]) -> list[int]:
    return [sum(len(b.simplices) for b in batches)]


def bench_dask(partitions: int, per_partition: int, n: int, repeats: int) -> dict[str, Any]:
    import dask.bag as db
    import distributed

    import pydelaunay.dask as pdask

    label = f"{partitions * per_partition:,} sets x {n} points in {partitions} partitions"
    times: dict[str, list[float]] = {}
    for workers in (1, 2):
        log(f"[dask] {workers} worker process(es), {label}, x{repeats} ...")
        with (
            distributed.LocalCluster(
                n_workers=workers,
                processes=True,
                threads_per_worker=1,
                host="127.0.0.1",
                dashboard_address=None,
            ) as cluster,
            distributed.Client(cluster) as client,
        ):
            client.run(lambda: __import__("pydelaunay"))  # imports outside the timing

            def run() -> int:
                bag = db.from_sequence(range(partitions), npartitions=partitions)
                sets = bag.map_partitions(_make_sets, per_partition, n)
                return int(pdask.triangulate_bag(sets).map_partitions(_count).sum().compute())

            run()  # warm-up: the workers import and cache the functions
            times[f"{workers} worker"] = timings(run, repeats)
    return {
        "label": label,
        "times": times,
        "ratio_best": best(times["1 worker"]) / best(times["2 worker"]),
        "ratio_median": median(times["1 worker"]) / median(times["2 worker"]),
    }


def parse_args(argv: Sequence[str] | None = None) -> argparse.Namespace:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--quick", action="store_true", help="smaller batches")
    parser.add_argument("--repeat", type=positive_int, default=5, help="runs per peer (default 5)")
    parser.add_argument("--dask", action="store_true", help="also the LocalCluster scaling")
    parser.add_argument(
        "--json",
        type=Path,
        default=HERE / "results_batch.json",
        metavar="PATH",
        help="results file",
    )
    return parser.parse_args(argv)


def main(argv: Sequence[str] | None = None) -> None:
    args = parse_args(argv)
    binary = build_baseline("cgal_batch_baseline")
    results = [
        bench_workload(s, n, args.repeat, binary)
        for s, n in WORKLOADS["quick" if args.quick else "full"]
    ]
    env = environment(PACKAGES, baseline_cgal_version(binary))
    polygons = bench_polygons(500 if args.quick else 5_000, 40, args.repeat)
    lines = [
        env,
        "",
        times_table(results),
        "",
        targets_table(results),
        "",
        polygons_table(polygons),
    ]
    dask_result = None
    if args.dask:
        dask_result = bench_dask(
            8 if args.quick else 16, 2_000 if args.quick else 12_500, 50, args.repeat
        )
        t = dask_result["times"]
        lines += [
            "",
            markdown_table(
                ["dask, " + dask_result["label"], "1 worker ms", "2 workers ms", "1 / 2"],
                [
                    [
                        "median",
                        f"{1e3 * median(t['1 worker']):,.0f}",
                        f"{1e3 * median(t['2 worker']):,.0f}",
                        f"{dask_result['ratio_median']:.2f}x",
                    ],
                    [
                        "best",
                        f"{1e3 * best(t['1 worker']):,.0f}",
                        f"{1e3 * best(t['2 worker']):,.0f}",
                        f"{dask_result['ratio_best']:.2f}x",
                    ],
                ],
            ),
        ]
    print("\n".join(lines))
    payload = {
        "environment": env,
        "argv": sys.argv[1:],
        "results": results,
        "polygons": polygons,
        "dask": dask_result,
    }
    args.json.write_text(json.dumps(payload, indent=2) + "\n")
    log(f"saved {args.json}")


if __name__ == "__main__":
    main()
