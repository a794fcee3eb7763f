# engine/tool: rigid mesh tools: the mesh and its repair, culling, particle-mesh contact,
# motion. Listed explicitly.
list(APPEND DEM_ENGINE_SOURCES
  tool/tool_mesh.cpp
  tool/triangle_bvh.cpp
  tool/mesh_contact.cpp
  tool/tool_motion.cpp
  tool/tool_effect.cpp
  tool/tool_api.cpp
)
