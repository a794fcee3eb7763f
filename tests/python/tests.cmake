# The Python module's pytest suite (tests/python/test_*.py), run by ctest like the rest:
# the module from this build folder, the C++ reference host beside it (for the bit-identical
# comparison), and the interpreter that has numpy and pytest (python/CMakeLists.txt).
if(TARGET dem_python)
  add_executable(dem_python_reference ${CMAKE_CURRENT_LIST_DIR}/reference_host.cpp)
  target_link_libraries(dem_python_reference PRIVATE dem::engine)
  target_compile_options(dem_python_reference PRIVATE -ffp-contract=off)
  add_test(NAME "python: pytest"
           COMMAND ${DEM_PYTHON_TEST_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_LIST_DIR}
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties("python: pytest" PROPERTIES TIMEOUT 600
    ENVIRONMENT "PYTHONPATH=$<TARGET_FILE_DIR:dem_python>;DEM_PYTHON_REFERENCE=$<TARGET_FILE:dem_python_reference>;OMP_WAIT_POLICY=passive;MPLBACKEND=Agg")
endif()
