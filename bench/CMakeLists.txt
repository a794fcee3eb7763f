# Benchmark programs: not tests, nothing here runs under ctest. They print times and rates for
# a quiet machine (run them with nothing else busy); they use the shared scenes (scenes/) and
# the test suite's helpers (tests/), so they build with it.
function(dem_add_bench name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE dem::engine dem::scenes)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/engine ${PROJECT_SOURCE_DIR}/tests)
  target_compile_options(${name} PRIVATE -ffp-contract=off)
  target_compile_definitions(${name} PRIVATE DEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             DEM_BINARY_DIR="${PROJECT_BINARY_DIR}")
endfunction()

# the tool contact cost in a ~1e5-particle bed, and FCL's collide against the hand-written
# narrow phase (docs/tools.md quotes it)
dem_add_bench(tool_bench tool_bench.cpp)
target_link_libraries(tool_bench PRIVATE fcl)
# the field probe's cost in a resting bed of 30,000 spheres (docs/fields.md quotes it)
dem_add_bench(fields_bench fields_bench.cpp)
# a tool's cost against its tessellation: one sphere at 80 to 1.3e6 triangles through one bed,
# the tree's narrow phase against the old per-particle lists and FCL (docs/tools.md, issue 39)
dem_add_bench(tool_tessellation_bench tool_tessellation_bench.cpp)
target_link_libraries(tool_tessellation_bench PRIVATE fcl)
