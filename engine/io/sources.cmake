# engine/io: readers and writers. Listed explicitly.
list(APPEND DEM_ENGINE_SOURCES
  io/binary_io.cpp
  io/checkpoint.cpp
  io/yaml_reader.cpp
  io/scene_loader.cpp
  io/tool_config.cpp
  io/particle_file.cpp
)
