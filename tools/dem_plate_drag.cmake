dem_add_tool(dem_plate_drag dem_plate_drag.cpp)
target_link_libraries(dem_plate_drag PRIVATE dem::studies)
