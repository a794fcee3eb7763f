# Command-line programs. Each program lists its sources in tools/<name>.cmake.
function(dem_add_tool name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE dem::engine)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/engine)
  target_compile_options(${name} PRIVATE -ffp-contract=off -Wall -Wextra)
  # what --version prints beside the engine's source commit (cli_help.hpp)
  target_compile_definitions(${name} PRIVATE DEM_PROJECT_VERSION="${PROJECT_VERSION}"
                                             DEM_BUILD_TYPE="$<CONFIG>")
  install(TARGETS ${name} RUNTIME DESTINATION bin)
endfunction()

foreach(prog dem_run dem_plate_drag dem_accuracy_study dem_host_example dem_bench dem_bullet_examples)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${prog}.cmake)
    include(${CMAKE_CURRENT_SOURCE_DIR}/${prog}.cmake)
  endif()
endforeach()
