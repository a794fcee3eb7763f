# Finds every dependency and names the Debian package to install when one is missing.
macro(dem_require name package)
  if(NOT ${name}_FOUND)
    message(FATAL_ERROR
      "dem: ${name} not found. Install the Debian package '${package}' "
      "(or run tools/install_deps.sh, which installs all of them).")
  endif()
endmacro()

find_package(Eigen3 3.3 QUIET NO_MODULE)
dem_require(Eigen3 libeigen3-dev)
find_package(yaml-cpp QUIET)
dem_require(yaml-cpp libyaml-cpp-dev)
find_package(assimp QUIET)
dem_require(assimp libassimp-dev)
find_package(fcl QUIET)
dem_require(fcl libfcl-dev)
find_package(OpenMP QUIET COMPONENTS CXX)
if(NOT OpenMP_CXX_FOUND)
  message(FATAL_ERROR "dem: OpenMP for C++ not found. Install 'libomp-dev' (clang) or use g++ (libgomp ships with it).")
endif()
if(DEM_WITH_BULLET)
  find_package(Bullet QUIET)  # module mode: Debian's BulletConfig.cmake is broken
  dem_require(BULLET libbullet-dev)
endif()
if(DEM_BUILD_TESTS)
  find_package(Catch2 2 QUIET)
  dem_require(Catch2 catch2)
endif()
