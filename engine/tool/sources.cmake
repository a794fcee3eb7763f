# engine/tool: rigid mesh tools and particle-mesh contact. Listed explicitly.
list(APPEND DEM_ENGINE_SOURCES
)
