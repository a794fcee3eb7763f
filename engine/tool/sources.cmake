# engine/tool: rigid mesh tools and particle-mesh contact. Listed explicitly.
list(APPEND DEM_ENGINE_SOURCES
  tool/tool_mesh.cpp
  tool/mesh_loader.cpp
  tool/ply_reader.cpp
  tool/off_reader.cpp
  tool/mesh_contact.cpp
  tool/tool_motion.cpp
  tool/tool_effect.cpp
  tool/tool_api.cpp
)
