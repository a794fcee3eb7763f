# engine/study: complete experiments built on the engine (the plate drag). Listed explicitly.
list(APPEND DEM_ENGINE_SOURCES
  study/plate_drag.cpp
  study/plate_drag_config.cpp
  study/plate_drag_estimate.cpp
  study/accuracy_study.cpp
)
