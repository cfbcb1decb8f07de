"""Checks that CGAL's assertions are switched on for the mesher's templates only.

refine.cpp includes the triangulation first, compiled as in every other file, then
pydelaunay/mesher_assertions.hpp, which turns CGAL's assertion macros on for the headers after
it (the header says why). That is safe only while every CGAL header first opened after it is
included by no other file: otherwise its inline functions would have two definitions, one with
assertions and one without. This script preprocesses every file of the build (-E -H, from
compile_commands.json) and fails naming any such header.

    python scripts/assertion_scope.py build/cpp-tests/compile_commands.json
"""

from __future__ import annotations

import json
import shlex
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

SWITCH = "pydelaunay/mesher_assertions.hpp"
MESHER_FILE = "cpp/src/refine.cpp"


def included(entry: dict[str, str]) -> list[str]:
    """The headers a file includes, in the order the preprocessor opens them."""
    args = shlex.split(entry["command"])
    out = args.index("-o")
    del args[out : out + 2]
    args = [a for a in args if a != "-c"] + ["-E", "-H", "-o", "/dev/null"]
    result = subprocess.run(
        args, cwd=entry["directory"], capture_output=True, text=True, check=True
    )
    headers = []
    for line in result.stderr.splitlines():
        dots, _, path = line.partition(" ")
        if dots and set(dots) == {"."}:
            headers.append(str(Path(path).resolve()))
    return headers


def main(compile_commands: str) -> int:
    root = Path(__file__).resolve().parent.parent
    entries = [
        e
        for e in json.loads(Path(compile_commands).read_text())
        if Path(e["file"]).resolve().is_relative_to(root / "cpp")
    ]
    with ThreadPoolExecutor(2) as pool:
        lists = dict(
            zip((str(Path(e["file"]).resolve()) for e in entries), pool.map(included, entries))
        )
    mesher = str(root / MESHER_FILE)
    if mesher not in lists:
        print(f"assertion-scope: {MESHER_FILE} is not in {compile_commands}", file=sys.stderr)
        return 1
    failures = []
    headers = lists.pop(mesher)
    switch = [i for i, h in enumerate(headers) if h.endswith(SWITCH)]
    if not switch:
        failures.append(f"{MESHER_FILE} does not include {SWITCH}")
    # Headers opened before the switch and again after it are the macro-only ones that CGAL
    # does not guard (assertions.h, triangulation_assertions.h, disable_warnings.h): only the
    # ones first opened after it define code with the assertions on.
    before = set(headers[: switch[0]]) if switch else set()
    after = {h for h in headers[switch[0] + 1 :] if "/CGAL/" in h} - before if switch else set()
    for file, other in sorted(lists.items()):
        name = Path(file).relative_to(root)
        if any(h.endswith(SWITCH) for h in other):
            failures.append(f"{name} includes {SWITCH}: only {MESHER_FILE} may")
        for h in sorted(after.intersection(other)):
            failures.append(f"{h} is included after {SWITCH} in {MESHER_FILE}, and by {name}")
    for failure in failures:
        print(f"assertion-scope: {failure}", file=sys.stderr)
    if not failures:
        print(
            f"assertion-scope: {len(after)} CGAL headers with assertions on, in {MESHER_FILE} only"
            f" ({len(lists) + 1} files checked)"
        )
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(*sys.argv[1:]))
