# The Debian package `dem` (cpack -G DEB; tools/make_deb.sh configures, builds and packs): the
# same tree as `cmake --install` (DemInstall.cmake, tools/CMakeLists.txt), under /usr.
#
# Depends: the shared libraries the programs link, from dpkg-shlibdeps, plus the -dev packages
# that the installed CMake package needs for a host's find_package(dem) to work: the engine
# is a static library, so a host links yaml-cpp, assimp and fcl itself (demConfig.cmake.in
# finds them with find_dependency), its public headers include Eigen, and dem::bullet names
# Bullet's headers and libraries by their paths in libbullet-dev. .ci/deb_smoke.sh checks
# that every package owning a file the installed CMake package uses is in Depends.
set(DEM_PACKAGE_MAINTAINER "dem maintainers <maintainers@users.noreply.dem.example>"
    CACHE STRING "The Debian package's Maintainer field")

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME dem)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_CONTACT "${DEM_PACKAGE_MAINTAINER}")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "discrete element engine for terramechanics (granular beds and rigid tools)")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
# programs stripped; CMake never strips the static library, whose symbols hosts link
set(CPACK_STRIP_FILES ON)

set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)  # dem_<version>_<arch>.deb
set(CPACK_DEBIAN_PACKAGE_MAINTAINER "${DEM_PACKAGE_MAINTAINER}")
set(CPACK_DEBIAN_PACKAGE_SECTION science)
# (the summary is the synopsis line; this is the extended description under it)
set(CPACK_DEBIAN_PACKAGE_DESCRIPTION
    "An embeddable C++20 engine for soft-sphere DEM of granular beds and the rigid
tools (plates, blades, buckets) that move through them, with the plate-drag
benchmark of Kobayakawa et al. (2018). Ships the static library, its headers
and CMake package (find_package(dem), dem::engine), the programs (dem_run,
dem_plate_drag, dem_accuracy_study, ...) and, under /usr/share/dem, the
example scenes, meshes, plotting scripts and accuracy studies.")
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(_dem_dev_depends "libeigen3-dev (>= 3.3)" libyaml-cpp-dev libassimp-dev libfcl-dev)
if(TARGET dem_mpi)
  list(APPEND _dem_dev_depends libopenmpi-dev)
endif()
if(TARGET dem_bullet)
  list(APPEND _dem_dev_depends libbullet-dev)
endif()
list(JOIN _dem_dev_depends ", " CPACK_DEBIAN_PACKAGE_DEPENDS)
# the plots (tools/plot_*.py); without them the programs still write all their data
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS python3-matplotlib)

# A package travels to other CPUs: cpack refuses a build folder tuned for this one.
# (a word, not ON/OFF: cpack reads the check without policy CMP0012, so if(ON) is false there)
if(DEM_NATIVE)
  set(DEM_PACKAGE_TUNING native)
else()
  set(DEM_PACKAGE_TUNING portable)
endif()
configure_file(${CMAKE_CURRENT_LIST_DIR}/DemPackagingCheck.cmake.in
               ${PROJECT_BINARY_DIR}/DemPackagingCheck.cmake @ONLY)
set(CPACK_PROJECT_CONFIG_FILE ${PROJECT_BINARY_DIR}/DemPackagingCheck.cmake)

include(CPack)
