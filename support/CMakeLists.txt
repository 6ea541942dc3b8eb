# Error-bound helpers shared by the unit tests and the property suites (not installed).
add_library(rayform_testing INTERFACE)
target_include_directories(rayform_testing INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rayform_testing INTERFACE rayform::kernel)
