# Neighbour search tests: Verlet list against brute force, rebuild criterion.
dem_add_test(neighbor_list_test neighbor/neighbor_list_test.cpp)
