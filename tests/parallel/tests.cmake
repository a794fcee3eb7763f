# A World decomposed over MPI ranks (dem::mpi), run under mpirun with 1 to 4 ranks (more ranks
# than cores: oversubscribed). Built where MPI was found.
if(TARGET dem_mpi)
  add_executable(parallel_slab_domain_test parallel/slab_domain_test.cpp)
  target_link_libraries(parallel_slab_domain_test PRIVATE dem::mpi dem::scenes)
  target_include_directories(parallel_slab_domain_test PRIVATE ${PROJECT_SOURCE_DIR}/engine
                                                               ${PROJECT_SOURCE_DIR}/tests)
  target_compile_options(parallel_slab_domain_test PRIVATE -ffp-contract=off)
  # Open MPI refuses more ranks than cores, and root (CI), unless told (its variables; other
  # MPIs ignore them)
  set(_dem_mpi_env OMP_WAIT_POLICY=passive OMPI_MCA_rmaps_base_oversubscribe=1
                   OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1)
  foreach(np 1 2 3 4)
    add_test(NAME "parallel_slab_domain_test: ${np} ranks, the same bits as one process"
             COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${np} ${MPIEXEC_PREFLAGS}
                     $<TARGET_FILE:parallel_slab_domain_test>
                     ${MPIEXEC_POSTFLAGS})
    set_tests_properties("parallel_slab_domain_test: ${np} ranks, the same bits as one process"
                         PROPERTIES TIMEOUT 600 PROCESSORS ${np}
                                    ENVIRONMENT "${_dem_mpi_env}")
  endforeach()
endif()
