#!/usr/bin/env bash
# Sets pydelaunay up on a fresh Debian 12 (or Ubuntu) machine, then runs the demo.
#
#   bash scripts/setup.sh
#
# Installs only what is missing: the system packages with apt-get (CGAL from libcgal-dev, a C++
# compiler, Python headers and venv), then pydelaunay with its [test,plot] extras into .venv
# with pip. Afterwards `.venv/bin/python -m pytest` runs the tests.
set -euo pipefail
cd "$(dirname "$0")/.."

PYTHON=${PYTHON:-python3}
VENV=${VENV:-.venv}

as_root() {
    if [ "$(id -u)" -eq 0 ]; then "$@"; else sudo "$@"; fi
}

missing=()
dpkg -s libcgal-dev >/dev/null 2>&1 || missing+=(libcgal-dev)
command -v g++ >/dev/null 2>&1 || missing+=(g++)
"$PYTHON" - <<'PY' || missing+=(python3-dev)
import os, sys, sysconfig
sys.exit(not os.path.exists(os.path.join(sysconfig.get_paths()["include"], "Python.h")))
PY
"$PYTHON" -c "import ensurepip, venv" >/dev/null 2>&1 || missing+=(python3-venv)

if [ ${#missing[@]} -gt 0 ]; then
    echo "setup: installing system packages: ${missing[*]}"
    as_root apt-get update -q
    as_root env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

[ -x "$VENV/bin/python" ] || "$PYTHON" -m venv "$VENV"
"$VENV/bin/python" -m pip install -q --upgrade pip
echo "setup: building and installing pydelaunay into $VENV (compiling CGAL code takes a minute)"
"$VENV/bin/python" -m pip install -q ".[test,plot]"

"$VENV/bin/python" -m pydelaunay demo
