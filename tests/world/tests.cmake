dem_add_test(world_smoke_test world/smoke_test.cpp)
# Reproducibility: thread-count independence and restart identity.
dem_add_test(world_reproducibility_test world/reproducibility_test.cpp)
