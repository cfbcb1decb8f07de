# Finds CGAL (and the Boost headers it needs) for pydelaunay, in this order:
#
#   1. PYDELAUNAY_CGAL_SOURCE (a cache PATH: an unpacked CGAL release, the tarball's layout
#      include/CGAL + lib/cmake/CGAL/CGALConfig.cmake), or CGAL_DIR (CMake's own variable, the
#      folder holding CGALConfig.cmake; also read from the environment);
#   2. the system package (find_package(CGAL CONFIG): libcgal-dev on Debian or Ubuntu);
#   3. when PYDELAUNAY_FETCH_CGAL is ON (the default), the pinned release CGAL 5.5.1 fetched at
#      configure time (URL + SHA256, FetchContent): the version the code is written and tested
#      against (refine.cpp specialises Mesh_2 internals of 5.5);
#   4. nothing found: the build stops with a message naming what to install.
#
# -DCMAKE_DISABLE_FIND_PACKAGE_CGAL=ON means "no CGAL": it skips the fetch too.
# Prints one STATUS line: which CGAL (version, include folder) and from where.

set(PYDELAUNAY_CGAL_SOURCE "" CACHE PATH
    "An unpacked CGAL release (include/CGAL, lib/cmake/CGAL) to build against")
option(PYDELAUNAY_FETCH_CGAL "Fetch the pinned CGAL release when no CGAL is found" ON)
set(PYDELAUNAY_CGAL_URL
    "https://github.com/CGAL/cgal/releases/download/v5.5.1/CGAL-5.5.1.tar.xz")
set(PYDELAUNAY_CGAL_SHA256 "091630def028facdcaf00eb5b68ad79eddac1b855cca6e87eef18a031566edfc")

set(CGAL_DO_NOT_WARN_ABOUT_CMAKE_BUILD_TYPE TRUE)
# CGAL 5.5's config finds Boost with find_package(Boost 1.66 REQUIRED). CMake 3.30 turned
# FindBoost off by default (CMP0167), leaving only BoostConfig.cmake, which Boost ships from 1.70
# on: AlmaLinux 8's boost-devel (1.66, what the manylinux_2_28 wheels build with) has none. Keep
# FindBoost, which tries BoostConfig.cmake first and then the headers.
if(POLICY CMP0167)
  cmake_policy(SET CMP0167 OLD)
endif()

set(_pydelaunay_install_hint
    "On Debian or Ubuntu install it with:  apt-get install libcgal-dev\n"
    "(or run scripts/setup.sh, which installs everything pydelaunay needs).\n"
    "Or point the build at a CGAL release unpacked anywhere:\n"
    "  -DPYDELAUNAY_CGAL_SOURCE=/path/to/CGAL-5.5.1   (the folder with include/CGAL)\n"
    "  -DCGAL_DIR=/path/to/CGAL-5.5.1/lib/cmake/CGAL (the folder with CGALConfig.cmake)\n"
    "(with pip: pip install . -Ccmake.define.PYDELAUNAY_CGAL_SOURCE=/path/to/CGAL-5.5.1),\n"
    "or allow the build to download it: -DPYDELAUNAY_FETCH_CGAL=ON (needs network access).")

# CGAL's headers need Boost's (1.66 or later): without them CGAL's own config stops with
# Boost's error, so look first and say what to install.
find_package(Boost 1.66 QUIET)
if(NOT Boost_FOUND)
  message(FATAL_ERROR
    "pydelaunay needs CGAL (>= 5.5), and CGAL needs the Boost headers (>= 1.66), which were not "
    "found.\n"
    "On Debian or Ubuntu install them with:  apt-get install libboost-dev  (libcgal-dev brings "
    "them too)\n"
    "(on AlmaLinux/RHEL: dnf install boost-devel; on macOS: brew install boost).\n"
    "Or give where they are:  -DBoost_ROOT=/path/to/prefix (the folder with include/boost), or "
    "-DBoost_INCLUDE_DIR=/path/to/include (the folder with boost/version.hpp).")
endif()

