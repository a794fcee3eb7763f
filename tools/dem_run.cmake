dem_add_tool(dem_run dem_run.cpp)
