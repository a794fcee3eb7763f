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
