find_package(Eigen3 3.3 REQUIRED NO_MODULE)

add_library(rayform_kernel INTERFACE)
add_library(rayform::kernel ALIAS rayform_kernel)
set_target_properties(rayform_kernel PROPERTIES EXPORT_NAME kernel)
target_include_directories(rayform_kernel INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(rayform_kernel INTERFACE Eigen3::Eigen)
target_compile_features(rayform_kernel INTERFACE cxx_std_17)
