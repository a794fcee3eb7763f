dem_add_tool(dem_bench dem_bench.cpp)
