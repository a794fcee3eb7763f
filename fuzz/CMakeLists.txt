# libFuzzer targets for the three readers of untrusted files: the YAML scene loader,
# the mesh loader and the checkpoint reader. A project of its own, so the main build is not
# touched; .ci/fuzz.sh configures it with clang:
#   CC=clang CXX=clang++ cmake -S fuzz -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo \
#     -DCMAKE_CXX_FLAGS="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined"
# The engine is built with the same flags (coverage and sanitizers); each target links
# -fsanitize=fuzzer, which brings libFuzzer's main.
cmake_minimum_required(VERSION 3.20)
project(dem_fuzz LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

set(DEM_WITH_BULLET OFF CACHE BOOL "" FORCE)
set(DEM_BUILD_TESTS OFF CACHE BOOL "" FORCE)
set(DEM_BUILD_TOOLS OFF CACHE BOOL "" FORCE)
add_subdirectory(${CMAKE_CURRENT_SOURCE_DIR}/.. dem)

function(dem_add_fuzzer name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE dem::engine)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../engine)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endfunction()

dem_add_fuzzer(fuzz_scene_loader fuzz_scene_loader.cpp)
dem_add_fuzzer(fuzz_mesh_loader fuzz_mesh_loader.cpp)
dem_add_fuzzer(fuzz_checkpoint fuzz_checkpoint.cpp)
# not a fuzzer: writes the checkpoint seed corpus for fuzz_checkpoint's scene
add_executable(make_checkpoint_seeds make_checkpoint_seeds.cpp)
target_link_libraries(make_checkpoint_seeds PRIVATE dem::engine)
target_include_directories(make_checkpoint_seeds PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../engine)
