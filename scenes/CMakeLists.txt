# The scenes shared by the tests, the benchmarks and the example programs (docs/architecture.md,
# "Scenes"): models and particle fillers built in code on the public API (dem/) alone, tool
# meshes, YAML scenes as text (yaml_scenes.hpp), and the Bullet rigid bodies of the coupling
# scenes. Built for this repository's programs and tests, not installed.
add_library(dem_scenes STATIC
  materials.cpp
  box_walls.cpp
  glass_box.cpp
  falling_column.cpp
  bead_box.cpp
  tool_meshes.cpp
  tool_scenes.cpp)
add_library(dem::scenes ALIAS dem_scenes)
# includes read "scenes/<file>.hpp"
target_include_directories(dem_scenes PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dem_scenes PUBLIC dem::engine)
# the same arithmetic as the tests and programs that fill Worlds with these scenes
target_compile_options(dem_scenes PRIVATE -ffp-contract=off -Wall -Wextra)

# The coupling scenes need Bullet (DEM_WITH_BULLET=ON).
if(TARGET dem::bullet)
  add_library(dem_scenes_bullet STATIC bullet/bullet_world.cpp bullet/box_drop.cpp)
  add_library(dem::scenes_bullet ALIAS dem_scenes_bullet)
  target_link_libraries(dem_scenes_bullet PUBLIC dem_scenes dem::bullet)
  target_compile_options(dem_scenes_bullet PRIVATE -ffp-contract=off -Wall -Wextra)
endif()
