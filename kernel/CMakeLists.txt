find_package(Eigen3 3.3 REQUIRED NO_MODULE)

add_library(rayform_kernel INTERFACE)
add_library(rayform::kernel ALIAS rayform_kernel)
set_target_properties(rayform_kernel PROPERTIES EXPORT_NAME kernel)
target_include_directories(rayform_kernel INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(rayform_kernel INTERFACE Eigen3::Eigen)
target_compile_features(rayform_kernel INTERFACE cxx_std_17)

# The certified mode's exact fallback needs Boost.Multiprecision (header-only); it is a target
# of its own so a plain kernel user does not need Boost.
find_package(Boost 1.74 QUIET)
if(Boost_FOUND)
  add_library(rayform_certified INTERFACE)
  add_library(rayform::certified ALIAS rayform_certified)
  set_target_properties(rayform_certified PROPERTIES EXPORT_NAME certified)
  target_link_libraries(rayform_certified INTERFACE rayform_kernel Boost::headers)
endif()
