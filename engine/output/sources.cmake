# engine/output: snapshot and series writers. Listed explicitly.
list(APPEND DEM_ENGINE_SOURCES
)
