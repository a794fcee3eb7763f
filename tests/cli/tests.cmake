dem_add_test(cli_plate_drag_test cli/plate_drag_cli_test.cpp)
target_compile_definitions(cli_plate_drag_test PRIVATE
  DEM_PLATE_DRAG_EXE="$<TARGET_FILE:dem_plate_drag>")
add_dependencies(cli_plate_drag_test dem_plate_drag)

dem_add_test(cli_numbers_test cli/cli_numbers_test.cpp)
target_compile_definitions(cli_numbers_test PRIVATE
  DEM_PLATE_DRAG_EXE="$<TARGET_FILE:dem_plate_drag>" DEM_RUN_EXE="$<TARGET_FILE:dem_run>"
  DEM_ACCURACY_STUDY_EXE="$<TARGET_FILE:dem_accuracy_study>" DEM_BENCH_EXE="$<TARGET_FILE:dem_bench>"
  DEM_HOST_EXAMPLE_EXE="$<TARGET_FILE:dem_host_example>")
add_dependencies(cli_numbers_test dem_plate_drag dem_run dem_accuracy_study dem_bench
  dem_host_example)
