# engine/output: snapshot and series writers. Listed explicitly.
list(APPEND DEM_ENGINE_SOURCES
  output/vtu_writer.cpp
  output/series_writer.cpp
  output/output_effect.cpp
)
