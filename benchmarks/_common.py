"""What the benchmark scripts share: timing, the C++ baselines, argument checks, tables."""

from __future__ import annotations

import argparse
import platform
import statistics
import subprocess
import sys
import time
from collections.abc import Callable, Sequence
from importlib.metadata import version
from pathlib import Path
from typing import Any

HERE = Path(__file__).resolve().parent
SEED = 2024


def log(message: str) -> None:
    """Progress goes to stderr, so that stdout carries the tables alone."""
    print(message, file=sys.stderr, flush=True)


def default_repeats(n: int) -> int:
    return 5 if n < 1_000_000 else 3 if n < 10_000_000 else 1


def positive_int(text: str) -> int:
    value = int(text)
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be at least 1, not {value}")
    return value


def time_median(run: Callable[[], Sequence[Any]], repeats: int) -> tuple[float, int]:
    """Median seconds of `repeats` calls of `run`, and the length of the second item it returns.

    `run` returns (the peer's result object, its triangles, ...): the object too, so that its
    destruction falls outside the timing, as in the C++ baselines.
    """
    seconds = []
    for _ in range(repeats):
        start = time.perf_counter()
        result = run()
        seconds.append(time.perf_counter() - start)
        count = len(result[1])
        del result
    return statistics.median(seconds), count


def run_text(command: Sequence[str]) -> str:
    """Standard output of `command`, which must succeed."""
    return subprocess.run(command, check=True, capture_output=True, text=True).stdout


def build_baseline(name: str = "cgal_baseline") -> Path:
    """benchmarks/bin/`name`, built from `name`.cpp by build_baseline.sh when out of date."""
    return Path(run_text(["bash", str(HERE / "build_baseline.sh"), name]).strip())


def baseline_cgal_version(binary: Path) -> str:
    return run_text([str(binary), "--version"]).strip()


def environment(packages: Sequence[str], cgal_version: str) -> str:
    peers = ", ".join(f"{name} {version(name)}" for name in packages)
    return (
        f"{peers}, CGAL {cgal_version} (g++ -O3); Python {platform.python_version()}, "
        f"{platform.machine()}"
    )


def ratio(numerator: float | None, denominator: float | None) -> str:
    if numerator is None or denominator is None:
        return "skipped"
    return f"{numerator / denominator:.2f}x"


def milliseconds(seconds: float | None) -> str:
    return "skipped" if seconds is None else f"{1e3 * seconds:,.1f}"


def listed(names: Sequence[str]) -> str:
    return ", ".join(names)


def markdown_table(header: Sequence[str], rows: Sequence[Sequence[str]]) -> str:
    """A GitHub table: the first column left-aligned, the others right-aligned."""
    widths = [max(len(row[i]) for row in [header, *rows]) for i in range(len(header))]

    def line(cells: Sequence[str]) -> str:
        first, *rest = cells
        padded = [first.ljust(widths[0])] + [c.rjust(w) for c, w in zip(rest, widths[1:])]
        return "| " + " | ".join(padded) + " |"

    rule = "|" + "|".join(["-" * (widths[0] + 2)] + ["-" * (w + 1) + ":" for w in widths[1:]])
    return "\n".join([line(header), rule + "|", *(line(row) for row in rows)])
