# The optional Bullet coupling (dem/bullet_coupling.hpp): the only target that links Bullet.
# Built when DEM_WITH_BULLET is ON (cmake/DemDependencies.cmake finds Bullet in module mode:
# Debian's BulletConfig.cmake is broken). Only the three libraries the coupling needs are
# linked (BULLET_LIBRARIES would add BulletSoftBody).
add_library(dem_bullet bullet_coupling.cpp)
add_library(dem::bullet ALIAS dem_bullet)
set_target_properties(dem_bullet PROPERTIES EXPORT_NAME bullet OUTPUT_NAME dem_bullet
                      POSITION_INDEPENDENT_CODE ON)
target_include_directories(dem_bullet
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
         $<INSTALL_INTERFACE:include>
         ${BULLET_INCLUDE_DIRS})
target_link_libraries(dem_bullet
  PUBLIC dem_engine ${BULLET_DYNAMICS_LIBRARY} ${BULLET_COLLISION_LIBRARY} ${BULLET_MATH_LIBRARY})
target_compile_options(dem_bullet PRIVATE -ffp-contract=off -Wall -Wextra)
