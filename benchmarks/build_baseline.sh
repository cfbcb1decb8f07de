#!/usr/bin/env bash
# Builds benchmarks/bin/NAME from NAME.cpp (NAME: cgal_baseline, the default,
# cgal_cdt_baseline or cgal_batch_baseline) when the binary is missing or older than the source, and prints the binary's
# path. Needs g++ and CGAL's headers (libcgal-dev).
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
name="${1:-cgal_baseline}"
src="$here/$name.cpp"
bin="$here/bin/$name"

if [[ ! -f "$src" ]]; then
  echo "build_baseline.sh: no $src" >&2
  exit 2
fi
include="$here/../cpp/include"  # cgal_batch_baseline uses pydelaunay's header-only kernel.hpp
if [[ ! -x "$bin" || "$src" -nt "$bin" || "$include/pydelaunay/kernel.hpp" -nt "$bin" ]]; then
  mkdir -p "$here/bin"
  echo "building $bin" >&2
  "${CXX:-g++}" -O3 -DNDEBUG -std=c++17 -Wall -Wextra -I "$include" "$src" -o "$bin" -lgmp -lmpfr
fi
echo "$bin"
