# Needs the optional Bullet coupling (DEM_WITH_BULLET=ON).
if(TARGET dem::bullet)
  dem_add_tool(dem_bullet_examples dem_bullet_examples.cpp)
  target_link_libraries(dem_bullet_examples PRIVATE dem::scenes_bullet)
endif()
