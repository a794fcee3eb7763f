dem_add_test(cli_plate_drag_test cli/plate_drag_cli_test.cpp)
target_compile_definitions(cli_plate_drag_test PRIVATE
  DEM_PLATE_DRAG_EXE="$<TARGET_FILE:dem_plate_drag>")
add_dependencies(cli_plate_drag_test dem_plate_drag)
