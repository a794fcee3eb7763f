# engine/io: the YAML scene loader, its tools: list and the plain particle file.
dem_add_test(io_scene_loader_test io/scene_loader_test.cpp)
dem_add_test(io_particle_file_test io/particle_file_test.cpp)
dem_add_test(io_tool_config_test io/tool_config_test.cpp)
target_link_libraries(io_tool_config_test PRIVATE yaml-cpp)
