find_package(rapidcheck REQUIRED)

# The shape generators reuse the built-in suites' object-space rays (tools/suites.hpp).
add_executable(properties_kernel properties_kernel.cpp properties_shapes.cpp)
target_link_libraries(properties_kernel PRIVATE rayform_catch_main rayform_testing rayform_cases rapidcheck
                      rayform_build_settings)
if(TARGET rayform_reference)
  target_sources(properties_kernel PRIVATE properties_reference.cpp)
  target_link_libraries(properties_kernel PRIVATE rayform::reference)
endif()
# One CTest entry per property group (a Catch2 test case), so a failure names what broke.
catch_discover_tests(properties_kernel PROPERTIES LABELS properties)
