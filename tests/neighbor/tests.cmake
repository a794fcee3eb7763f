# Neighbour search tests: Verlet list against brute force, rebuild criterion.
dem_add_test(neighbor_list_test neighbor/neighbor_list_test.cpp)
dem_add_test(neighbor_spatial_sort_test neighbor/spatial_sort_test.cpp)
