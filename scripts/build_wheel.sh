#!/usr/bin/env bash
# Builds a self-contained manylinux wheel of pydelaunay from this checkout, into dist/, and checks it.
#
#   bash scripts/build_wheel.sh          # build, repair, check; print size, libraries, import time
#   bash scripts/build_wheel.sh --test   # also run the test suite against the installed wheel
#   bash scripts/build_wheel.sh --no-build [--test]   # repair and check the wheel a previous run
#                                          # left in build/wheelhouse (no compile)
#
# Phases (each prints its wall time):
#   1. tools:  a venv of its own (build/wheel-tools) with build, auditwheel and patchelf from PyPI;
#   2. wheel:  the sdist (`python -m build --sdist`, into build/sdist), then `pip wheel --no-deps`
#              of that sdist with build isolation (what `pip install` of the sdist does:
#              scikit-build-core and pybind11 from PyPI, CGAL found as CMakeLists.txt says), in a
#              fresh build tree (build/wheel-build), niced: so the sdist is shown to build;
#   3. repair: `auditwheel repair` into dist/ (grafts libgmp and libmpfr into pydelaunay.libs);
#   4. check:  the wheel's name and size (target < 5 MB), `auditwheel show`, and every library the
#              installed extension loads (ldd) is one manylinux allows or inside the wheel: else it
#              fails;
#   5. import: a fresh venv in an empty temporary folder with only the wheel installed, and the time
#              of `import pydelaunay` there (target < 0.2 s: printed, not enforced);
#   6. test (--test): that venv gets the wheel's [test] extras, the sdist's tests/ is copied
#              beside it (with its pyproject.toml for pytest's settings and README.md for
#              test_readme.py), and
#              `pytest --import-mode=importlib tests` runs there (PYTHONPATH=tests for the tests'
#              helpers), after checking that the imported
#              pydelaunay is the venv's, not the checkout's.
#
# On this Debian 12 machine the tag is manylinux_2_36 (glibc 2.36): a release's manylinux_2_28
# wheels come from cibuildwheel's containers ([tool.cibuildwheel] in pyproject.toml).
#
# Environment: PYTHON (the interpreter the wheel is for; default .venv/bin/python if present, else
# python3), EXACT (the exact arithmetic, cmake/PydelaunayCGAL.cmake's PYDELAUNAY_EXACT: auto, the
# default, is GMP and MPFR where found, grafted; boost is header-only Boost.Multiprecision, and
# nothing is grafted), KEEP=1 keeps the temporary venv and prints where it is.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD

usage() {
    sed -n '2,/^set -euo/p' "$0" | sed '$d' | sed 's/^# \{0,1\}//'
}

RUN_TESTS=false
BUILD=true
for arg in "$@"; do
    case "$arg" in
        --test) RUN_TESTS=true ;;
        --no-build) BUILD=false ;;
        -h | --help)
            usage
            exit 0
            ;;
        *)
            echo "build_wheel: unknown argument '$arg'" >&2
            echo "usage: bash scripts/build_wheel.sh [--test] [--no-build] [--help]" >&2
            exit 2
            ;;
    esac
done

if [ -z "${PYTHON:-}" ]; then
    if [ -x .venv/bin/python ]; then PYTHON=.venv/bin/python; else PYTHON=python3; fi
fi
command -v "$PYTHON" >/dev/null 2>&1 || {
    echo "build_wheel: no Python interpreter '$PYTHON' (set PYTHON=...)" >&2
    exit 2
}

total_start=$SECONDS
phase_start=$SECONDS
declare -a TIMINGS=()
phase_done() {
    local took=$((SECONDS - phase_start))
    TIMINGS+=("$1: ${took} s")
    echo "build_wheel: $1 done (${took} s)"
    phase_start=$SECONDS
}
fail() {
    echo "build_wheel: FAILED: $*" >&2
    exit 1
}

# 1. tools -------------------------------------------------------------------------------------
TOOLS=build/wheel-tools
echo "build_wheel: [1/6] tools in $TOOLS (build, auditwheel, patchelf)"
if [ ! -x "$TOOLS/bin/python" ]; then
    "$PYTHON" -m venv "$TOOLS"
fi
# The tools venv is made from PYTHON, so the wheel it builds is for PYTHON's version.
if ! "$TOOLS/bin/python" -c "import build, auditwheel" >/dev/null 2>&1 || [ ! -x "$TOOLS/bin/patchelf" ]; then
    "$TOOLS/bin/python" -m pip install -q --upgrade pip
    "$TOOLS/bin/python" -m pip install -q build auditwheel patchelf
fi
export PATH="$ROOT/$TOOLS/bin:$PATH" # auditwheel runs patchelf from PATH
phase_done tools

