# Mesh tools: loading and repair, contact geometry (FCL as oracle), contact forces, motion,
# reporting, the host API and the tools: config list.
dem_add_test(tool_mesh_test tool/tool_mesh_test.cpp)
dem_add_test(tool_contact_test tool/tool_contact_test.cpp)
dem_add_test(tool_fcl_test tool/tool_fcl_test.cpp)
target_link_libraries(tool_fcl_test PRIVATE fcl)
dem_add_test(tool_plane_test tool/tool_plane_test.cpp)
dem_add_test(tool_force_test tool/tool_force_test.cpp)
dem_add_test(tool_config_test tool/tool_config_test.cpp)
target_link_libraries(tool_config_test PRIVATE yaml-cpp)
# Not a test: the tool contact cost in a ~1e5-particle bed (docs/tools.md quotes it).
add_executable(tool_bench tool/tool_bench.cpp)
target_link_libraries(tool_bench PRIVATE dem::engine fcl)
target_include_directories(tool_bench PRIVATE ${PROJECT_SOURCE_DIR}/engine ${PROJECT_SOURCE_DIR}/tests)
target_compile_options(tool_bench PRIVATE -ffp-contract=off)
target_compile_definitions(tool_bench PRIVATE DEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                              DEM_BINARY_DIR="${PROJECT_BINARY_DIR}")
