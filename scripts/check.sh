#!/usr/bin/env bash
# Runs the habits that keep the house tidy; the run fails when any of them fails:
#
#   bash scripts/check.sh              # every check, in the order below
#   bash scripts/check.sh ruff mypy    # only the ones named
#
# Checks: ruff (lint), format (ruff format --check), mypy (strict), clang-format, stubtest
# (_core.pyi against the compiled module), doctests (every module's Examples), cpp-tests (the
# C++ core through its headers, without Python, by ctest), assertion-scope (CGAL's assertions
# on for the mesher's templates only: scripts/assertion_scope.py), pytest. Not in the default
# run (it takes about 15 minutes): sanitizers (the test files that cover every binding against an
# AddressSanitizer and UndefinedBehaviorSanitizer build of the extension; zero reports).
#
# It uses the tools of the virtual environment that `bash scripts/setup.sh --dev` makes (.venv,
# or $VENV): ruff, mypy, pytest, cmake and ninja from the [dev] extra, pydelaunay installed into
# it (doctests and stubtest run against the installed package, as users get it), and Debian's
# clang-format and doctest-dev. .ci/run and .pre-commit-config.yaml call this script.
set -euo pipefail
cd "$(dirname "$0")/.."

VENV=$(realpath -m "${VENV:-.venv}")  # absolute: CMake runs its tools from its build tree
BIN=$VENV/bin
PY=$BIN/python
ALL=(ruff format mypy clang-format stubtest doctests cpp-tests assertion-scope pytest)

# The test files that reach every binding, for the sanitizer build (the others test docs, the
# build, dask's plumbing, progress bars and plotting, which add no compiled path).
SANITIZER_TESTS=(tests/test_batch.py tests/test_constrained.py tests/test_degenerate.py
    tests/test_delaunay.py tests/test_empty_circle.py tests/test_errors.py tests/test_graphs.py
    tests/test_input_hardening.py tests/test_neighbors.py tests/test_pickle_hardening.py
    tests/test_polygon_validity.py tests/test_predicates.py tests/test_refine.py
    tests/test_refine_robustness.py tests/test_snap_rounding.py tests/test_threads.py
    tests/test_voronoi.py tests/test_voronoi_cells.py)

# Tracked and new (not ignored) files, so that build trees are never checked.
cpp_files() { git ls-files --cached --others --exclude-standard -- 'cpp/*.cpp' 'cpp/*.hpp'; }

run_check() {
    case "$1" in
        ruff) "$BIN/ruff" check . ;;
        format) "$BIN/ruff" format --check . ;;
        mypy) "$BIN/mypy" ;;
        clang-format) cpp_files | xargs clang-format --dry-run -Werror ;;
        stubtest) "$PY" -m mypy.stubtest pydelaunay._core ;;
        # --pyargs: the installed package's modules (python/pydelaunay has no compiled _core); a
        # module that fails to collect fails the check without hiding the others' results.
        doctests) "$PY" -m pytest -p no:cacheprovider --doctest-modules --continue-on-collection-errors \
            --pyargs pydelaunay ;;
        cpp-tests)
            local build=build/cpp-tests
            # (set -e does not hold inside a function called by `if`, hence the &&.)
            "$BIN/cmake" -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DPYDELAUNAY_BUILD_TESTS=ON \
                -DCMAKE_MAKE_PROGRAM="$BIN/ninja" -DPython_EXECUTABLE="$PY" \
                -Dpybind11_DIR="$("$PY" -m pybind11 --cmakedir)" >/dev/null &&
                nice "$BIN/cmake" --build "$build" --target pydelaunay_cpp_tests &&
                "$BIN/ctest" --test-dir "$build" --output-on-failure
            ;;
        assertion-scope)
            local build=build/cpp-tests  # configured only: the check preprocesses, it builds nothing
            "$BIN/cmake" -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DPYDELAUNAY_BUILD_TESTS=ON \
                -DCMAKE_EXPORT_COMPILE_COMMANDS=ON -DCMAKE_MAKE_PROGRAM="$BIN/ninja" -DPython_EXECUTABLE="$PY" \
                -Dpybind11_DIR="$("$PY" -m pybind11 --cmakedir)" >/dev/null &&
                nice "$PY" scripts/assertion_scope.py "$build/compile_commands.json"
            ;;
        sanitizers)
            local build=build/sanitizers pkg
            pkg=$(mktemp -d)
            "$BIN/cmake" -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DPYDELAUNAY_SANITIZE=ON \
                -DCMAKE_MAKE_PROGRAM="$BIN/ninja" -DPython_EXECUTABLE="$PY" \
                -Dpybind11_DIR="$("$PY" -m pybind11 --cmakedir)" >/dev/null &&
                nice "$BIN/cmake" --build "$build" --target _core &&
                cp -r python/pydelaunay "$pkg/" && cp "$build"/_core*.so "$pkg/pydelaunay/" &&
                # Python is not instrumented: the runtimes are preloaded; CPython's allocator
                # would make leak reports noise, so they are off.
                LD_PRELOAD="$(g++ -print-file-name=libasan.so) $(g++ -print-file-name=libubsan.so)" \
                    ASAN_OPTIONS=detect_leaks=0:abort_on_error=1 \
                    UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 PYTHONPATH="$pkg" \
                    "$PY" -m pytest -q -p no:cacheprovider "${SANITIZER_TESTS[@]}"
            ;;
        pytest) "$PY" -m pytest -p no:cacheprovider ;;
        *)
            echo "check: unknown check '$1' (known: ${ALL[*]} sanitizers)" >&2
            return 2
            ;;
    esac
}

# Every check runs even after one fails, so that one run shows everything to fix.
checks=("$@")
[ ${#checks[@]} -gt 0 ] || checks=("${ALL[@]}")
failed=()
for check in "${checks[@]}"; do
    echo "check: $check"
    start=$SECONDS
    if run_check "$check"; then
        echo "check: $check passed ($((SECONDS - start)) s)"
    else
        echo "check: $check FAILED ($((SECONDS - start)) s)" >&2
        failed+=("$check")
    fi
done
if [ ${#failed[@]} -gt 0 ]; then
    echo "check: FAILED: ${failed[*]}" >&2
    exit 1
fi
echo "check: all passed: ${checks[*]}"
