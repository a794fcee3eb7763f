dem_add_test(drag_series_test analysis/drag_series_test.cpp)
dem_add_test(fields_test analysis/fields_test.cpp)
dem_add_test(shear_band_test analysis/shear_band_test.cpp)
dem_add_test(packing_test analysis/packing_test.cpp)
