#!/usr/bin/env bash
# Sets pydelaunay up on a fresh Debian 12 (or Ubuntu) machine, then runs the demo.
#
#   bash scripts/setup.sh          # to use it and run its tests
#   bash scripts/setup.sh --dev    # also the tools of scripts/check.sh (what .ci/run uses)
#
# Installs only what is missing: the system packages with apt-get (CGAL from libcgal-dev, a C++
# compiler, Python headers and venv; with --dev also clang-format and doctest-dev), then
# pydelaunay with its [test,plot] extras (with --dev its [dev] extra) into .venv with pip.
# Afterwards `.venv/bin/python -m pytest` runs the tests, and after --dev
# `bash scripts/check.sh` runs every check.
set -euo pipefail
cd "$(dirname "$0")/.."

PYTHON=${PYTHON:-python3}
VENV=${VENV:-.venv}
EXTRAS=test,plot
DEV=false
for arg in "$@"; do
    case "$arg" in
        --dev) DEV=true EXTRAS=dev ;;
        *)
            echo "usage: bash scripts/setup.sh [--dev]" >&2
            exit 2
            ;;
    esac
done

as_root() {
    if [ "$(id -u)" -eq 0 ]; then "$@"; else sudo "$@"; fi
}

missing=()
need_package() { dpkg -s "$1" >/dev/null 2>&1 || missing+=("$1"); }
need_package libcgal-dev
command -v g++ >/dev/null 2>&1 || missing+=(g++)
"$PYTHON" - <<'PY' || missing+=(python3-dev)
import os, sys, sysconfig
sys.exit(not os.path.exists(os.path.join(sysconfig.get_paths()["include"], "Python.h")))
PY
"$PYTHON" -c "import ensurepip, venv" >/dev/null 2>&1 || missing+=(python3-venv)
# The gmsh wheel (test extras: the written .msh files are opened with Gmsh itself) links these.
for package in libglu1-mesa libgl1 libopengl0 libxcursor1 libxft2 libxinerama1 libxrender1 \
    libfontconfig1; do
    need_package "$package"
done
if $DEV; then
    need_package clang-format
    need_package doctest-dev
    command -v git >/dev/null 2>&1 || missing+=(git)
fi

if [ ${#missing[@]} -gt 0 ]; then
    echo "setup: installing system packages: ${missing[*]}"
    as_root apt-get update -q
    as_root env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

[ -x "$VENV/bin/python" ] || "$PYTHON" -m venv "$VENV"
"$VENV/bin/python" -m pip install -q --upgrade pip
echo "setup: building and installing pydelaunay[$EXTRAS] into $VENV (compiling CGAL code takes a minute)"
"$VENV/bin/python" -m pip install -q ".[$EXTRAS]"

"$VENV/bin/python" -m pydelaunay demo
