# Hard cases: numerical stability at the limits (stiff, damped, overlapping, polydisperse,
# long at rest; tools through, pinching and on broken meshes), runtime guards, and bad input
# that must give a clear error and never a crash. Each test's name states its pass criterion.
dem_add_test(hard_stability_test hard/stability_test.cpp)
dem_add_test(hard_tool_test hard/tool_hard_test.cpp)
dem_add_test(hard_guard_test hard/guard_test.cpp)
dem_add_test(hard_bad_input_test hard/bad_input_test.cpp)
target_compile_definitions(hard_bad_input_test PRIVATE DEM_RUN_EXE="$<TARGET_FILE:dem_run>")
add_dependencies(hard_bad_input_test dem_run)
