# engine/run: scene runner (prepare, run, outputs, resume) and progress. Listed explicitly.
list(APPEND DEM_ENGINE_SOURCES
  run/bed_sizes.cpp
  run/progress.cpp
  run/scene_runner.cpp
)
