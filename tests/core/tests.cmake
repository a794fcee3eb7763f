# Threading primitives of engine/core.
dem_add_test(core_spin_barrier_test core/spin_barrier_test.cpp)
