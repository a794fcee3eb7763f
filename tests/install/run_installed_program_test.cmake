# Script mode: install into a scratch prefix, put a tiny plate-drag scene among the installed
# scenes (its mesh named relative to it, ../meshes/, as the shipped scenes name theirs), and
# run the installed dem_plate_drag on it from an empty folder: the results, the plots (the
# installed share/dem/tools scripts) and the placement on the installed accuracy studies must
# all be found through the install tree alone.
file(REMOVE_RECURSE ${WORK_DIR})
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err
                  WORKING_DIRECTORY ${WORK_DIR}/empty)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed: ${ARGN}\n${out}\n${err}")
  endif()
  set(out "${out}" PARENT_SCOPE)
  set(err "${err}" PARENT_SCOPE)
endfunction()
file(MAKE_DIRECTORY ${WORK_DIR}/empty)
set(prefix ${WORK_DIR}/prefix)
run(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})
file(READ ${SCENE} scene)
string(REPLACE "../../meshes/" "../meshes/" scene "${scene}")
set(installed ${prefix}/share/dem/configs/tiny_plate_drag.yaml)
file(WRITE ${installed} "${scene}")
run(${prefix}/bin/dem_plate_drag ${installed} --out ${WORK_DIR}/empty/out)
foreach(f summary.json drag.csv drag.png surface.png)
  if(NOT EXISTS ${WORK_DIR}/empty/out/${f})
    message(FATAL_ERROR "the installed dem_plate_drag wrote no ${f}\n${out}\n${err}")
  endif()
endforeach()
if(NOT out MATCHES "accuracy +study ${prefix}/share/dem/docs/accuracy_data/")
  message(FATAL_ERROR "the installed dem_plate_drag did not place the scene on the installed "
                      "accuracy studies:\n${out}\n${err}")
endif()
