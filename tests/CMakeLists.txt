# Catch2 v2 tests, run through ctest. Each area folder lists its own test files in
# tests/<area>/tests.cmake by calling dem_add_test(<name> <sources...>).
include(Catch)

function(dem_add_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE dem::engine dem::scenes Catch2::Catch2WithMain)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/engine ${PROJECT_SOURCE_DIR}/tests)
  target_compile_options(${name} PRIVATE -ffp-contract=off)
  target_compile_definitions(${name} PRIVATE DEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             DEM_BINARY_DIR="${PROJECT_BINARY_DIR}")
  # passive waiting: on 2 shared cores, spinning OpenMP threads slow small tests many times
  catch_discover_tests(${name} TEST_PREFIX "${name}: "
                       PROPERTIES TIMEOUT 600 ENVIRONMENT "OMP_WAIT_POLICY=passive")
endfunction()

foreach(area core contact integrate neighbor world prepare analysis io output run tool coupling cli study install hard python parallel)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/tests.cmake)
    include(${CMAKE_CURRENT_SOURCE_DIR}/${area}/tests.cmake)
  endif()
endforeach()