# The exact arithmetic behind crossings, snap rounding and the predicates' fallback
# (cpp/include/pydelaunay/exact.hpp; benchmarks/bench_exact.py measures the two):
#   gmp    GMP and MPFR, CGAL's default; auto takes it, and stops where it is not found. A wheel
#          grafts them (LGPL), with their licence texts (licenses/).
#   boost  Boost.Multiprecision, header-only (CGAL_DISABLE_GMP), only when asked for: it is
#          1.03-1.37x slower, and with the Boost of Debian 12 (1.74, where CGAL's rationals are
#          unreduced cpp_int quotients) crossings among the smallest doubles run out of memory
#          (benchmarks/README.md). For measuring, not for wheels.
# Prints one STATUS line saying which. -DCMAKE_DISABLE_FIND_PACKAGE_GMP=ON means "no GMP".
set(PYDELAUNAY_EXACT "auto" CACHE STRING "Exact arithmetic: auto (GMP), gmp, or boost")
set_property(CACHE PYDELAUNAY_EXACT PROPERTY STRINGS auto gmp boost)
if(NOT PYDELAUNAY_EXACT MATCHES "^(auto|gmp|boost)$")
  message(FATAL_ERROR "PYDELAUNAY_EXACT=${PYDELAUNAY_EXACT}: give auto, gmp or boost")
endif()
if(PYDELAUNAY_EXACT STREQUAL "boost")
  set(_pydelaunay_boost_mp FALSE)
  foreach(dir IN LISTS Boost_INCLUDE_DIRS)
    if(EXISTS "${dir}/boost/multiprecision/cpp_int.hpp")
      set(_pydelaunay_boost_mp TRUE)
    endif()
  endforeach()
  if(NOT _pydelaunay_boost_mp)
    message(FATAL_ERROR
      "PYDELAUNAY_EXACT=boost, and the Boost headers found (${Boost_INCLUDE_DIRS}) have no "
      "Boost.Multiprecision (boost/multiprecision/cpp_int.hpp). Install the full Boost headers "
      "(apt-get install libboost-dev), or build with GMP: -DPYDELAUNAY_EXACT=gmp.")
  endif()
  set(CGAL_DISABLE_GMP TRUE)
  message(STATUS "pydelaunay: exact arithmetic: Boost.Multiprecision (header-only; "
                 "CGAL_DISABLE_GMP; slower, and not for the smallest doubles)")
else()
  if(CMAKE_DISABLE_FIND_PACKAGE_GMP)
    set(_searched "CMAKE_DISABLE_FIND_PACKAGE_GMP is on")
  else()
    # Where CGAL's own FindGMP and FindMPFR look (which then find the same files).
    find_path(PYDELAUNAY_GMP_H gmp.h HINTS ENV GMP_INC_DIR ENV GMP_DIR PATH_SUFFIXES include)
    find_library(PYDELAUNAY_GMP_LIB NAMES gmp libgmp-10 mpir HINTS ENV GMP_LIB_DIR ENV GMP_DIR
                 PATH_SUFFIXES lib)
    find_path(PYDELAUNAY_MPFR_H mpfr.h HINTS ENV MPFR_INC_DIR ENV MPFR_DIR PATH_SUFFIXES include)
    find_library(PYDELAUNAY_MPFR_LIB NAMES mpfr libmpfr-4 libmpfr-1 HINTS ENV MPFR_LIB_DIR
                 ENV MPFR_DIR PATH_SUFFIXES lib)
    set(_searched "gmp.h: ${PYDELAUNAY_GMP_H}, libgmp: ${PYDELAUNAY_GMP_LIB}, mpfr.h: "
                  "${PYDELAUNAY_MPFR_H}, libmpfr: ${PYDELAUNAY_MPFR_LIB}")
  endif()
  if(CMAKE_DISABLE_FIND_PACKAGE_GMP OR NOT (PYDELAUNAY_GMP_H AND PYDELAUNAY_GMP_LIB AND
                                            PYDELAUNAY_MPFR_H AND PYDELAUNAY_MPFR_LIB))
    message(FATAL_ERROR
      "pydelaunay needs GMP and MPFR for its exact arithmetic, and they were not found "
      "(${_searched}).\n"
      "On Debian or Ubuntu:  apt-get install libgmp-dev libmpfr-dev  (on AlmaLinux/RHEL: dnf "
      "install gmp-devel mpfr-devel; on macOS: brew install gmp mpfr); or give where they are "
      "in GMP_DIR and MPFR_DIR.\n"
      "(-DPYDELAUNAY_EXACT=boost builds with header-only Boost.Multiprecision instead: slower, "
      "and not for coordinates near the smallest doubles.)")
  endif()
  set(CGAL_DISABLE_GMP FALSE)
  message(STATUS "pydelaunay: exact arithmetic: GMP and MPFR (${PYDELAUNAY_GMP_LIB}, "
                 "${PYDELAUNAY_MPFR_LIB})")
