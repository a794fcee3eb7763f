cmake_minimum_required(VERSION 3.20)
project(dem VERSION 0.1.0 LANGUAGES CXX)

# Terramechanics DEM engine: soft-sphere particles, plane walls and mesh tools.
option(DEM_WITH_BULLET "Build the optional Bullet coupling library (dem::bullet)" ON)
# dem::mpi (dem/mpi.hpp), a World over the ranks of an MPI job: built when MPI is found
option(DEM_WITH_MPI "Build the MPI domain decomposition (dem::mpi) when MPI is found" ON)
option(DEM_BUILD_TESTS "Build the Catch2 test suite" ${PROJECT_IS_TOP_LEVEL})
option(DEM_BUILD_TOOLS "Build the command-line programs in tools/" ${PROJECT_IS_TOP_LEVEL})
# On by default: the contact loop vectorises with the CPU's widest gathers (2.2x on AVX-512).
# Package builds and binaries that travel to other CPUs set it OFF.
option(DEM_NATIVE "Tune for this machine's CPU (-march=native); off for binaries that travel" ON)
# The precision of the per-contact results between the contact law and the particle sums, for
# scenes that do not set precision.pair_results (docs/config.md "precision"; what it costs and
# moves: docs/precision.md).
set(DEM_PAIR_RESULTS "single" CACHE STRING "Default precision of pair results: single or double")
set_property(CACHE DEM_PAIR_RESULTS PROPERTY STRINGS single double)
if(NOT DEM_PAIR_RESULTS MATCHES "^(single|double)$")
  message(FATAL_ERROR "DEM_PAIR_RESULTS is '${DEM_PAIR_RESULTS}'; expected single or double")
endif()

# The Python module `dem` (python/, docs/python.md): on when pybind11 and Python's headers are
# found (Debian: pybind11-dev, python3-dev), so that a machine without them still builds the rest.
find_package(Python3 COMPONENTS Interpreter Development.Module QUIET)
if(Python3_FOUND)
  find_package(pybind11 2.6 CONFIG QUIET)
endif()
if(pybind11_FOUND AND PROJECT_IS_TOP_LEVEL)
  set(_dem_python_default ON)
else()
  set(_dem_python_default OFF)
endif()
option(DEM_BUILD_PYTHON "Build the Python module dem (pybind11)" ${_dem_python_default})

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(DemDependencies)

add_subdirectory(engine)
# the scenes the tests, the benchmarks and the programs in tools/ share (scenes/CMakeLists.txt)
if(DEM_BUILD_TOOLS OR DEM_BUILD_TESTS)
  add_subdirectory(scenes)
endif()
if(DEM_BUILD_TOOLS)
  add_subdirectory(tools)
endif()
if(DEM_BUILD_PYTHON)
  if(NOT pybind11_FOUND)
    message(FATAL_ERROR "dem: DEM_BUILD_PYTHON needs pybind11 and Python 3's headers. Install the "
                        "Debian packages 'pybind11-dev' and 'python3-dev' (tools/install_deps.sh), "
                        "or configure with -DDEM_BUILD_PYTHON=OFF.")
  endif()
  add_subdirectory(python)
endif()
if(DEM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
  add_subdirectory(bench)
endif()
if(PROJECT_IS_TOP_LEVEL)
  include(DemPackaging)  # cpack -G DEB: the Debian package (tools/make_deb.sh)
endif()
