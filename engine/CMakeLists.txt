# The engine library. Each folder holds one layer; sources are listed explicitly.
set(DEM_ENGINE_SOURCES
  core/stop_request.cpp
  state/particle_state.cpp
  model/material_table.cpp
  model/size_distribution.cpp
  model/model.cpp
  model/precision.cpp
  neighbor/cell_grid.cpp
  neighbor/neighbor_list.cpp
  neighbor/spatial_sort.cpp
  contact/pair_history.cpp
  contact/pair_buffer.cpp
  contact/pair_plan.cpp
  contact/pair_forces.cpp
  contact/wall_forces.cpp
  integrate/verlet.cpp
  integrate/time_step.cpp
  world/world.cpp
  world/step_pipeline.cpp
  world/step_context.cpp
  world/particle_edit.cpp
  prepare/falling_bed.cpp
  analysis/packing.cpp
  analysis/energy.cpp
  analysis/drag_series.cpp
  analysis/watchdog.cpp
  analysis/domain_guard.cpp
  prepare/overlap_relax.cpp
  analysis/fields.cpp
  analysis/fields_probe.cpp
  analysis/shear_band.cpp
)
include(${CMAKE_CURRENT_SOURCE_DIR}/io/sources.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/tool/sources.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/output/sources.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/run/sources.cmake)

# dem::sourceVersion() (dem/version.hpp): regenerated at every build, rewritten only when the
# commit or its dirty state changes
set(DEM_SOURCE_VERSION_CPP ${CMAKE_CURRENT_BINARY_DIR}/generated/source_version.cpp)
add_custom_target(dem_source_version
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_CURRENT_SOURCE_DIR}/.. -DOUT=${DEM_SOURCE_VERSION_CPP}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/../cmake/DemSourceVersion.cmake
  BYPRODUCTS ${DEM_SOURCE_VERSION_CPP}
  VERBATIM)

add_library(dem_engine ${DEM_ENGINE_SOURCES} ${DEM_SOURCE_VERSION_CPP})
add_dependencies(dem_engine dem_source_version)
add_library(dem::engine ALIAS dem_engine)
set_target_properties(dem_engine PROPERTIES EXPORT_NAME engine OUTPUT_NAME dem_engine
                      POSITION_INDEPENDENT_CODE ON)
target_include_directories(dem_engine
  PUBLIC  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
          $<INSTALL_INTERFACE:include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dem_engine
  PUBLIC  Eigen3::Eigen OpenMP::OpenMP_CXX
  PRIVATE yaml-cpp assimp::assimp fcl)
# Reproducible arithmetic: no FMA contraction, so vector and scalar paths (and thread splits)
# give bit-identical results (Box2D does the same). No errno from sqrt: the branch it needs
# keeps the contact loop from vectorising, and results are the same without it.
target_compile_options(dem_engine PRIVATE -ffp-contract=off -fno-math-errno -Wall -Wextra)
if(DEM_NATIVE)
  target_compile_options(dem_engine PRIVATE -march=native)
endif()
# Eigen aligns fixed-size types (Quaterniond, Isometry3d) to the widest vector unit it is
# compiled for, so an engine built with -march=native and a host built without would lay out
# the same struct differently (and crash). One alignment for everyone who links the engine
# keeps the ABI independent of CPU flags; the hot loops use plain arrays, not Eigen.
target_compile_definitions(dem_engine PUBLIC EIGEN_MAX_ALIGN_BYTES=16)

# the build's default pair-result precision, read by model/precision.cpp alone
if(DEM_PAIR_RESULTS STREQUAL "double")
  set_source_files_properties(model/precision.cpp PROPERTIES COMPILE_DEFINITIONS
                              DEM_DEFAULT_PAIR_RESULTS_DOUBLE=1)
endif()

# the studies: a library of their own on top of the engine (dem::studies)
add_subdirectory(study)

if(DEM_WITH_MPI AND MPI_CXX_FOUND)
  add_subdirectory(parallel)
endif()

if(DEM_WITH_BULLET AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/coupling/bullet/CMakeLists.txt)
  add_subdirectory(coupling/bullet)
endif()

include(${CMAKE_CURRENT_SOURCE_DIR}/../cmake/DemInstall.cmake)
