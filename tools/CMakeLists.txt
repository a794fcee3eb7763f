# Command-line programs. Each program lists its sources in tools/<name>.cmake.
include(GNUInstallDirs)
# The files the programs use beside their own (data_dir.hpp): the source tree while they run
# from this build folder, share/dem under the install prefix once installed. The installed
# programs find it by the path from bin/ to share/dem, fixed here, so that an install tree
# works wherever it is put (cmake --install --prefix P, a package, a copied prefix).
set(DEM_INSTALL_DATA_SUBDIR ${CMAKE_INSTALL_DATADIR}/dem)
file(RELATIVE_PATH DEM_DATA_FROM_BIN /${CMAKE_INSTALL_BINDIR} /${DEM_INSTALL_DATA_SUBDIR})
function(dem_add_tool name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE dem::engine)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/engine)
  target_compile_options(${name} PRIVATE -ffp-contract=off -Wall -Wextra)
  # what --version prints beside the engine's source commit (cli_help.hpp)
  target_compile_definitions(${name} PRIVATE DEM_PROJECT_VERSION="${PROJECT_VERSION}"
                                             DEM_BUILD_TYPE="$<CONFIG>"
                                             DEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             DEM_PROGRAMS_BUILD_DIR="$<TARGET_FILE_DIR:${name}>"
                                             DEM_DATA_FROM_BIN="${DEM_DATA_FROM_BIN}")
  install(TARGETS ${name} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endfunction()

foreach(prog dem_run dem_plate_drag dem_accuracy_study dem_host_example dem_bench dem_bullet_examples)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${prog}.cmake)
    include(${CMAKE_CURRENT_SOURCE_DIR}/${prog}.cmake)
  endif()
endforeach()

# What the installed programs read from share/dem: the plotting scripts, the accuracy studies
# a scene is placed on, and the example scenes with their meshes (the scenes name meshes as
# ../meshes/..., which resolves there as in the source tree).
install(PROGRAMS plot_plate_drag.py plot_accuracy.py DESTINATION ${DEM_INSTALL_DATA_SUBDIR}/tools)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/configs ${PROJECT_SOURCE_DIR}/meshes
        DESTINATION ${DEM_INSTALL_DATA_SUBDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs/accuracy_data DESTINATION ${DEM_INSTALL_DATA_SUBDIR}/docs)
