# Installs the engine into a scratch prefix, then configures, builds and runs an outside
# project that finds it with find_package(dem) and links dem::engine and dem::studies.
add_test(NAME "install: an outside project builds against the installed engine"
  COMMAND ${CMAKE_COMMAND}
    -DBUILD_DIR=${PROJECT_BINARY_DIR}
    -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/install/consumer
    -DWORK_DIR=${PROJECT_BINARY_DIR}/install_test
    -P ${CMAKE_CURRENT_SOURCE_DIR}/install/run_install_test.cmake)
set_tests_properties("install: an outside project builds against the installed engine"
  PROPERTIES TIMEOUT 600)

# The installed programs find their scripts, scenes, meshes and studies under the prefix.
add_test(NAME "install: the installed dem_plate_drag runs an installed scene from an empty folder, with its plots"
  COMMAND ${CMAKE_COMMAND}
    -DBUILD_DIR=${PROJECT_BINARY_DIR}
    -DSCENE=${CMAKE_CURRENT_SOURCE_DIR}/cli/tiny_plate_drag.yaml
    -DWORK_DIR=${PROJECT_BINARY_DIR}/install_program_test
    -P ${CMAKE_CURRENT_SOURCE_DIR}/install/run_installed_program_test.cmake)
set_tests_properties("install: the installed dem_plate_drag runs an installed scene from an empty folder, with its plots"
  PROPERTIES TIMEOUT 600)
