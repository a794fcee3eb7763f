# engine/io: the YAML scene loader and the plain particle file.
dem_add_test(io_scene_loader_test io/scene_loader_test.cpp)
dem_add_test(io_particle_file_test io/particle_file_test.cpp)
