#!/usr/bin/env bash
# Runs the habits that keep the house tidy; the run fails when any of them fails:
#
#   bash scripts/check.sh              # every check, in the order below
#   bash scripts/check.sh ruff mypy    # only the ones named
#
# Checks: ruff (lint), format (ruff format --check), mypy (strict), clang-format, stubtest
# (_core.pyi against the compiled module), doctests (every module's Examples), cpp-tests (the
# C++ core through its headers, without Python, by ctest), assertion-scope (CGAL's assertions
# on for the mesher's templates only: scripts/assertion_scope.py), pytest, memory (20,000 small
# calls of each entry point grow the process by less than tests/test_memory.py's bound), fuzz
# (tests/fuzz/fuzz_pydelaunay.py under atheris for FUZZ_SECONDS, 60 by default, seed FUZZ_SEED,
# 1 by default; corpus and findings in build/fuzz), sanitizers (the test files that reach every
# binding against an AddressSanitizer and UndefinedBehaviorSanitizer build of the extension;
# zero reports), wheel (scripts/build_wheel.sh --test: the manylinux wheel built with build
# isolation, repaired, its libraries checked, and the test suite run against it installed alone
# in a fresh venv; the size and import time printed).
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
ALL=(ruff format mypy clang-format stubtest doctests cpp-tests assertion-scope pytest memory fuzz
    sanitizers wheel)

# The test files that reach every binding, for the sanitizer build, checked by
# scripts/binding_coverage.py in the same run (it fails the run if a binding is never called):
#   test_delaunay        DelaunayCore (insert, copy, find_simplex, nearest_vertex), FaceArrays
#   test_constrained     triangulate_constrained, ConstrainedOptions, CdtResult, CdtArrays,
#                        CdtFaceArrays, CdtPieces, CdtQueries, conforming_budget, check_rings
#   test_refine          the refinement options and results of triangulate_constrained
#   test_refine_field    AreaField, ConstrainedOptions.area_field (until the Python API uses them)
#   test_batch           triangulate_many, triangulate_polygons, worker_count, DelaunayBatch,
#                        PolygonBatch, SetError
#   test_voronoi         voronoi_topology, VoronoiTopology
#   test_voronoi_cells   convex_cells, triangulation_cells, clip_cells_to_domain, Cells,
#                        MultiPolygons
#   test_empty_circle    circumcircles, voronoi_crossings, Circumcircles, Crossings
#   test_graphs          adjacency, triangle_adjacency, triangle_edges, tree_candidates,
#                        euclidean_mst, relative_neighborhood_graph and their results
#   test_neighbors       knn, nearest_by_edges, nearest_by_triangles, spatial_order, KnnResult
#   test_predicates      orient2d, incircle, in_diametral_circle
#   test_errors          the registered exceptions (CGALError, IntersectingConstraintsError)
#   test_pickle_hardening, test_input_hardening   every __setstate__ on tampered states and
#                        the argument checks in front of each binding
# Left out for time (they add inputs, not bindings): test_degenerate, test_polygon_validity,
# test_refine_robustness, test_snap_rounding, test_threads, and the tests of docs, the build,
# dask, progress bars and plotting.
SANITIZER_TESTS=(tests/test_delaunay.py tests/test_constrained.py tests/test_refine.py tests/test_refine_field.py
    tests/test_batch.py tests/test_voronoi.py tests/test_voronoi_cells.py tests/test_empty_circle.py
    tests/test_graphs.py tests/test_neighbors.py tests/test_predicates.py tests/test_errors.py
    tests/test_pickle_hardening.py tests/test_input_hardening.py tests/test_mesh_data.py
    tests/test_snap_rounding.py tests/test_degenerate.py tests/test_interpolate.py)
# Bound by time, which the sanitizers' slowdown breaks (they reach no binding the others miss):
# the tampered-state search (its child's 600 s), Ctrl-C during a batch (the batch ends first),
# the signal checks of a field's refinement (children that reach no binding), and the markers'
# hypothesis search (twenty refinements, slow under the sanitizers; other tests call its bindings).
# And the sliver CGAL's mesher fails on: the steps it takes depend on vertex addresses (its
# clusters are ordered by them), and under ASan's allocator every replay before the failure
# breaks too, so refine() returns the valid unrefined copy, which the test's "points were added"
# refuses (no sanitizer report; the Release build adds 821 and 105 points). And the subnormal
# snap rounding's child, which limits its address space to 2 GiB: ASan's shadow memory needs
# more (the other snap rounding tests reach the same bindings).
SANITIZER_DESELECT=(tests/test_pickle_hardening.py::test_tampered_states_are_errors_not_crashes
    tests/test_batch.py::test_ctrl_c_stops_the_batch_and_joins_the_pool
    tests/test_refine.py::test_refine_a_sliver_with_a_tiny_angle
    tests/test_refine_field.py::test_signals_are_handled_while_a_field_refines
    tests/test_refine_field.py::test_ctrl_c_stops_a_field_refinement
    tests/test_mesh_data.py::test_added_points_on_segments_lie_on_them_and_carry_their_marker
    tests/test_snap_rounding.py::test_segments_among_the_subnormal_doubles_are_snap_rounded)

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
            # -O1 and no link-time optimization: the build is most of the step's time.
            "$BIN/cmake" -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DPYDELAUNAY_SANITIZE=ON \
                -DCMAKE_CXX_FLAGS_RELEASE="-O1 -DNDEBUG" -DCMAKE_INTERPROCEDURAL_OPTIMIZATION=OFF \
                -DCMAKE_MAKE_PROGRAM="$BIN/ninja" -DPython_EXECUTABLE="$PY" \
                -Dpybind11_DIR="$("$PY" -m pybind11 --cmakedir)" >/dev/null &&
                nice "$BIN/cmake" --build "$build" --target _core &&
                cp -r python/pydelaunay "$pkg/" && cp "$build"/_core*.so "$pkg/pydelaunay/" &&
                # Python is not instrumented: the runtimes are preloaded; CPython's allocator
                # would make leak reports noise, so they are off.
                LD_PRELOAD="$(g++ -print-file-name=libasan.so) $(g++ -print-file-name=libubsan.so)" \
                    ASAN_OPTIONS=detect_leaks=0:abort_on_error=1 \
                    UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 PYTHONPATH="$pkg:scripts" \
                    "$PY" -m pytest -q -p no:cacheprovider -p binding_coverage "${SANITIZER_TESTS[@]}" \
                    "${SANITIZER_DESELECT[@]/#/--deselect=}"
            ;;
        pytest) "$PY" -m pytest -p no:cacheprovider ;;
        wheel) PYTHON="$PY" bash scripts/build_wheel.sh --test ;;
        memory) PYDELAUNAY_MEMORY_CALLS=20000 "$PY" -m pytest -q -p no:cacheprovider tests/test_memory.py ;;
        fuzz)
            # A fixed seed and a fresh corpus (build/ is not committed) make the run repeatable;
            # a finding is saved as build/fuzz/crash-* (or timeout-*): replay it with
            # `FUZZ_DEBUG=1 python tests/fuzz/fuzz_pydelaunay.py build/fuzz/crash-...`.
            mkdir -p build/fuzz/corpus &&
                "$PY" tests/fuzz/fuzz_pydelaunay.py -seed="${FUZZ_SEED:-1}" \
                    -max_total_time="${FUZZ_SECONDS:-60}" -timeout=30 -rss_limit_mb=2048 \
                    -print_final_stats=1 -artifact_prefix=build/fuzz/ build/fuzz/corpus
            ;;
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
