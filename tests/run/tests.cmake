dem_add_test(run_scene_runner_test run/scene_runner_test.cpp)
dem_add_test(run_source_version_test run/source_version_test.cpp)
target_compile_definitions(run_source_version_test PRIVATE DEM_CMAKE_COMMAND="${CMAKE_COMMAND}")
