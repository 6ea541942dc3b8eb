find_package(Catch2 2.13 REQUIRED)
include(Catch)

add_library(rayform_catch_main STATIC catch_main.cpp)
target_link_libraries(rayform_catch_main PUBLIC Catch2::Catch2)

# One executable per area; every Catch2 test case becomes its own CTest entry.
function(rayform_add_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE rayform_catch_main rayform::kernel rayform_build_settings)
  catch_discover_tests(${name} PROPERTIES LABELS unit)
endfunction()

rayform_add_test(test_transform test_transform.cpp)
rayform_add_test(test_sphere test_sphere.cpp)
rayform_add_test(test_plane test_plane.cpp)
rayform_add_test(test_disk test_disk.cpp)
rayform_add_test(test_box test_box.cpp)
rayform_add_test(test_cylinder test_cylinder.cpp)
rayform_add_test(test_cone test_cone.cpp)
rayform_add_test(test_mesh test_mesh.cpp)
rayform_add_test(test_scene test_scene.cpp)
if(TARGET rayform_certified)
  rayform_add_test(test_certified_exact test_certified_exact.cpp)
  target_link_libraries(test_certified_exact PRIVATE rayform::certified)
endif()

if(TARGET rayform_cases)
  rayform_add_test(test_cases test_cases.cpp)
  target_link_libraries(test_cases PRIVATE rayform_cases)
  target_compile_definitions(test_cases PRIVATE RAYFORM_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
  # The tool's exit status contract: 0 all evaluated, 1 some refused, 2 usage error.
  add_test(NAME rayform_eval_exit_status
           COMMAND ${CMAKE_COMMAND} -DRAYFORM=$<TARGET_FILE:rayform> -DDATA=${CMAKE_CURRENT_SOURCE_DIR}/data
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/eval_exit_status.cmake)
  set_tests_properties(rayform_eval_exit_status PROPERTIES LABELS unit)
endif()

get_property(rayform_embree GLOBAL PROPERTY RAYFORM_EMBREE)
if(NOT rayform_embree)
  set(rayform_embree OFF)
endif()
if(TARGET rayform_reference)
  rayform_add_test(test_reference test_reference.cpp)
  rayform_add_test(test_accurate test_accurate.cpp)
  rayform_add_test(test_certified test_certified.cpp)
  rayform_add_test(test_extreme test_extreme.cpp)
  rayform_add_test(test_batch test_batch.cpp)
  target_link_libraries(test_batch PRIVATE rayform_cases)
  target_link_libraries(test_extreme PRIVATE rayform_cases rayform_testing)
  target_link_libraries(test_certified PRIVATE rayform_cases)
  target_link_libraries(test_accurate PRIVATE rayform_cases rayform_testing)
  add_test(NAME rayform_report_files
           COMMAND ${CMAKE_COMMAND} -DRAYFORM=$<TARGET_FILE:rayform> -DDATA=${CMAKE_CURRENT_SOURCE_DIR}/data
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR} -DEMBREE=${rayform_embree} -P ${CMAKE_CURRENT_SOURCE_DIR}/report_files.cmake)
  set_tests_properties(rayform_report_files PROPERTIES LABELS unit)
  add_test(NAME rayform_bench_json
           COMMAND ${CMAKE_COMMAND} -DRAYFORM=$<TARGET_FILE:rayform> -DEMBREE=${rayform_embree} -P ${CMAKE_CURRENT_SOURCE_DIR}/bench_json.cmake)
  set_tests_properties(rayform_bench_json PROPERTIES LABELS unit)
  target_link_libraries(test_reference PRIVATE rayform_cases rayform_testing)
endif()

# cmake --install, then a separate project finds the package and runs (examples/consumer).
if(TARGET rayform_reference AND TARGET rayform)
  add_test(NAME rayform_install_consumer
           COMMAND ${CMAKE_COMMAND} -DBUILD=${PROJECT_BINARY_DIR} -DSOURCE=${PROJECT_SOURCE_DIR}
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/install_consumer.cmake)
  set_tests_properties(rayform_install_consumer PROPERTIES LABELS install)
endif()