# 2. wheel -------------------------------------------------------------------------------------
shopt -s nullglob
if $BUILD; then
    echo "build_wheel: [2/6] the sdist, then its wheel (pip wheel --no-deps, build isolation, fresh build/wheel-build)"
    rm -rf build/wheel-build build/wheelhouse build/sdist
    "$TOOLS/bin/python" -m build --sdist --outdir build/sdist . >/dev/null
    sdists=(build/sdist/pydelaunay-*.tar.gz)
    [ ${#sdists[@]} -eq 1 ] || fail "expected one sdist in build/sdist, found ${#sdists[@]}"
    echo "build_wheel: ${sdists[0]} ($(stat -c %s "${sdists[0]}") bytes)"
    nice -n 19 "$TOOLS/bin/python" -m pip wheel --no-deps -w build/wheelhouse \
        -Cbuild-dir="$ROOT/build/wheel-build/{wheel_tag}" \
        -Ccmake.define.PYDELAUNAY_EXACT="${EXACT:-auto}" "${sdists[0]}"
else
    echo "build_wheel: [2/6] wheel: --no-build, the one in build/wheelhouse"
fi
raw=(build/wheelhouse/pydelaunay-*.whl)
[ ${#raw[@]} -eq 1 ] || fail "expected one wheel in build/wheelhouse, found ${#raw[@]}"
cgal_dir=$(sed -n 's/^CGAL_DIR:[A-Z]*=//p' build/wheel-build/*/CMakeCache.txt | head -n 1)
echo "build_wheel: built against the CGAL of ${cgal_dir:-?} (CGAL_DIR in the build's CMake cache)"
phase_done wheel

# 3. repair ------------------------------------------------------------------------------------
echo "build_wheel: [3/6] auditwheel repair ${raw[0]##*/} into dist/"
rm -rf build/wheel-repaired
auditwheel repair -w build/wheel-repaired "${raw[0]}"
repaired=(build/wheel-repaired/pydelaunay-*.whl)
[ ${#repaired[@]} -eq 1 ] || fail "auditwheel repair made ${#repaired[@]} wheels"
mkdir -p dist
WHEEL=dist/${repaired[0]##*/}
mv -f "${repaired[0]}" "$WHEEL"
phase_done repair

# 4. check -------------------------------------------------------------------------------------
echo "build_wheel: [4/6] check $WHEEL"
size_bytes=$(stat -c %s "$WHEEL")
size_mb=$(awk -v b="$size_bytes" 'BEGIN { printf "%.2f", b / 1e6 }')
echo "wheel: ${WHEEL##*/}"
echo "size:  $size_mb MB (target < 5 MB)"
show=$(auditwheel show "$WHEEL")
echo "$show" | sed 's/^/auditwheel show: /'
# auditwheel wraps its lines: match on the text with each run of whitespace made one space.
echo "$show" | tr -s ' \n' '  ' | grep -Eq 'is consistent with the following platform tag: "manylinux' ||
    fail "auditwheel show reports no manylinux tag"
case "${WHEEL##*/}" in
    *manylinux*) ;;
    *) fail "the repaired wheel's name has no manylinux tag" ;;
esac

unpacked=$(mktemp -d)
TMP_VENV_DIR=$(mktemp -d)
cleanup() {
    rm -rf "$unpacked"
    if [ "${KEEP:-0}" = 1 ]; then
        echo "build_wheel: kept the test folder $TMP_VENV_DIR"
    else
        rm -rf "$TMP_VENV_DIR"
    fi
}
trap cleanup EXIT
"$TOOLS/bin/python" -m zipfile -e "$WHEEL" "$unpacked"
extensions=("$unpacked"/pydelaunay/_core*.so)
[ ${#extensions[@]} -eq 1 ] || fail "expected one pydelaunay/_core*.so in the wheel"
# The libraries manylinux allows (PEP 599/600) that the extension may load from the system.
allowed='^(linux-vdso\.so\.1|libstdc\+\+\.so\.6|libm\.so\.6|libgcc_s\.so\.1|libc\.so\.6|libpthread\.so\.0|libdl\.so\.2|librt\.so\.1|ld-linux-x86-64\.so\.2|ld-linux-aarch64\.so\.1)$'
bad=0
echo "ldd of pydelaunay/${extensions[0]##*/} (unpacked wheel):"
while read -r line; do
    [ -n "$line" ] || continue
    name=${line%% *}
    name=${name##*/}
    path=$(echo "$line" | sed -n 's/.*=> \([^ ]*\) .*/\1/p')
    if [[ "$line" == *"not found"* ]]; then
        verdict="NOT FOUND"
        bad=1
    elif [[ -n "$path" && "$(realpath "$path")" == "$unpacked"/* ]]; then
        verdict="in the wheel (${path#"$unpacked"/})"
    elif [[ "$name" =~ $allowed ]]; then
        verdict="system, allowed by manylinux"
    else
        verdict="NOT ALLOWED: from the system, not in the wheel"
        bad=1
    fi
    printf '  %-28s %s\n' "$name" "$verdict"
done < <(env -u LD_LIBRARY_PATH ldd "${extensions[0]}")
[ $bad -eq 0 ] || fail "the extension loads libraries that are neither manylinux's nor the wheel's"
# A grafted GMP or MPFR (LGPL) comes with its notice and the licence texts (licenses/README.md).
licences=("$unpacked"/pydelaunay-*.dist-info/licenses)
for lib in GMP MPFR; do
    lower=$(echo "$lib" | tr '[:upper:]' '[:lower:]')
    if compgen -G "$unpacked/pydelaunay.libs/lib$lower-*" >/dev/null; then
        for text in "$lib-NOTICE.txt" LGPL-3.0.txt LICENSE; do
            [ -f "${licences[0]}/licenses/$text" ] || [ -f "${licences[0]}/$text" ] ||
                fail "the wheel carries lib$lower but not $text"
        done
        echo "licences: lib$lower grafted; $lib-NOTICE.txt and LGPL-3.0.txt in the wheel"
    fi
done
phase_done check

# 5. import ------------------------------------------------------------------------------------
echo "build_wheel: [5/6] a fresh venv in $TMP_VENV_DIR with only the wheel"
"$PYTHON" -m venv "$TMP_VENV_DIR/venv"
VPY=$TMP_VENV_DIR/venv/bin/python
"$VPY" -m pip install -q --upgrade pip
"$VPY" -m pip install -q "$ROOT/$WHEEL"
cd "$TMP_VENV_DIR"
import_times=()
for _ in 1 2 3; do
    import_times+=("$("$VPY" -c 'import time; t = time.perf_counter(); import pydelaunay; print(f"{time.perf_counter() - t:.3f}")')")
done
echo "import pydelaunay: ${import_times[*]} s in three fresh processes (target < 0.2 s)"
exact=$("$VPY" -c 'from pydelaunay import _core; print(_core.EXACT_ARITHMETIC)')
grafted_gmp=false
compgen -G "$unpacked/pydelaunay.libs/libgmp-*" >/dev/null && grafted_gmp=true
echo "exact arithmetic: $exact (libgmp grafted: $grafted_gmp)"
case "$exact:$grafted_gmp" in
    gmp:true | boost:false) ;;
    *) fail "the wheel's exact arithmetic is '$exact' and libgmp grafted is $grafted_gmp" ;;
esac
cd "$ROOT"
phase_done import

# 6. test --------------------------------------------------------------------------------------
if $RUN_TESTS; then
    echo "build_wheel: [6/6] the test suite against the installed wheel"
    "$VPY" -m pip install -q "$ROOT/$WHEEL[test]"
    sdists=(build/sdist/pydelaunay-*.tar.gz)
    [ ${#sdists[@]} -eq 1 ] || fail "expected one sdist in build/sdist, found ${#sdists[@]}"
    mkdir "$TMP_VENV_DIR/sdist"
    tar -C "$TMP_VENV_DIR/sdist" --strip-components=1 -xzf "${sdists[0]}"
    cp -r "$TMP_VENV_DIR"/sdist/{tests,pyproject.toml,README.md} "$TMP_VENV_DIR/"
    rm -rf "$TMP_VENV_DIR/sdist"
    cd "$TMP_VENV_DIR"
    "$VPY" - "$TMP_VENV_DIR/venv" <<'PY'
import sys
from pathlib import Path

import pydelaunay

where = Path(pydelaunay.__file__).resolve()
venv = Path(sys.argv[1]).resolve()
print(f"build_wheel: testing pydelaunay {pydelaunay.__version__} from {where}")
if venv not in where.parents:
    sys.exit(f"build_wheel: FAILED: pydelaunay is imported from {where}, not from the venv {venv}")
PY
    # importlib mode puts no test folder on sys.path: PYTHONPATH gives the tests their helpers
    # (conftest, cdt_helpers), a folder with no pydelaunay in it.
    PYTHONPATH=$TMP_VENV_DIR/tests "$VPY" -m pytest -q -p no:cacheprovider --import-mode=importlib tests
    cd "$ROOT"
    phase_done test
else
    echo "build_wheel: [6/6] tests skipped (run with --test)"
fi

echo "build_wheel: $WHEEL ($size_mb MB); phases: ${TIMINGS[*]}; total $((SECONDS - total_start)) s"
