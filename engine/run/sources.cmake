# engine/run: scene runner (prepare, run, outputs, resume), progress, and adding tools with
# their files. Listed explicitly.
list(APPEND DEM_ENGINE_SOURCES
  run/add_tool.cpp
  run/bed_sizes.cpp
  run/progress.cpp
  run/scene_runner.cpp
)
