# Mesh tools: loading and repair, contact geometry (FCL as oracle), contact forces, motion,
# reporting and the host API.
dem_add_test(tool_mesh_test tool/tool_mesh_test.cpp)
dem_add_test(tool_contact_test tool/tool_contact_test.cpp)
dem_add_test(tool_fcl_test tool/tool_fcl_test.cpp)
target_link_libraries(tool_fcl_test PRIVATE fcl)
dem_add_test(tool_plane_test tool/tool_plane_test.cpp)
dem_add_test(tool_force_test tool/tool_force_test.cpp)
dem_add_test(tool_report_test tool/tool_report_test.cpp)
dem_add_test(triangle_bvh_test tool/triangle_bvh_test.cpp)
dem_add_test(tool_tessellation_test tool/tool_tessellation_test.cpp)
