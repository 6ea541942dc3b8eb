# Installs the built project into a fresh prefix, then configures, builds and runs
# examples/consumer against it with find_package(rayform): the package works from outside.
# Arguments: -DBUILD=<rayform build dir> -DSOURCE=<rayform source dir> -DWORK=<scratch dir>.
set(prefix ${WORK}/install-prefix)
set(consumer ${WORK}/consumer-build)
file(REMOVE_RECURSE ${prefix} ${consumer})

function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT status EQUAL 0)
    message(FATAL_ERROR "failed (${status}): ${ARGN}\n${out}\n${err}")
  endif()
  set(output "${out}" PARENT_SCOPE)
endfunction()

run(${CMAKE_COMMAND} --install ${BUILD} --prefix ${prefix})
foreach(installed include/rayform/rayform.hpp include/rayform/version.hpp include/rayform/reference/reference.hpp
                  bin/rayform lib/cmake/rayform/rayformConfig.cmake lib/cmake/rayform/rayformConfigVersion.cmake)
  if(NOT EXISTS ${prefix}/${installed})
    message(FATAL_ERROR "cmake --install did not install ${installed}")
  endif()
endforeach()
run(${CMAKE_COMMAND} -S ${SOURCE}/examples/consumer -B ${consumer} -G Ninja -DCMAKE_BUILD_TYPE=Release
    -DCMAKE_PREFIX_PATH=${prefix})
run(${CMAKE_COMMAND} --build ${consumer})
run(${consumer}/consumer)
message("${output}")
# Every mode answers the ellipsoid; the certified enclosure is printed; the exact one agrees.
foreach(expected "fast      t = " "certified t = " "exact     t = " "t in [")
  string(FIND "${output}" "${expected}" found)
  if(found EQUAL -1)
    message(FATAL_ERROR "consumer output lacks '${expected}'")
  endif()
endforeach()
run(${prefix}/bin/rayform --version)
string(STRIP "${output}" version)
if(NOT version MATCHES "^rayform [0-9]+\\.[0-9]+\\.[0-9]+$")
  message(FATAL_ERROR "rayform --version printed '${version}'")
endif()
