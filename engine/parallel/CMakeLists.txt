# dem::mpi (dem/mpi.hpp): a World decomposed over the ranks of an MPI communicator. The only
# target that links MPI; dem::engine calls it through world/domain.hpp, so a program that never
# decomposes needs no MPI.
add_library(dem_mpi slab_domain.cpp)
add_library(dem::mpi ALIAS dem_mpi)
set_target_properties(dem_mpi PROPERTIES EXPORT_NAME mpi OUTPUT_NAME dem_mpi
                      POSITION_INDEPENDENT_CODE ON)
target_include_directories(dem_mpi
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
         $<INSTALL_INTERFACE:include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(dem_mpi PUBLIC dem_engine MPI::MPI_CXX)
# the engine's arithmetic flags (engine/CMakeLists.txt): the same bytes as the engine's
target_compile_options(dem_mpi PRIVATE -ffp-contract=off -fno-math-errno -Wall -Wextra)
if(DEM_NATIVE)
  target_compile_options(dem_mpi PRIVATE -march=native)
endif()
