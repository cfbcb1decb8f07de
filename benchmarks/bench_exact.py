"""Exact arithmetic: GMP against Boost.Multiprecision, on the workloads where it runs most.

pydelaunay's predicates are CGAL's filtered ones: an interval computation in doubles first and,
only where that cannot decide a sign, exact arithmetic (CGAL's Mpzf over GMP's mpn layer in a
GMP build, CGAL's MP_Float without GMP). Crossings of constraints and their snap rounding
compute in exact rationals (GMP's mpq, or without GMP a quotient of Boost.Multiprecision's
cpp_int). Which of the two a build uses is fixed when it is configured:
``-DPYDELAUNAY_EXACT=gmp|boost`` (cmake/PydelaunayCGAL.cmake; ``_core.EXACT_ARITHMETIC`` says
which a build has).

The workloads, each on every build:

- grid: ``Delaunay`` of the 1000 x 1000 integer grid (every cell's four corners are cocircular:
  those in-circle tests are exactly zero, and each one falls back to exact arithmetic);
- circle: ``Delaunay`` of 200,000 points on the unit circle rounded to doubles (in-circle
  determinants within rounding of zero);
- soup: ``ConstrainedDelaunay`` of 100,000 random segments of length 0.004 (bench_constrained's
  soup: each crossing computed exactly and snap rounded);
- refine: the unit square refined to 20.6 degrees and about 1.2 million triangles;
- uniform: ``Delaunay`` of 1 million uniform random points, where the filter decides almost
  every test (the control).

The builds run in alternating rounds, each in its own Python process (the checkout's .py files
beside that build's extension); the median of the rounds. The triangulations of every build are
checked to be identical. Usage::

    python benchmarks/bench_exact.py        # configures and builds build/exact-gmp and
                                            # build/exact-boost (the _core target) if missing
    python benchmarks/bench_exact.py --repeat 5 --json results_exact.json
    python benchmarks/bench_exact.py --build gmp=build/dev --build boost=build/boost
"""

from __future__ import annotations

import argparse
import hashlib
import json
import os
import platform
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable, Sequence
from importlib.metadata import version
from pathlib import Path
from typing import Any

import numpy as np

from _common import HERE, SEED, log, markdown_table, positive_int

ROOT = HERE.parent
BACKENDS = ("gmp", "boost")
TASKS = ("grid", "circle", "soup", "refine", "uniform")
NAMES = {
    "grid": "grid 1000 x 1000",
    "circle": "200k points on a circle",
    "soup": "soup of 100k crossing segments",
    "refine": "square refined to 20.6°, 1.2M triangles",
    "uniform": "uniform 1M",
}


# -- the worker: one task on the pydelaunay found first on sys.path ------------------------


def workload(task: str) -> Callable[[], Any]:
    """A call that runs `task` and returns its result's (points, triangles)."""
    import pydelaunay as pdl
    from bench_constrained import MIN_ANGLE, SQUARE, SoupSize, make_soup
    from bench_delaunay import make_points

    rng = np.random.default_rng(SEED)
    if task in ("grid", "uniform"):
        points = make_points("grid" if task == "grid" else "1M")
        return lambda: (points, pdl.Delaunay(points).simplices)
    if task == "circle":
        angles = rng.random(200_000) * 2 * np.pi
        points = np.column_stack([np.cos(angles), np.sin(angles)])
        return lambda: (points, pdl.Delaunay(points).simplices)
    if task == "soup":
        soup = make_soup(SoupSize(100_000, 0.004))

        def run_soup() -> Any:
            cdt = pdl.ConstrainedDelaunay(soup.points, soup.segments)
            return cdt.points, cdt.simplices

        return run_soup

    def run_refine() -> Any:
        mesh = pdl.triangulate_polygon(SQUARE).refine(MIN_ANGLE, max_area=1.0 / 0.8e6)
        return mesh.points, mesh.simplices

    return run_refine


def worker(task: str, backend: str) -> None:
    """Times `task` once and prints its seconds and a digest of its result, as JSON."""
    from pydelaunay import _core

    if _core.EXACT_ARITHMETIC != backend:
        sys.exit(
            f"bench_exact: this build's exact arithmetic is {_core.EXACT_ARITHMETIC}, not {backend}"
        )
    run = workload(task)
    start = time.perf_counter()
    points, triangles = run()
    seconds = time.perf_counter() - start
    digest = hashlib.sha256(np.ascontiguousarray(points).tobytes())
    digest.update(np.ascontiguousarray(triangles).tobytes())
    print(
        json.dumps({"seconds": seconds, "triangles": len(triangles), "digest": digest.hexdigest()})
    )


# -- the driver ------------------------------------------------------------------------------


def build(backend: str, folder: Path) -> Path:
    """The extension of `folder`, configured with PYDELAUNAY_EXACT=`backend` and built if needed."""
    import pybind11

    if not (folder / "CMakeCache.txt").exists():
        log(f"[build] configuring {folder} (PYDELAUNAY_EXACT={backend}) ...")
        generator = ["-G", "Ninja"] if shutil.which("ninja") else []
        subprocess.run(
            ["cmake", "-S", str(ROOT), "-B", str(folder), *generator, "-DCMAKE_BUILD_TYPE=Release",
             f"-DPYDELAUNAY_EXACT={backend}", f"-Dpybind11_DIR={pybind11.get_cmake_dir()}",
             f"-DPython_EXECUTABLE={sys.executable}"],
            check=True, stdout=subprocess.DEVNULL,
        )  # fmt: skip
    log(f"[build] {folder}: the _core target (a few minutes from scratch) ...")
    subprocess.run(["cmake", "--build", str(folder), "--target", "_core"], check=True,
                   stdout=subprocess.DEVNULL)  # fmt: skip
    (extension,) = folder.glob("_core*.so")
    return extension


