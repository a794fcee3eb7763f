# engine/output: snapshot, series and tool report writers. Listed explicitly.
list(APPEND DEM_ENGINE_SOURCES
  output/vtu_writer.cpp
  output/series_writer.cpp
  output/output_effect.cpp
  output/tool_report.cpp
  output/tool_vtu.cpp
)
