cmake_minimum_required(VERSION 3.18...3.31)
project(pydelaunay LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

# CGAL, found in this order (cmake/PydelaunayCGAL.cmake says how):
#   1. -DPYDELAUNAY_CGAL_SOURCE=<an unpacked CGAL release>, or CGAL_DIR (CMake's own variable);
#   2. the system package (libcgal-dev);
#   3. the pinned release CGAL 5.5.1, fetched at configure time (PYDELAUNAY_FETCH_CGAL, ON);
#   4. otherwise the build stops with a message naming what to install.
# and its exact arithmetic: GMP and MPFR, or Boost.Multiprecision (-DPYDELAUNAY_EXACT=auto|gmp|boost).
include(cmake/PydelaunayCGAL.cmake)
# AddressSanitizer and UndefinedBehaviorSanitizer on the core and the extension (scripts/check.sh
# sanitizers runs the test suite against such a build; Python itself is not instrumented, so
# libasan is preloaded). Off for pip builds.
option(PYDELAUNAY_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(PYDELAUNAY_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g1)
  add_link_options(-fsanitize=address,undefined)
endif()
find_package(Python REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG REQUIRED)
find_package(Threads REQUIRED)

# cpp/src: plain C++ over CGAL, no Python; testable and profilable on its own.
add_library(pydelaunay_core STATIC
  cpp/src/batch.cpp
  cpp/src/batch_polygons.cpp
  cpp/src/constrained.cpp
  cpp/src/convex_cells.cpp
  cpp/src/constrained_pipeline.cpp
  cpp/src/delaunay.cpp
  cpp/src/domain_cells.cpp
  cpp/src/empty_circle.cpp
  cpp/src/graphs.cpp
  cpp/src/insertion.cpp
  cpp/src/mesh_data.cpp
  cpp/src/neighbors.cpp
  cpp/src/parallel.cpp
  cpp/src/predicates.cpp
  cpp/src/refine.cpp
  cpp/src/rings.cpp
  cpp/src/snap_rounding.cpp
  cpp/src/spatial_sort.cpp
  cpp/src/voronoi_topology.cpp)
target_include_directories(pydelaunay_core PUBLIC cpp/include)
target_link_libraries(pydelaunay_core PUBLIC CGAL::CGAL Threads::Threads)
target_compile_options(pydelaunay_core PRIVATE -Wall -Wextra)
set_target_properties(pydelaunay_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
# Every file compiles CGAL with NDEBUG, the same way: CGAL's assertions are switched on only for
# the mesher's own templates, inside refine.cpp (cpp/include/pydelaunay/mesher_assertions.hpp
# says why and how).

# cpp/bindings: the thin pybind11 layer.
pybind11_add_module(_core
  cpp/bindings/module.cpp
  cpp/bindings/bind_batch.cpp
  cpp/bindings/bind_constrained.cpp
  cpp/bindings/bind_delaunay.cpp
  cpp/bindings/bind_empty_circle.cpp
  cpp/bindings/bind_graphs.cpp
  cpp/bindings/bind_mesh_data.cpp
  cpp/bindings/bind_neighbors.cpp
  cpp/bindings/bind_predicates.cpp
  cpp/bindings/bind_rings.cpp
  cpp/bindings/bind_voronoi.cpp)
target_link_libraries(_core PRIVATE pydelaunay_core)
target_compile_options(_core PRIVATE -Wall -Wextra)
install(TARGETS _core DESTINATION pydelaunay)

# cpp/tests: the core's C++ tests (doctest, Debian's doctest-dev), run by ctest. Off for pip
# builds; scripts/check.sh turns it on.
option(PYDELAUNAY_BUILD_TESTS "Build the C++ tests of cpp/src (needs doctest)" OFF)
if(PYDELAUNAY_BUILD_TESTS)
  find_package(doctest CONFIG REQUIRED)
  enable_testing()
  add_executable(pydelaunay_cpp_tests cpp/tests/test_core.cpp)
  target_link_libraries(pydelaunay_cpp_tests PRIVATE pydelaunay_core doctest::doctest)
  target_compile_options(pydelaunay_cpp_tests PRIVATE -Wall -Wextra)
  add_test(NAME pydelaunay_cpp_tests COMMAND pydelaunay_cpp_tests)
endif()
