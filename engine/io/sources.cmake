# engine/io: readers and writers. Listed explicitly.
list(APPEND DEM_ENGINE_SOURCES
  io/binary_io.cpp
  io/checkpoint.cpp
)
