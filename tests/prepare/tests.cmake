# Bed preparation: falling method, packing fraction and coordination.
dem_add_test(prepare_falling_bed_test prepare/falling_bed_test.cpp)
