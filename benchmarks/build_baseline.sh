#!/usr/bin/env bash
# Builds benchmarks/bin/cgal_baseline from cgal_baseline.cpp when the binary is missing or older
# than the source, and prints the binary's path. Needs g++ and CGAL's headers (libcgal-dev).
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
src="$here/cgal_baseline.cpp"
bin="$here/bin/cgal_baseline"

if [[ ! -x "$bin" || "$src" -nt "$bin" ]]; then
  mkdir -p "$here/bin"
  echo "building $bin" >&2
  "${CXX:-g++}" -O3 -DNDEBUG -std=c++17 -Wall -Wextra "$src" -o "$bin" -lgmp -lmpfr
fi
echo "$bin"
