# The Python module `dem` (docs/python.md): bindings of the public API (dem/*.hpp and
# dem/studies/*.hpp) and nothing else; the engine is the same library the C++ hosts link.
# The module is built into <build>/python, so `PYTHONPATH=<build>/python` imports it from the
# build tree, and installed into the interpreter's site-packages layout under the prefix.
# NO_EXTRAS: no link-time optimisation, which would only lengthen the link on small machines
# (the engine's objects are not LTO objects, so nothing of its arithmetic could change)
pybind11_add_module(dem_python NO_EXTRAS
  src/module.cpp
  src/convert.cpp
  src/model_scene.cpp
  src/world.cpp
  src/particles.cpp
  src/bed.cpp
  src/tools.cpp
  src/studies.cpp
)
set_target_properties(dem_python PROPERTIES
  OUTPUT_NAME dem
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(dem_python PRIVATE dem::engine dem::studies)
# the engine's arithmetic flags: what the module computes itself (a mean, a copy) is the same
# bytes as in a C++ host
target_compile_options(dem_python PRIVATE -ffp-contract=off -Wall -Wextra)
target_compile_definitions(dem_python PRIVATE DEM_VERSION="${PROJECT_VERSION}")

# Where `cmake --install` puts it: the interpreter's own site-packages folder relative to its
# prefix (lib/python3/dist-packages for Debian's python3, lib/python3.X/site-packages
# elsewhere), under CMAKE_INSTALL_PREFIX.
execute_process(
  COMMAND ${Python3_EXECUTABLE} -c "import sys; print(sys.prefix)"
  OUTPUT_VARIABLE _dem_python_prefix OUTPUT_STRIP_TRAILING_WHITESPACE)
file(RELATIVE_PATH _dem_python_rel "${_dem_python_prefix}" "${Python3_SITEARCH}")
if(_dem_python_rel MATCHES "^\\.\\." OR _dem_python_rel STREQUAL "")
  set(_dem_python_rel lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/site-packages)
endif()
set(DEM_PYTHON_INSTALL_DIR "${_dem_python_rel}" CACHE STRING
    "Folder under the install prefix for the Python module dem")
install(TARGETS dem_python LIBRARY DESTINATION ${DEM_PYTHON_INSTALL_DIR})

# The interpreter the tests and examples run under (tests/python/tests.cmake): the one the
# module was built for when it has numpy and pytest, else the system's python3 of the same
# version (a pyenv or venv interpreter first on PATH often lacks Debian's python3-numpy).
if(NOT DEFINED DEM_PYTHON_TEST_EXECUTABLE)
  set(_dem_test_python "")
  foreach(_exe ${Python3_EXECUTABLE} /usr/bin/python3)
    execute_process(
      COMMAND ${_exe} -c "import sys, numpy, pytest; print('%d.%d' % sys.version_info[:2])"
      OUTPUT_VARIABLE _ver OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE _rc ERROR_QUIET)
    if(_rc EQUAL 0 AND _ver STREQUAL "${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}")
      set(_dem_test_python ${_exe})
      break()
    endif()
  endforeach()
  if(NOT _dem_test_python)
    message(STATUS "dem: no python3 ${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR} with numpy "
                   "and pytest: the Python tests will fail until python3-numpy and "
                   "python3-pytest are installed (tools/install_deps.sh)")
    set(_dem_test_python ${Python3_EXECUTABLE})
  endif()
  set(DEM_PYTHON_TEST_EXECUTABLE ${_dem_test_python} CACHE FILEPATH
      "Interpreter (with numpy and pytest) that runs the Python tests")
endif()
message(STATUS "dem: Python module for ${Python3_EXECUTABLE} (${Python3_VERSION}), installed "
               "into <prefix>/${DEM_PYTHON_INSTALL_DIR}; tests run by ${DEM_PYTHON_TEST_EXECUTABLE}")
