# The studies (dem::studies): complete experiments built on the engine, the plate drag and the
# accuracy study, a library of their own so that the engine ships none. Their public headers
# (include/dem/studies/) name only the engine's public API (dem/*); their sources may also use
# the engine's rooms (engine/run, engine/io, ...), whose functions dem::engine's library holds.
# Sources are listed explicitly.
add_library(dem_studies
  plate_drag.cpp
  plate_drag_bed.cpp
  plate_drag_insertion.cpp
  plate_drag_stepping.cpp
  plate_drag_measures.cpp
  plate_drag_outputs.cpp
  plate_drag_profile.cpp
  plate_drag_files.cpp
  plate_drag_sweep.cpp
  plate_drag_config.cpp
  plate_drag_checks.cpp
  plate_drag_estimate.cpp
  plate_drag_tool_cost.cpp
  process_usage.cpp
  accuracy_settings.cpp
  accuracy_study_load.cpp
  accuracy_point.cpp
  accuracy_collect.cpp
  accuracy_placement.cpp
)
add_library(dem::studies ALIAS dem_studies)
set_target_properties(dem_studies PROPERTIES EXPORT_NAME studies OUTPUT_NAME dem_studies
                      POSITION_INDEPENDENT_CODE ON)
target_include_directories(dem_studies
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
         $<INSTALL_INTERFACE:include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(dem_studies PUBLIC dem::engine PRIVATE yaml-cpp)
# the engine's arithmetic flags (engine/CMakeLists.txt), so that a study's measures are the
# same bytes as the engine computes them with
target_compile_options(dem_studies PRIVATE -ffp-contract=off -fno-math-errno -Wall -Wextra)
if(DEM_NATIVE)
  target_compile_options(dem_studies PRIVATE -march=native)
endif()
