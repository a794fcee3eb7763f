dem_add_test(cli_plate_drag_test cli/plate_drag_cli_test.cpp)
target_compile_definitions(cli_plate_drag_test PRIVATE
  DEM_PLATE_DRAG_EXE="$<TARGET_FILE:dem_plate_drag>")
add_dependencies(cli_plate_drag_test dem_plate_drag)

# A test that runs every program in tools/: it finds each at DEM_<PROGRAM>_EXE (dem_run at
# DEM_RUN_EXE) and is built after them; dem_bullet_examples is there only where Bullet was
# found (tools/dem_bullet_examples.cmake), DEM_BULLET_EXAMPLES_EXE only then.
function(dem_add_cli_test name)
  dem_add_test(${name} ${ARGN})
  set(programs dem_plate_drag dem_run dem_accuracy_study dem_bench dem_host_example)
  if(TARGET dem_bullet_examples)
    list(APPEND programs dem_bullet_examples)
  endif()
  foreach(program ${programs})
    string(TOUPPER ${program} macro)
    target_compile_definitions(${name} PRIVATE ${macro}_EXE="$<TARGET_FILE:${program}>")
  endforeach()
  add_dependencies(${name} ${programs})
endfunction()

dem_add_cli_test(cli_numbers_test cli/cli_numbers_test.cpp)

dem_add_cli_test(cli_help_test cli/help_test.cpp)
# what the programs' --version says beside the engine's source commit (tools/CMakeLists.txt)
target_compile_definitions(cli_help_test PRIVATE DEM_PROJECT_VERSION="${PROJECT_VERSION}"
                                                 DEM_BUILD_TYPE="$<CONFIG>")
