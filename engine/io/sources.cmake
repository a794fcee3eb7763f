# engine/io: reading scenes (and their tools: lists), particle files, checkpoints and tool
# meshes (io/mesh/). Listed explicitly.
list(APPEND DEM_ENGINE_SOURCES
  io/binary_io.cpp
  io/checkpoint.cpp
  io/yaml_reader.cpp
  io/scene_loader.cpp
  io/tool_config.cpp
  io/particle_file.cpp
  io/mesh/mesh_loader.cpp
  io/mesh/ply_reader.cpp
  io/mesh/off_reader.cpp
)
