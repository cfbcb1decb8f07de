"""Interpolation benchmark: pydelaunay.interpolate.griddata against scipy.interpolate.griddata.

Scattered points uniform in the unit square with the values of a smooth function, interpolated
onto a square grid over the unit square (``griddata(points, values, (X, Y), method=...)``, the
triangulation or tree included), for ``method="linear"`` and ``"nearest"``. Both results are
checked to agree (to 1e-9 for linear, exactly for nearest). ``method="natural"`` (Sibson's, which
scipy has not) is timed against pydelaunay's own ``"linear"``. Medians of R runs (one run of
scipy's at a million points, which takes tens of seconds). Usage::

    python benchmarks/bench_interpolate.py           # 100k onto 500 x 500, 1M onto 1000 x 1000
    python benchmarks/bench_interpolate.py --quick   # 10k onto 200 x 200, 100k onto 500 x 500
    python benchmarks/bench_interpolate.py --repeat 5 --json results_interpolate.json
"""

from __future__ import annotations

import argparse
import json
import platform
import time
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass, field
from importlib.metadata import version
from pathlib import Path
from typing import Any

import numpy as np
import scipy.interpolate

import pydelaunay.interpolate as pdl_interpolate
from _common import SEED, log, markdown_table, positive_int

PACKAGES = ("pydelaunay", "scipy", "numpy")
METHODS = ("linear", "nearest", "natural")
FULL = ((100_000, 500), (1_000_000, 1000))
QUICK = ((10_000, 200), (100_000, 500))
PEERS = ("pydelaunay", "scipy")


@dataclass
class Result:
    name: str
    method: str
    seconds: dict[str, float] = field(default_factory=dict)


def make_input(points: int, side: int) -> tuple[np.ndarray, np.ndarray, tuple[np.ndarray, ...]]:
    xy = np.random.default_rng(SEED).random((points, 2))
    values = np.sin(6 * xy[:, 0]) * np.cos(4 * xy[:, 1])
    grid = np.meshgrid(np.linspace(0, 1, side), np.linspace(0, 1, side))
    return xy, values, tuple(grid)


def best_of(run: Callable[[], Any], repeats: int) -> tuple[float, Any]:
    """The median seconds of `repeats` calls of `run`, and its last result."""
    seconds, out = [], None
    for _ in range(repeats):
        start = time.perf_counter()
        out = run()
        seconds.append(time.perf_counter() - start)
    return float(np.median(seconds)), out


def bench(points: int, side: int, method: str, repeats: int) -> Result:
    xy, values, grid = make_input(points, side)
    count = f"{points // 1_000_000}M" if points >= 1_000_000 else f"{points // 1000}k"
    name = f"{count} points onto {side} x {side}"
    result = Result(name, method)
    outs = {}
    # natural: scipy has none; its column is pydelaunay's linear.
    peers = (
        (("pydelaunay", pdl_interpolate, method), ("scipy", pdl_interpolate, "linear"))
        if method == "natural"
        else (("pydelaunay", pdl_interpolate, method), ("scipy", scipy.interpolate, method))
    )
    for peer, module, how in peers:
        r = 1 if module is scipy.interpolate and points >= 1_000_000 else repeats
        log(f"[{method}] {name}: {module.__name__}.griddata({how!r}) x{r} ...")
        result.seconds[peer], outs[peer] = best_of(
            lambda m=module, h=how: m.griddata(xy, values, grid, method=h), r
        )
    ours, theirs = outs["pydelaunay"], outs["scipy"]
    if method == "natural":
        return result
    if method == "linear":
        np.testing.assert_allclose(ours, theirs, rtol=1e-9, atol=1e-12)
    else:
        np.testing.assert_array_equal(ours, theirs)
    return result


def table(results: Sequence[Result]) -> str:
    rows = [
        [
            f"{r.name}, {r.method}",
            f"{r.seconds['pydelaunay'] * 1e3:,.0f}",
            f"{r.seconds['scipy'] * 1e3:,.0f}" + (" (our linear)" if r.method == "natural" else ""),
            f"{r.seconds['pydelaunay'] / r.seconds['scipy']:.3f}x",
        ]
        for r in results
    ]
    header = ["griddata", "pydelaunay ms", "scipy ms", "time / scipy's"]
    return markdown_table(header, rows)


def parse_args(argv: Sequence[str] | None = None) -> argparse.Namespace:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--quick", action="store_true", help="smaller sizes")
    parser.add_argument("--repeat", type=positive_int, default=3, metavar="R")
    parser.add_argument("--methods", nargs="+", choices=METHODS, default=list(METHODS))
    parser.add_argument("--json", type=Path, metavar="PATH", help="save the results here")
    return parser.parse_args(argv)


def main(argv: Sequence[str] | None = None) -> None:
    args = parse_args(argv)
    results = [
        bench(points, side, method, args.repeat)
        for points, side in (QUICK if args.quick else FULL)
        for method in args.methods
    ]
    print(table(results), end="\n\n")
    peers = ", ".join(f"{name} {version(name)}" for name in PACKAGES)
    env = f"{peers}; Python {platform.python_version()}, {platform.machine()}"
    print(env)
    if args.json:
        args.json.write_text(
            json.dumps({"environment": env, "results": [asdict(r) for r in results]}, indent=2)
            + "\n"
        )


if __name__ == "__main__":
    main()
