dem_add_tool(dem_plate_drag dem_plate_drag.cpp)
