# Bullet coupling (dem::bullet): frames and the wrench about the centre of mass, the box
# dropped on a settled bed (rests on it, weight balanced within 5%), thread-count independence.
if(TARGET dem::bullet)
  dem_add_test(bullet_coupling_test coupling/bullet_coupling_test.cpp)
  target_link_libraries(bullet_coupling_test PRIVATE dem::scenes_bullet)
endif()
