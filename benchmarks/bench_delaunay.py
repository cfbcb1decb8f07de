"""Delaunay benchmark: pydelaunay against CGAL in C++, Triangle and scipy.spatial.

Every peer triangulates the same points in one run and returns triangles and neighbors:

- pydelaunay: ``pdl.Delaunay(points)``, then ``.simplices`` and ``.neighbors``.
- CGAL sorted_plain, range_info: ``cgal_baseline.cpp`` (best of R, in process; see its header).
- triangle: ``triangle.triangulate({"vertices": points}, "Qzn")``.
- scipy: ``scipy.spatial.Delaunay(points)``, then ``.simplices`` and ``.neighbors``.

Inputs are uniform random points in the unit square and a 1000 x 1000 integer grid (many
cocircular points). Python peers report the median of R runs. The peak memory of pydelaunay
beyond its input is measured in a fresh interpreter per input.

Usage::

    python benchmarks/bench_delaunay.py                 # 10k, 100k, 1M, 10M and grid
    python benchmarks/bench_delaunay.py --quick         # 10k, 100k and grid
    python benchmarks/bench_delaunay.py --sizes 1M,grid --repeat 5 --json results.json
"""

from __future__ import annotations

import argparse
import functools
import json
import sys
import tempfile
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np
import scipy.spatial
import triangle

import pydelaunay as pdl
from _common import (
    SEED,
    baseline_cgal_version,
    build_baseline,
    default_repeats,
    environment,
    listed,
    log,
    markdown_table,
    milliseconds,
    positive_int,
    ratio,
    run_text,
    time_median,
)

UNIFORM_SIZES = {"10k": 10_000, "100k": 100_000, "1M": 1_000_000, "10M": 10_000_000}
GRID_SIDE = 1000
DEFAULT_SIZES = ("10k", "100k", "1M", "10M", "grid")
QUICK_SIZES = ("10k", "100k", "grid")
SCIPY_SKIPPED_FROM = 10_000_000  # qhull takes minutes here
PACKAGES = ("pydelaunay", "triangle", "scipy", "numpy")

PYDELAUNAY = "pydelaunay"
SORTED_PLAIN = "sorted_plain"
RANGE_INFO = "range_info"
TRIANGLE = "triangle"
SCIPY = "scipy"
PEERS = (PYDELAUNAY, SORTED_PLAIN, RANGE_INFO, TRIANGLE, SCIPY)
# (column, a, b): time of a over time of b. pydelaunay over CGAL's paths reads as overhead,
# the other peers over pydelaunay as pydelaunay's speed-up.
RATIOS = (
    ("pydelaunay / sorted_plain", PYDELAUNAY, SORTED_PLAIN),
    ("pydelaunay / range_info", PYDELAUNAY, RANGE_INFO),
    ("speed-up vs triangle", TRIANGLE, PYDELAUNAY),
    ("speed-up vs scipy", SCIPY, PYDELAUNAY),
)

Points = np.ndarray
# (the peer's result object, simplices, neighbors): the object is returned too so that its
# destruction falls outside the timing, as in the C++ baseline.
Faces = tuple[object, np.ndarray, np.ndarray]

# Runs in a fresh interpreter, so the memory it reads belongs to one triangulation alone. The
# peak is VmHWM, the peak RSS of this process's own address space: getrusage's ru_maxrss would
# carry over the (larger) peak of the benchmark process that spawned it. Writing 5 to clear_refs
# resets VmHWM to the current RSS, so the peak counts only what the triangulation adds.
MEMORY_PROBE = """
import os, sys
import numpy as np
import pydelaunay as pdl
points = np.fromfile(sys.argv[1]).reshape(-1, 2)
with open("/proc/self/statm") as statm:
    before = int(statm.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")
with open("/proc/self/clear_refs", "w") as clear_refs:
    clear_refs.write("5")
tri = pdl.Delaunay(points)
tri.simplices, tri.neighbors
with open("/proc/self/status") as status:
    peak = 1024 * int(status.read().split("VmHWM:")[1].split()[0])
print((peak - before) / len(points))
"""


@dataclass
class Result:
    """The timings of every peer on one input."""

    label: str
    name: str
    n: int
    repeats: int
    seconds: dict[str, float | None] = field(default_factory=dict)  # None: skipped
    faces: dict[str, int] = field(default_factory=dict)
    bytes_per_point: float | None = None


def make_points(label: str) -> Points:
    """The input called `label`: a uniform size ("10k", ...) or "grid"."""
    if label == "grid":
        return np.indices((GRID_SIDE, GRID_SIDE), dtype=np.float64).reshape(2, -1).T.copy()
    return np.random.default_rng(SEED).random((UNIFORM_SIZES[label], 2))


def input_name(label: str) -> str:
    return f"grid {GRID_SIDE}x{GRID_SIDE}" if label == "grid" else f"uniform {label}"


def run_pydelaunay(points: Points) -> Faces:
    tri = pdl.Delaunay(points)
    return tri, tri.simplices, tri.neighbors


def run_triangle(points: Points) -> Faces:
    out = triangle.triangulate({"vertices": points}, "Qzn")
    return out, out["triangles"], out["neighbors"]


def run_scipy(points: Points) -> Faces:
    tri = scipy.spatial.Delaunay(points)
    return tri, tri.simplices, tri.neighbors


PYTHON_PEERS: dict[str, Callable[[Points], Faces]] = {
    PYDELAUNAY: run_pydelaunay,
    TRIANGLE: run_triangle,
    SCIPY: run_scipy,
}


