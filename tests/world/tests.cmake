dem_add_test(world_smoke_test world/smoke_test.cpp)
