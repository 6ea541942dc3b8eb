# The exact reference. CGAL stays inside these few translation units: its headers never reach
# the kernel or the public header of this library.
find_package(CGAL 5.0 REQUIRED)
find_package(Boost 1.74 REQUIRED)

add_library(rayform_reference STATIC src/exact.cpp src/crossings.cpp src/sphere.cpp src/primitives.cpp)
add_library(rayform::reference ALIAS rayform_reference)
set_target_properties(rayform_reference PROPERTIES EXPORT_NAME reference)
target_include_directories(rayform_reference PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(rayform_reference
  PUBLIC rayform::kernel
  PRIVATE CGAL::CGAL Boost::headers mpfr gmp $<BUILD_INTERFACE:rayform_build_settings>)
