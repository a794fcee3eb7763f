# A host project built against the installed Debian package only (.ci/deb_smoke.sh): its
# find_package(dem) must find the package's CMake config and every dependency it names.
cmake_minimum_required(VERSION 3.20)
project(dem_deb_host LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(dem REQUIRED)
if(NOT TARGET dem::bullet)
  message(FATAL_ERROR "the installed dem package has no dem::bullet (tools/make_deb.sh builds it)")
endif()
add_executable(deb_host main.cpp)
target_link_libraries(deb_host PRIVATE dem::engine dem::bullet)
