# The studies' tests link the studies' library (dem::studies) beside the engine.
function(dem_add_study_test name)
  dem_add_test(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE dem::studies)
endfunction()

dem_add_study_test(study_accuracy_study_test study/accuracy_study_test.cpp)
target_compile_definitions(study_accuracy_study_test PRIVATE
  DEM_ACCURACY_STUDY_EXE="$<TARGET_FILE:dem_accuracy_study>")
add_dependencies(study_accuracy_study_test dem_accuracy_study)
dem_add_study_test(study_plate_drag_estimate_test study/plate_drag_estimate_test.cpp)
dem_add_study_test(study_precision_sweep_test study/precision_sweep_test.cpp)
dem_add_study_test(study_plate_drag_phases_test study/plate_drag_phases_test.cpp)
dem_add_study_test(study_plate_drag_checks_test study/plate_drag_checks_test.cpp)
dem_add_study_test(study_plate_drag_invalid_test study/plate_drag_invalid_test.cpp)
dem_add_study_test(study_plate_drag_property_test study/plate_drag_property_test.cpp)
dem_add_study_test(study_plate_drag_tool_cost_test study/plate_drag_tool_cost_test.cpp)