def run_baseline(binary: Path, points_file: Path, repeats: int) -> dict[str, float]:
    """Best-of-`repeats` seconds of both CGAL paths, and their triangle count ("faces")."""
    result: dict[str, float] = json.loads(run_text([str(binary), str(points_file), str(repeats)]))
    return result


def peak_bytes_per_point(points_file: Path) -> float:
    return float(run_text([sys.executable, "-c", MEMORY_PROBE, str(points_file)]))


def bench_input(label: str, args: argparse.Namespace, binary: Path, workdir: Path) -> Result:
    points = make_points(label)
    n = len(points)
    result = Result(label, input_name(label), n, args.repeat or default_repeats(n))
    points_file = workdir / f"{label}.bin"
    points.tofile(points_file)
    skip_scipy = n >= SCIPY_SKIPPED_FROM and not args.scipy_10m

    for peer, run in PYTHON_PEERS.items():
        if peer == SCIPY and skip_scipy:
            log(f"[{label}] {peer}: skipped (--scipy-10m to include)")
            result.seconds[peer] = None
            continue
        log(f"[{label}] {peer} x{result.repeats} ...")
        result.seconds[peer], result.faces[peer] = time_median(
            functools.partial(run, points), result.repeats
        )

    log(f"[{label}] CGAL C++ baseline x{result.repeats} ...")
    baseline = run_baseline(binary, points_file, result.repeats)
    for path in (SORTED_PLAIN, RANGE_INFO):
        result.seconds[path] = float(baseline[path])
        result.faces[path] = int(baseline["faces"])

    log(f"[{label}] pydelaunay peak memory ...")
    result.bytes_per_point = peak_bytes_per_point(points_file)
    points_file.unlink()
    warn_if_faces_differ(result)
    return result


def warn_if_faces_differ(result: Result) -> None:
    if len(set(result.faces.values())) > 1:
        log(f"[{result.label}] warning: triangle counts differ: {result.faces}")


def micros_per_point(seconds: float | None, n: int) -> str:
    return "skipped" if seconds is None else f"{1e6 * seconds / n:.3f}"


def times_table(results: Sequence[Result]) -> str:
    header = ["input", "n", "R", *(f"{p} ms" for p in PEERS), *(name for name, _, _ in RATIOS)]
    return markdown_table(header, [times_row(r) for r in results])


def times_row(r: Result) -> list[str]:
    times = [milliseconds(r.seconds[p]) for p in PEERS]
    ratios = [ratio(r.seconds[a], r.seconds[b]) for _, a, b in RATIOS]
    return [r.name, f"{r.n:,}", str(r.repeats), *times, *ratios]


def per_point_table(results: Sequence[Result]) -> str:
    header = ["input", *(f"{p} µs/pt" for p in PEERS), "pydelaunay peak bytes/pt"]
    rows = [
        [r.name, *(micros_per_point(r.seconds[p], r.n) for p in PEERS), f"{r.bytes_per_point:.0f}"]
        for r in results
    ]
    return markdown_table(header, rows)


def report(results: Sequence[Result], env: str) -> str:
    return "\n".join(
        [
            env,
            "",
            "Time to triangles and neighbors (Python peers: median of R runs; "
            "CGAL C++: best of R in one process)",
            "",
            times_table(results),
            "",
            "a / b: time of a over time of b (1.00x = as fast as CGAL in C++); "
            "speed-up: peer's time over pydelaunay's.",
            "",
            "Time per point (n log n growth shows as a slow rise down a column) and "
            "pydelaunay's peak memory beyond the input array (target: <= 200 bytes/pt at 1M)",
            "",
            per_point_table(results),
        ]
    )


def parse_args(argv: Sequence[str] | None = None) -> argparse.Namespace:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--sizes", help=f"comma-separated, among {listed(DEFAULT_SIZES)}")
    parser.add_argument("--quick", action="store_true", help=f"only {listed(QUICK_SIZES)}")
    parser.add_argument(
        "--repeat", type=positive_int, help="runs per peer (default 5, 3 at 1M, 1 at 10M)"
    )
    parser.add_argument("--scipy-10m", action="store_true", help="also run scipy at 10M points")
    parser.add_argument("--json", type=Path, metavar="PATH", help="save the results here")
    args = parser.parse_args(argv)
    args.labels = selected_labels(parser, args)
    return args


def selected_labels(parser: argparse.ArgumentParser, args: argparse.Namespace) -> list[str]:
    if args.sizes is None:
        return list(QUICK_SIZES if args.quick else DEFAULT_SIZES)
    labels = [s.strip() for s in args.sizes.split(",") if s.strip()]
    unknown = [s for s in labels if s not in DEFAULT_SIZES]
    if unknown:
        parser.error(f"--sizes: unknown {listed(unknown)}; choose among {listed(DEFAULT_SIZES)}")
    return labels


def main(argv: Sequence[str] | None = None) -> None:
    args = parse_args(argv)
    binary = build_baseline()
    with tempfile.TemporaryDirectory(prefix="bench_delaunay_") as tmp:
        results = [bench_input(label, args, binary, Path(tmp)) for label in args.labels]
    env = environment(PACKAGES, baseline_cgal_version(binary))
    print(report(results, env))
    if args.json:
        payload = {"environment": env, "results": [asdict(r) for r in results]}
        args.json.write_text(json.dumps(payload, indent=2) + "\n")
        log(f"saved {args.json}")


if __name__ == "__main__":
    main()
