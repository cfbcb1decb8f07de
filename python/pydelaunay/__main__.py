"""Command line: ``python -m pydelaunay demo``."""

from __future__ import annotations

import argparse
from collections.abc import Sequence

from .demo import run_demo


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m pydelaunay", description=__doc__)
    commands = parser.add_subparsers(dest="command", required=True)
    demo = commands.add_parser("demo", help="triangulate a built-in sample and draw it")
    demo.add_argument("-n", type=int, default=2000, help="number of spiral points (default 2000)")
    demo.add_argument("-o", "--output", default="pydelaunay_demo.png", help="PNG to write")
    demo.add_argument("--no-plot", action="store_true", help="do not write the picture")
    args = parser.parse_args(argv)
    if args.command == "demo":
        run_demo(args.n, args.output, plot=not args.no_plot)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
