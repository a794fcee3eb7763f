dem_add_tool(dem_bench dem_bench.cpp)
target_link_libraries(dem_bench PRIVATE dem::scenes)
