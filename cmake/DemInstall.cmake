# Installs the engine library, its public headers and a CMake package so that an outside
# project can `find_package(dem)` and link `dem::engine` (and `dem::studies`, `dem::bullet`, `dem::mpi`),
# each with its public headers (dem/*, dem/studies/*, dem/bullet_coupling.hpp).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
set(DEM_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/dem)
set(_dem_targets dem_engine dem_studies)
if(TARGET dem_bullet)
  list(APPEND _dem_targets dem_bullet)
endif()
if(TARGET dem_mpi)
  list(APPEND _dem_targets dem_mpi)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/engine/parallel/include/dem
          DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  set(DEM_CONFIG_MPI "find_dependency(MPI COMPONENTS CXX)")
endif()
install(TARGETS ${_dem_targets} EXPORT demTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/engine/include/dem DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/engine/study/include/dem DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
if(TARGET dem_bullet)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/engine/coupling/bullet/include/dem
          DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endif()
install(EXPORT demTargets NAMESPACE dem:: DESTINATION ${DEM_CMAKE_DIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/demConfig.cmake.in
  ${PROJECT_BINARY_DIR}/demConfig.cmake INSTALL_DESTINATION ${DEM_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/demConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/demConfig.cmake ${PROJECT_BINARY_DIR}/demConfigVersion.cmake
  DESTINATION ${DEM_CMAKE_DIR})
