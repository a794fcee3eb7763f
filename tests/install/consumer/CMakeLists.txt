cmake_minimum_required(VERSION 3.20)
project(dem_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(dem REQUIRED)
add_executable(consumer main.cpp)
# dem::studies too: the package exports the studies' library beside the engine, and linking it
# checks that its file and its link to dem::engine resolve from the install tree
target_link_libraries(consumer PRIVATE dem::engine dem::studies)