def package(extension: Path, parent: Path) -> Path:
    """A folder holding pydelaunay: the checkout's Python files and `extension`."""
    shutil.copytree(
        ROOT / "python" / "pydelaunay",
        parent / "pydelaunay",
        ignore=shutil.ignore_patterns("_core*.so", "__pycache__"),
    )
    shutil.copy2(extension, parent / "pydelaunay")
    return parent


def run_worker(folder: Path, task: str, backend: str) -> dict[str, Any]:
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(folder), str(HERE)])}
    command = [sys.executable, str(Path(__file__).resolve()), "--worker", task, backend]
    out = subprocess.run(command, check=True, capture_output=True, text=True, env=env, cwd=HERE)
    return json.loads(out.stdout)


def measure(folders: dict[str, Path], tasks: Sequence[str], repeats: int) -> dict[str, Any]:
    """Median seconds of each task on each build, the builds taken in turn each round."""
    results: dict[str, Any] = {}
    for task in tasks:
        seconds: dict[str, list[float]] = {backend: [] for backend in folders}
        digests: dict[str, str] = {}
        triangles = 0
        for round_ in range(repeats):
            order = list(folders) if round_ % 2 == 0 else list(reversed(folders))
            for backend in order:
                log(f"[{task}] {backend}, round {round_ + 1} of {repeats} ...")
                out = run_worker(folders[backend], task, backend)
                seconds[backend].append(out["seconds"])
                digests[backend] = out["digest"]
                triangles = out["triangles"]
        if len(set(digests.values())) != 1:
            raise SystemExit(f"bench_exact: the builds' results differ on {task}: {digests}")
        results[task] = {
            "triangles": triangles,
            "seconds": {backend: statistics.median(s) for backend, s in seconds.items()},
        }
    return results


def table(results: dict[str, Any], backends: Sequence[str]) -> str:
    first, *others = backends
    header = [
        "input",
        "triangles",
        *(f"{b} ms" for b in backends),
        *(f"{o} / {first}" for o in others),
    ]
    rows = []
    for task, r in results.items():
        if task not in TASKS:
            continue
        s = r["seconds"]
        rows.append(
            [NAMES[task], f"{r['triangles']:,}", *(f"{1e3 * s[b]:,.0f}" for b in backends),
             *(f"{s[o] / s[first]:.2f}x" for o in others)]
        )  # fmt: skip
    return markdown_table(header, rows)


def describe(folders: dict[str, Path]) -> str:
    """Which CGAL each build found, and the Python side."""
    cgal = {}
    for backend, folder in folders.items():
        cache = (folder / "CMakeCache.txt").read_text()
        cgal[backend] = next(
            (line.split("=", 1)[1] for line in cache.splitlines() if line.startswith("CGAL_DIR:")),
            "?",
        )
    builds = "; ".join(f"{b}: CGAL of {c}" for b, c in cgal.items())
    return (
        f"numpy {version('numpy')}, Python {platform.python_version()}, {platform.machine()}, "
        f"{os.cpu_count()} cores; {builds}"
    )


def parse_args(argv: Sequence[str] | None) -> argparse.Namespace:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument(
        "--build",
        action="append",
        default=[],
        metavar="BACKEND=FOLDER",
        help="a CMake build folder of that backend (default: build/exact-gmp, build/exact-boost)",
    )
    parser.add_argument("--tasks", nargs="+", choices=TASKS, default=list(TASKS))
    parser.add_argument("--repeat", type=positive_int, default=3, help="rounds (default 3)")
    parser.add_argument("--json", type=Path, help="also write the results to this file")
    parser.add_argument("--worker", nargs=2, metavar=("TASK", "BACKEND"), help=argparse.SUPPRESS)
    return parser.parse_args(argv)


def main(argv: Sequence[str] | None = None) -> None:
    args = parse_args(argv)
    if args.worker:
        worker(*args.worker)
        return
    given = dict(item.split("=", 1) for item in args.build)
    unknown = set(given) - set(BACKENDS)
    if unknown:
        raise SystemExit(
            f"bench_exact: --build takes {' or '.join(BACKENDS)}=FOLDER, not {unknown}"
        )
    folders = {b: Path(given.get(b, ROOT / "build" / f"exact-{b}")).resolve() for b in BACKENDS}
    with tempfile.TemporaryDirectory() as temporary:
        packages = {}
        for backend, folder in folders.items():
            (Path(temporary) / backend).mkdir()
            packages[backend] = package(build(backend, folder), Path(temporary) / backend)
        results: dict[str, Any] = {"environment": describe(folders)}
        results.update(measure(packages, args.tasks, args.repeat))
    print(table(results, BACKENDS), end="\n\n")
    print(results["environment"])
    if args.json:
        saved = json.loads(args.json.read_text()) if args.json.exists() else {}
        args.json.write_text(json.dumps({**saved, **results}, indent=2) + "\n")


if __name__ == "__main__":
    main()
