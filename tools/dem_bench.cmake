# The core benchmark is a program like the others (built, installed and tested with them), but
# it measures the engine's internals (the phases of a step, the bytes of each structure, the
# history of a settled tile copied into a large bed), so its source lives with the benchmarks.
dem_add_tool(dem_bench ${PROJECT_SOURCE_DIR}/bench/dem_bench.cpp)
target_include_directories(dem_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dem_bench PRIVATE dem::scenes)