endif()

set(_pydelaunay_cgal_from "")
if(CMAKE_DISABLE_FIND_PACKAGE_CGAL)
  set(_pydelaunay_cgal_from "")
elseif(PYDELAUNAY_CGAL_SOURCE)
  find_package(CGAL CONFIG QUIET PATHS "${PYDELAUNAY_CGAL_SOURCE}" NO_DEFAULT_PATH)
  if(NOT CGAL_FOUND)
    message(FATAL_ERROR
      "PYDELAUNAY_CGAL_SOURCE=${PYDELAUNAY_CGAL_SOURCE} is not an unpacked CGAL release: no "
      "lib/cmake/CGAL/CGALConfig.cmake (with include/CGAL/config.h) under it.")
  endif()
  set(_pydelaunay_cgal_from "PYDELAUNAY_CGAL_SOURCE=${PYDELAUNAY_CGAL_SOURCE}")
else()
  # find_package honours CGAL_DIR (as a variable or from the environment) first, then the system.
  set(_pydelaunay_cgal_dir_given "")
  if(CGAL_DIR)
    set(_pydelaunay_cgal_dir_given "${CGAL_DIR}")
  elseif(DEFINED ENV{CGAL_DIR})
    set(_pydelaunay_cgal_dir_given "$ENV{CGAL_DIR}")
  endif()
  find_package(CGAL CONFIG QUIET)
  if(CGAL_FOUND)
    get_filename_component(_found "${CGAL_DIR}" REALPATH)
    get_filename_component(_given "${_pydelaunay_cgal_dir_given}" REALPATH)
    if(_pydelaunay_cgal_dir_given AND _found STREQUAL _given)
      set(_pydelaunay_cgal_from "CGAL_DIR=${CGAL_DIR}")
    else()
      if(_pydelaunay_cgal_dir_given)
        message(WARNING
          "CGAL_DIR=${_pydelaunay_cgal_dir_given} holds no CGALConfig.cmake: using the system "
          "CGAL instead")
      endif()
      set(_pydelaunay_cgal_from "the system package (${CGAL_DIR})")
    endif()
  elseif(PYDELAUNAY_FETCH_CGAL)
    # Only when no CGAL was found above: a machine with libcgal-dev never gets here.
    message(STATUS
      "pydelaunay: no CGAL found; fetching CGAL 5.5.1 from ${PYDELAUNAY_CGAL_URL} (if this "
      "fails: install libcgal-dev, give -DPYDELAUNAY_CGAL_SOURCE=..., or turn the download off "
      "with -DPYDELAUNAY_FETCH_CGAL=OFF)")
    include(FetchContent)
    FetchContent_Declare(pydelaunay_cgal
      URL "${PYDELAUNAY_CGAL_URL}"
      URL_HASH "SHA256=${PYDELAUNAY_CGAL_SHA256}"
      # Download and unpack only: a SOURCE_SUBDIR without CMakeLists.txt is not added as a
      # subproject (CGAL's own top-level CMakeLists.txt is for installing CGAL).
      SOURCE_SUBDIR "pydelaunay-populate-only")
    FetchContent_MakeAvailable(pydelaunay_cgal)
    find_package(CGAL CONFIG REQUIRED PATHS "${pydelaunay_cgal_SOURCE_DIR}" NO_DEFAULT_PATH)
    set(_pydelaunay_cgal_from "the pinned release, fetched (${pydelaunay_cgal_SOURCE_DIR})")
  endif()
endif()

if(NOT CGAL_FOUND OR NOT _pydelaunay_cgal_from)
  message(FATAL_ERROR
    "pydelaunay needs CGAL (>= 5.5) and it was not found.\n" ${_pydelaunay_install_hint})
endif()

if(NOT CGAL_VERSION VERSION_GREATER_EQUAL 5.5 OR CGAL_VERSION VERSION_GREATER_EQUAL 5.6)
  message(WARNING
    "pydelaunay is written and tested against CGAL 5.5 (refine.cpp specialises Mesh_2 internals "
    "of 5.5); this is CGAL ${CGAL_VERSION}, which may not build. -DPYDELAUNAY_CGAL_SOURCE=<an "
    "unpacked CGAL 5.5.1> picks another.")
endif()
message(STATUS
  "pydelaunay: CGAL ${CGAL_VERSION} from ${_pydelaunay_cgal_from}; include: ${CGAL_INCLUDE_DIRS}")
